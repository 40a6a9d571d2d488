-- rfbi.lua: the pandoc Lua filter of the rfbi report (pandoc >= 2.17).
--
-- One filter for both outputs of the evaluated report Markdown:
--   pandoc eval.md -f markdown -t gfm+tex_math_dollars --lua-filter templates/rfbi.lua
--   pandoc eval.md -f markdown -t latex --template templates/report.latex \
--          --lua-filter templates/rfbi.lua
-- It branches on FORMAT ('latex' versus 'gfm'/'markdown'/'commonmark').
--
-- What it does:
--  * figure divs  ::: {#fig5 .rfbi-figure number="5" cols="3"}  holding one
--    image per paragraph (alt text = sub-caption) and a last paragraph without
--    an image (the caption, a leading "Fig. 5:" is dropped):
--      LaTeX: one figure float, a grid of subfigures (subcaption), numbered
--             `number`, \label{fig:<id>} (for \ref) and \hypertarget{<id>}
--             (for pandoc's links to #<id>), sub-figures likewise;
--      gfm:   a pipe table whose header row holds the first row of images
--             (<img width=...>) and whose next row holds "(a) sub-caption"...,
--             then the paragraph "**Figure 5.** caption".
--  * image paths without an extension get .pdf (LaTeX) or .png (gfm).
--  * tables (LaTeX): a leading "Table N." in the caption sets the number;
--    more than 6 columns are set \footnotesize with a smaller \tabcolsep;
--    column widths are re-estimated from the cell contents so that the table
--    keeps its natural width when it fits and wraps only header cells when not.
--  * short tables (LaTeX, up to 25 rows) get a \Needspace so that they are
--    not split over two pages; a heading gets one too (room for itself and,
--    if a table follows it, for the table).
--  * code spans (LaTeX): \texttt with break points after , ; / and no
--    ligatures or curly quotes.
--  * headings (LaTeX) with math or code: bookmarks get Unicode text.
--  * gfm: '|' inside math in table cells becomes \vert (GitHub splits cells
--    at every '|').
--  * headings (LaTeX): shifted so that the highest level used becomes
--    \section, with a \FloatBarrier (defined in report.latex) before each
--    \section so that floats stay in their section.

local stringify = pandoc.utils.stringify

local function is_latex()
  return FORMAT:match('latex') ~= nil or FORMAT == 'beamer'
end

local function is_markdown()
  return FORMAT:match('gfm') ~= nil or FORMAT:match('markdown') ~= nil
      or FORMAT:match('commonmark') ~= nil
end

local function raw(s) return pandoc.RawInline('latex', s) end
local function rawblock(s) return pandoc.RawBlock('latex', s) end

-- An identifier as pandoc's LaTeX writer spells it in \\label/\\hypertarget
-- (characters other than ASCII letters, digits and _-+=:;. become uxHEX).
local function tolabel(id)
  local out = {}
  for _, c in utf8.codes(id) do
    local ch = utf8.char(c)
    if ch:match('^[%w_%-%+=:;%.]$') then out[#out + 1] = ch
    else out[#out + 1] = string.format('ux%x', c) end
  end
  return table.concat(out)
end

-- \\hypertarget (for pandoc's \\hyperlink) and \\label{fig:<id>} (for \\ref).
local function anchor(id)
  if id == '' then return '' end
  return '\\hypertarget{' .. tolabel(id) .. '}{}'
end
local function labels(id)
  if id == '' then return '' end
  return '\\label{fig:' .. tolabel(id) .. '}'
end

local function append(dst, src)
  for _, x in ipairs(src) do dst[#dst + 1] = x end
  return dst
end

-- Drops leading and trailing Space/SoftBreak/LineBreak.
local function trim(inls)
  local out = {}
  for _, x in ipairs(inls) do out[#out + 1] = x end
  local function blank(x)
    return x and (x.t == 'Space' or x.t == 'SoftBreak' or x.t == 'LineBreak')
  end
  while blank(out[1]) do table.remove(out, 1) end
  while blank(out[#out]) do table.remove(out) end
  return out
end

-- SoftBreak and LineBreak to Space (pipe-table cells are one line).
local function oneline(inls)
  local out = {}
  for _, x in ipairs(inls) do
    if x.t == 'SoftBreak' or x.t == 'LineBreak' then
      out[#out + 1] = pandoc.Space()
    else
      out[#out + 1] = x
    end
  end
  return out
end

-- A leading label such as "Fig. 5:", "Figure 5.", "**Table 2.**" or
-- "*Table 2*": returns its number and the inlines after it, or nil and the
-- inlines unchanged.  The label must end in "." or ":" or be the whole of a
-- leading Strong/Emph, and be followed by a space.  words: lower-case words.
local function strip_label(inls, words)
  inls = trim(inls)
  for k = 1, math.min(#inls, 5) do
    local s = stringify(pandoc.Span(pandoc.List({ table.unpack(inls, 1, k) })))
    local w, n, p = s:match('^%s*(%a+)%.?%s*(%d+)%s*([%.:]?)%s*$')
    local nxt = inls[k + 1]
    local wrapped = k == 1 and (inls[1].t == 'Strong' or inls[1].t == 'Emph')
    if w and words[w:lower()] and (p ~= '' or wrapped)
        and (nxt == nil or nxt.t == 'Space' or nxt.t == 'SoftBreak') then
      local rest = {}
      for i = k + 1, #inls do rest[#rest + 1] = inls[i] end
      return tonumber(n), trim(rest)
    end
  end
  return nil, inls
end

local FIG_WORDS = { fig = true, figure = true }
local TABLE_WORDS = { table = true, tab = true }

-- Adds the output format's extension to a path that has none.
local function with_ext(src)
  local base = src:match('([^/]*)$')
  if base:match('%.[%w]+$') or src:match('^%a+://') then return src end
  if is_latex() then return src .. '.pdf' end
  return src .. '.png'
end

------------------------------------------------------------------------
-- LaTeX helpers

local TT_ESC = {
  ['\\'] = '\\textbackslash{}', ['{'] = '\\{', ['}'] = '\\}',
  ['#'] = '\\#', ['$'] = '\\$', ['%'] = '\\%', ['&'] = '\\&', ['_'] = '\\_',
  ['^'] = '\\^{}', ['~'] = '\\textasciitilde{}',
  ["'"] = '\\textquotesingle{}', ['`'] = '\\textasciigrave{}',
  ['-'] = '-{}', ['<'] = '\\textless{}', ['>'] = '\\textgreater{}',
  ['"'] = '\\textquotedbl{}', ['|'] = '\\textbar{}',
  [','] = ',\\allowbreak{}', [';'] = ';\\allowbreak{}',
  ['/'] = '/\\allowbreak{}', [' '] = '\\ ',
}

local function latex_code(text)
  local out = text:gsub('[\\{}#$%%&_^~\'`%-<>"|,;/ ]', TT_ESC)
  return '\\texttt{' .. out .. '}'
end

-- Text width the filter sizes tables for: A4 less 2 x 2.2 cm (see report.latex).
local TEXTWIDTH_PT = (210 - 44) / 25.4 * 72.27
-- The document's font size in pt: report.latex's default, or metadata fontsize.
local base_size = 11

-- Rough rendered widths, in em of the table's font (Latin Modern).
local function char_em(ch)
  if ch:match('^[%d%.,:;!|il\'()%[%]/]$') then
    return ch:match('^%d$') and 0.5 or 0.28
  elseif ch:match('^[%l]$') then return (ch == 'm' or ch == 'w') and 0.8 or 0.5
  elseif ch:match('^[%u]$') then return 0.74
  elseif ch == '%' then return 0.83
  elseif ch == '+' or ch == '=' or ch == '<' or ch == '>' then return 0.78
  elseif ch == '-' then return 0.33
  elseif ch == ' ' then return 0.33
  end
  return 0.78 -- other symbols: ± × − ≤ Greek letters ...
end

local function text_em(s)
  local w = 0
  for _, c in utf8.codes(s) do w = w + char_em(utf8.char(c)) end
  return w
end

local function est_math(tex)
  local s = tex:gsub('\\(%a+)', function(name)
    if name:match('^math') or name == 'text' or name == 'operatorname'
        or name == 'left' or name == 'right' then return '' end
    return 'x'
  end)
  s = s:gsub('\\[,;!: ]', ''):gsub('[{}_^%s]', '')
  return utf8.len(s) * 0.62
end

-- a RawInline from this filter's Code (\texttt{...}) or other raw LaTeX
local function est_raw(tex)
  local tt = tex:match('^\\texttt{(.*)}$')
  local s = (tt or tex):gsub('\\allowbreak{}', ''):gsub('\\ ', ' ')
  s = s:gsub('\\text%a+{}', 'x'):gsub('\\(.)', '%1'):gsub('{}', '')
  if tt then return utf8.len(s) * 0.525 end
  return text_em(s)
end

local function est_inlines(inls)
  local n = 0
  for _, x in ipairs(inls) do
    if x.t == 'Str' then n = n + text_em(x.text)
    elseif x.t == 'Space' or x.t == 'SoftBreak' then n = n + 0.33
    elseif x.t == 'Math' then n = n + est_math(x.text)
    elseif x.t == 'Code' then n = n + utf8.len(x.text) * 0.525
    elseif x.t == 'RawInline' then n = n + est_raw(x.text)
    elseif x.content and type(x.content) == 'table' then
      n = n + est_inlines(x.content) * (x.t == 'Strong' and 1.1 or 1)
    end
  end
  return n
end

-- Estimated (full width, widest unbreakable piece) of a cell.
local function est_cell(cell)
  local full, word = 0, 0
  for _, b in ipairs(cell.contents or {}) do
    if b.content then
      local cur = {}
      local function flush()
        local w = est_inlines(cur)
        if w > word then word = w end
        cur = {}
      end
      for _, x in ipairs(b.content) do
        if x.t == 'Space' or x.t == 'SoftBreak' or x.t == 'LineBreak' then
          flush()
        elseif x.t == 'RawInline' and x.text:match('^\\texttt{') then
          -- a code span breaks at its spaces and \\allowbreak points
          local inner = x.text:match('^\\texttt{(.*)}$') or x.text
          inner = inner:gsub('\\allowbreak{}', '\0'):gsub('\\ ', '\0')
          for piece in (inner .. '\0'):gmatch('([^\0]*)\0') do
            cur[#cur + 1] = pandoc.RawInline('latex', '\\texttt{' .. piece .. '}')
            flush()
          end
        else
          cur[#cur + 1] = x
        end
      end
      flush()
      local f = est_inlines(b.content)
      if f > full then full = f end
    end
  end
  return full, word
end

------------------------------------------------------------------------
-- Figures

local function figure_parts(div)
  local panels, caption, others = {}, {}, {}
  for _, blk in ipairs(div.content) do
    if blk.t == 'Para' or blk.t == 'Plain' then
      local imgs = {}
      for _, x in ipairs(blk.content) do
        if x.t == 'Image' then imgs[#imgs + 1] = x end
      end
      if #imgs > 0 then
        append(panels, imgs)
      else
        if #caption > 0 then caption[#caption + 1] = pandoc.Space() end
        append(caption, blk.content)
      end
    else
      others[#others + 1] = blk
    end
  end
  return panels, caption, others
end

local function default_cols(n)
  if n <= 1 then return 1 elseif n == 2 or n == 4 then return 2 end
  return 3
end

-- Panel width (fraction of \linewidth) and gap for a number of columns.
local LATEX_GRID = {
  [1] = { w = 0.80, gap = 0 },
  [2] = { w = 0.48, gap = 0.03 },
  [3] = { w = 0.32, gap = 0.015 },
}

-- A panel's width: an absolute one ("8.10cm", the size it was drawn at: the
-- image then goes in at its natural size) or a fraction of \\linewidth.
local function panel_width(div, g)
  local w = div.attributes.width or ''
  if w:match('^%d+%.?%d*cm$') then return w, true end
  return string.format('%.3f\\linewidth', tonumber(w) or g.w), false
end

local function latex_figure(div, panels, caption, number, cols)
  local id = div.identifier
  local blocks = {}
  local extra_label = nil
  if number then
    blocks[#blocks + 1] = rawblock(string.format('\\setcounter{figure}{%d}', number - 1))
  end
  blocks[#blocks + 1] = rawblock('\\begin{figure}[htbp]\n\\centering')
  local g = LATEX_GRID[cols]
  if #panels == 1 then
    -- one panel: no (a); its alt text, if any, as an unlabelled sub-caption
    local img = panels[1]
    local w, natural = panel_width(div, g)
    local inl = {
      raw(string.format('%s\\begin{subfigure}{%s}\n\\centering\n' ..
        '%s\\includegraphics%s{%s}', anchor(id), w,
        img.identifier ~= id and anchor(img.identifier) or '',
        natural and '' or '[width=\\linewidth]', with_ext(img.src)))
    }
    local sub = trim(img.caption)
    if #sub > 0 then
      inl[#inl + 1] = raw('\n\\caption*{')
      append(inl, sub)
      inl[#inl + 1] = raw('}')
    end
    inl[#inl + 1] = raw('\n\\end{subfigure}')
    if img.identifier ~= '' and img.identifier ~= div.identifier then
      extra_label = img.identifier
    end
    blocks[#blocks + 1] = pandoc.Plain(inl)
  else
    local row = {}
    local w, natural = panel_width(div, g)
    for i, img in ipairs(panels) do
      local col = (i - 1) % cols
      if col > 0 then
        row[#row + 1] = raw(natural and '\\hfill%\n'
          or string.format('\\hspace{%.3f\\linewidth}%%\n', g.gap))
      end
      row[#row + 1] = raw(string.format(
        '%s\\begin{subfigure}[t]{%s}\n\\centering\n' ..
        '%s\\includegraphics%s{%s}\n\\caption{',
        i == 1 and (anchor(id) .. '%\n') or '', w,
        anchor(img.identifier), natural and '' or '[width=\\linewidth]',
        with_ext(img.src)))
      append(row, trim(img.caption))
      row[#row + 1] = raw('}' .. labels(img.identifier) .. '\n\\end{subfigure}%\n')
      if col == cols - 1 or i == #panels then
        blocks[#blocks + 1] = pandoc.Plain(row)
        if i < #panels then
          blocks[#blocks + 1] = rawblock('\\par\\medskip')
        end
        row = {}
      end
    end
  end
  local cap = { raw('\\caption{') }
  append(cap, caption)
  cap[#cap + 1] = raw('}' .. labels(id) .. (extra_label and labels(extra_label) or ''))
  blocks[#blocks + 1] = pandoc.Plain(cap)
  blocks[#blocks + 1] = rawblock('\\end{figure}')
  return blocks
end

-- GitHub splits a table row at every '|' before it looks for math.
local function gfm_math_pipes(m)
  if not m.text:find('|', 1, true) then return nil end
  m.text = m.text:gsub('\\|', '\\Vert{}'):gsub('|', '\\vert{}')
  return m
end

-- gfm: image widths in pixels for 1, 2 and 3 panels per row (GitHub's text
-- column is about 880-1000 px wide; each table cell adds 26 px of padding).
local GFM_WIDTH = { [1] = 640, [2] = 400, [3] = 270 }

local function html_attr(s)
  return (s:gsub('&', '&amp;'):gsub('<', '&lt;'):gsub('>', '&gt;'):gsub('"', '&quot;'):gsub('|', '&#124;'))
end

-- A raw <img> on one line: GitHub scales it to `width` px, and a pipe-table
-- cell must not be wrapped over several lines (pandoc wraps a pandoc Image).
-- TeX math as the plain text an alt attribute can carry: Greek letters and
-- a few symbols as Unicode, \mathrm{..} and braces dropped ("\sigma_{y5}"
-- becomes "σ_y5"), so that no raw TeX reaches a reader of the GFM page.
local TEX_TEXT = {
  alpha = 'α', beta = 'β', gamma = 'γ', delta = 'δ', varepsilon = 'ε', epsilon = 'ε',
  zeta = 'ζ', eta = 'η', theta = 'θ', kappa = 'κ', lambda = 'λ', mu = 'μ', nu = 'ν',
  xi = 'ξ', pi = 'π', rho = 'ρ', sigma = 'σ', tau = 'τ', phi = 'φ', omega = 'ω',
  Phi = 'Φ', Delta = 'Δ', Omega = 'Ω', Sigma = 'Σ', times = '×', cdot = '·',
  le = '≤', ge = '≥', approx = '≈', infty = '∞', prime = '′', ldots = '…', dots = '…',
}
local function tex_text(tex)
  local t = tex:gsub('\\mathrm%s*', ''):gsub('\\textrm%s*', '')
  t = t:gsub('\\(%a+)%s?', function(w) return TEX_TEXT[w] or w end)
  t = t:gsub('[{}]', ''):gsub('\\', '')
  return t
end

local function plain_inlines(inls)
  local out = {}
  for _, x in ipairs(oneline(inls)) do
    out[#out + 1] = x.t == 'Math' and pandoc.Str(tex_text(x.text)) or x
  end
  return out
end

local function gfm_image(img, cols, width)
  local alt = stringify(pandoc.Span(plain_inlines(trim(img.caption))))
  -- an absolute width (cm, as printed) at 50 px a cm: 8.1 cm is 405 px
  local cm = tonumber((width or ''):match('^(%d+%.?%d*)cm$') or '')
  local px = cm and math.floor(cm * 50 + 0.5) or GFM_WIDTH[cols]
  return pandoc.RawInline('html', string.format('<img src="%s" width="%d" alt="%s" />',
    html_attr(with_ext(img.src)), px, html_attr(alt)))
end

local function letter(i)
  if i <= 26 then return string.char(96 + i) end
  return tostring(i)
end

local function gfm_cell(inls)
  return pandoc.Cell({ pandoc.Plain(inls) }, pandoc.AlignCenter, 1, 1)
end

local function gfm_figure(div, panels, caption, number, cols)
  local blocks = {}
  if #panels == 1 then
    blocks[#blocks + 1] = pandoc.Para({ gfm_image(panels[1], 1, div.attributes.width) })
    local sub = trim(panels[1].caption)
    if #sub > 0 then blocks[#blocks + 1] = pandoc.Para({ pandoc.Emph(sub) }) end
  else
    local rows = {}
    for r = 0, math.ceil(#panels / cols) - 1 do
      local imgs, subs = {}, {}
      for c = 1, cols do
        local i = r * cols + c
        local img = panels[i]
        if img then
          imgs[#imgs + 1] = gfm_cell({ gfm_image(img, cols, div.attributes.width) })
          local sub = {}
          if img.identifier ~= '' then
            sub[1] = pandoc.RawInline('html', '<a id="' .. html_attr(img.identifier) .. '"></a>')
          end
          sub[#sub + 1] = pandoc.RawInline('markdown', '(' .. letter(i) .. ')')
          local s = pandoc.walk_inline(pandoc.Span(oneline(trim(img.caption))),
            { Math = gfm_math_pipes }).content
          if #s > 0 then
            sub[#sub + 1] = pandoc.Space()
            append(sub, s)
          end
          subs[#subs + 1] = gfm_cell(sub)
        else
          imgs[#imgs + 1] = gfm_cell({})
          subs[#subs + 1] = gfm_cell({})
        end
      end
      rows[#rows + 1] = pandoc.Row(imgs)
      rows[#rows + 1] = pandoc.Row(subs)
    end
    local colspecs = {}
    for c = 1, cols do colspecs[c] = { pandoc.AlignCenter, nil } end
    local head = pandoc.TableHead({ table.remove(rows, 1) })
    local body = { attr = pandoc.Attr(), row_head_columns = 0, head = {}, body = rows }
    blocks[#blocks + 1] = pandoc.Table({ long = {}, short = {} }, colspecs, head,
      { body }, pandoc.TableFoot({}))
  end
  local cap = {}
  if div.identifier ~= '' then
    cap[#cap + 1] = pandoc.RawInline('html', '<a id="' .. div.identifier .. '"></a>')
  end
  local label = 'Figure' .. (number and (' ' .. number) or '') .. '.'
  cap[#cap + 1] = pandoc.Strong({ pandoc.Str(label) })
  if #caption > 0 then
    cap[#cap + 1] = pandoc.Space()
    append(cap, caption)
  end
  blocks[#blocks + 1] = pandoc.Para(cap)
  return blocks
end

local function figure_div(div)
  if not div.classes:includes('rfbi-figure') then return nil end
  local panels, caption, others = figure_parts(div)
  if #panels == 0 then return nil end
  local cap_number
  cap_number, caption = strip_label(caption, FIG_WORDS)
  local number = tonumber(div.attributes.number or '') or cap_number
  local cols = tonumber(div.attributes.cols or '') or default_cols(#panels)
  cols = math.max(1, math.min(3, math.floor(cols)))
  if cols > #panels then cols = #panels end
  local blocks
  if is_latex() then
    blocks = latex_figure(div, panels, caption, number, cols)
  else
    blocks = gfm_figure(div, panels, caption, number, cols)
  end
  return append(blocks, others)
end

------------------------------------------------------------------------
-- Tables

local function table_caption_blocks(tbl)
  return tbl.caption and tbl.caption.long or {}
end

local function fix_table_caption(tbl)
  local long = table_caption_blocks(tbl)
  local first = long[1]
  if not (first and first.content) then return nil end
  local n, rest = strip_label(first.content, TABLE_WORDS)
  if not n then return nil end
  if is_latex() then
    first.content = rest
  else
    local inl = { pandoc.Strong({ pandoc.Str('Table ' .. n .. '.') }) }
    if #rest > 0 then inl[#inl + 1] = pandoc.Space() end
    first.content = append(inl, rest)
  end
  long[1] = first
  tbl.caption.long = long
  return n
end

-- Column widths for LaTeX: natural columns when the estimated natural widths
-- fit the text width; otherwise relative widths that give each column its
-- widest unbreakable piece and share the rest by the natural widths.
local function size_columns(tbl, em, sep)
  local n = #tbl.colspecs
  local nat, min = {}, {}
  for c = 1, n do nat[c], min[c] = 0.5, 0.5 end
  -- header cells may wrap at any space; a body cell is kept on one line
  -- when it is short (up to BODY_NOWRAP em: numbers such as "2.95 ± 0.03")
  local BODY_NOWRAP = 7
  local function scan(rows, is_body)
    for _, row in ipairs(rows or {}) do
      local c = 1
      for _, cell in ipairs(row.cells or {}) do
        local span = cell.col_span or 1
        if span == 1 and c <= n then
          local f, w = est_cell(cell)
          if is_body then w = math.max(w, math.min(f, BODY_NOWRAP)) end
          nat[c] = math.max(nat[c], f)
          min[c] = math.max(min[c], w)
        end
        c = c + span
      end
    end
  end
  scan(tbl.head and tbl.head.rows, false)
  for _, b in ipairs(tbl.bodies or {}) do
    scan(b.head, false); scan(b.body, true)
  end
  scan(tbl.foot and tbl.foot.rows, true)
  local chw = em -- pt per em of the table's font
  for c = 1, n do min[c] = min[c] + 0.3; nat[c] = nat[c] + 0.3 end
  local avail = TEXTWIDTH_PT - 2 * sep * (n - 1)
  local snat, smin = 0, 0
  for c = 1, n do snat = snat + nat[c] * chw; smin = smin + min[c] * chw end
  if snat <= avail then
    for c = 1, n do tbl.colspecs[c] = { tbl.colspecs[c][1], nil } end -- ColWidthDefault
    return true
  end
  local extra = avail - smin
  local spread = snat - smin
  for c = 1, n do
    local w
    if extra > 0 and spread > 0 then
      w = min[c] * chw + extra * (nat[c] - min[c]) * chw / spread
    else
      w = min[c] * chw * avail / smin
    end
    tbl.colspecs[c] = { tbl.colspecs[c][1], w / avail }
  end
  return smin <= avail
end

-- Lines of room a short table needs to be set unbroken (nil for a long one,
-- which longtable may break across pages).
local function table_need(tbl)
  local rows = 0
  for _, b in ipairs(tbl.bodies or {}) do rows = rows + #(b.body or {}) end
  if rows > 25 then return nil end
  local head = tbl.head and tbl.head.rows and #tbl.head.rows or 0
  local cap = (tbl.caption and tbl.caption.long and #tbl.caption.long > 0) and 2 or 0
  return math.ceil(1.15 * rows + 2.5 * head + cap + 1.5)
end

local function latex_table(tbl)
  local number = fix_table_caption(tbl)
  local n = #tbl.colspecs
  local out = {}
  local need = table_need(tbl)
  if need then
    out[#out + 1] = rawblock(string.format('\\Needspace{%d\\baselineskip}', need))
  end
  if number then
    out[#out + 1] = rawblock(string.format('\\setcounter{table}{%d}', number - 1))
  end
  local base = base_size
  if n > 6 then
    -- \footnotesize, and \scriptsize if even that does not fit
    local sizes = { { '\\footnotesize', base * 0.82 }, { '\\scriptsize', base * 0.7 } }
    local chosen = sizes[1]
    for _, s in ipairs(sizes) do
      chosen = s
      local saved = {}
      for c = 1, n do saved[c] = tbl.colspecs[c] end
      if size_columns(tbl, s[2], 4) then break end
      if s ~= sizes[#sizes] then
        for c = 1, n do tbl.colspecs[c] = saved[c] end
      end
    end
    out[#out + 1] = rawblock('\\begingroup' .. chosen[1] ..
      '\\setlength{\\tabcolsep}{4pt}\\renewcommand{\\arraystretch}{1.1}')
    out[#out + 1] = tbl
    out[#out + 1] = rawblock('\\endgroup')
  else
    size_columns(tbl, base, 6)
    out[#out + 1] = tbl
  end
  return out
end

------------------------------------------------------------------------
-- The passes

-- Table numbers and references.  The scan pass numbers every table in
-- document order; a caption that starts with a name in brackets,
-- "[tbl:design] Design demands ...", gives that number a name, and
-- "[tbl:design]" anywhere in the text becomes the number, so that a table
-- added or moved never leaves a stale reference.  The caption gets its
-- "Table N." label (fix_table_caption then sets it for each output).
local table_names = {}
local table_count = 0

local function number_table(tbl)
  table_count = table_count + 1
  local long = table_caption_blocks(tbl)
  local first = long[1]
  if not (first and first.content) then return end
  local inls = first.content
  local name = inls[1] and inls[1].t == 'Str' and inls[1].text:match('^%[tbl:([%w_]+)%]$')
  if name then
    if table_names[name] then error('rfbi.lua: table name [tbl:' .. name .. '] given twice') end
    table_names[name] = table_count
    table.remove(inls, 1)
    if inls[1] and inls[1].t == 'Space' then table.remove(inls, 1) end
  end
  table.insert(inls, 1, pandoc.Space())
  table.insert(inls, 1, pandoc.Str('Table ' .. table_count .. '.'))
  first.content = inls
end

local function table_reference(str)
  if not str.text:find('[tbl:', 1, true) then return nil end
  local bad
  local text = str.text:gsub('%[tbl:([%w_]+)%]', function(name)
    if not table_names[name] then bad = name end
    return tostring(table_names[name] or '??')
  end)
  if bad then error('rfbi.lua: no table named [tbl:' .. bad .. ']') end
  return pandoc.Str(text)
end

local min_level = 1

local scan = {
  Pandoc = function(doc)
    local m = 100
    for _, b in ipairs(doc.blocks) do
      if b.t == 'Header' and b.level < m then m = b.level end
    end
    if m < 100 then min_level = m end
    -- a heading followed by a table needs room for the table's head too
    for i, b in ipairs(doc.blocks) do
      local nxt = doc.blocks[i + 1]
      if b.t == 'Header' and nxt and nxt.t == 'Table' then
        b.attributes['rfbi-before-table'] = tostring((table_need(nxt) or 8) + 3)
      end
    end
    local fs = doc.meta.fontsize and stringify(doc.meta.fontsize) or ''
    base_size = tonumber(fs:match('^(%d+)pt$') or '') or base_size
    doc.blocks = doc.blocks:walk({ Table = function(t) number_table(t); return t end })
    return doc
  end,
}

local main = {}

function main.Str(str)
  return table_reference(str)
end

-- The provenance list ({{provenance}}: a div of class rfbi-provenance): in
-- LaTeX two columns of small type, so that a hundred commands take a page.
local function provenance_div(div)
  if not div.classes:includes('rfbi-provenance') then return nil end
  if not is_latex() then return div.content end
  local out = { rawblock('\\begin{multicols}{2}\\scriptsize\\raggedright') }
  for _, b in ipairs(div.content) do out[#out + 1] = b end
  out[#out + 1] = rawblock('\\end{multicols}')
  return out
end

function main.Div(div)
  return figure_div(div) or provenance_div(div)
end

function main.Image(img)
  img.src = with_ext(img.src)
  return img
end

function main.Table(tbl)
  if is_latex() then return latex_table(tbl) end
  if is_markdown() then
    fix_table_caption(tbl)
    return pandoc.walk_block(tbl, { Math = gfm_math_pipes })
  end
  return nil
end

function main.Code(code)
  if is_latex() then return raw(latex_code(code.text)) end
  return nil
end

-- Math in a heading: pandoc's PDF-bookmark text would show the TeX source
-- ("\\sigma"); give the bookmark Unicode instead.
local GREEK = {
  alpha = 'α', beta = 'β', gamma = 'γ', delta = 'δ', epsilon = 'ε',
  varepsilon = 'ε', zeta = 'ζ', eta = 'η', theta = 'θ', iota = 'ι',
  kappa = 'κ', lambda = 'λ', mu = 'μ', nu = 'ν', xi = 'ξ', pi = 'π',
  rho = 'ρ', sigma = 'σ', tau = 'τ', upsilon = 'υ', phi = 'φ', varphi = 'φ',
  chi = 'χ', psi = 'ψ', omega = 'ω', Gamma = 'Γ', Delta = 'Δ', Theta = 'Θ',
  Lambda = 'Λ', Xi = 'Ξ', Pi = 'Π', Sigma = 'Σ', Phi = 'Φ', Psi = 'Ψ',
  Omega = 'Ω', times = '×', cdot = '·', pm = '±', leq = '≤', geq = '≥',
  le = '≤', ge = '≥', approx = '≈', neq = '≠', ne = '≠', to = '→',
  infty = '∞', prime = '′',
}

local function math_to_text(tex)
  local t = tex:gsub('\\(%a+)', function(name)
    return GREEK[name] or ''
  end)
  return (t:gsub('[{}]', ''):gsub('\\.', ''):gsub('%s+', ' '))
end

local SECTION = { 'section', 'subsection', 'subsubsection', 'paragraph', 'subparagraph' }

local function latex_inlines(inls)
  local s = pandoc.write(pandoc.Pandoc({ pandoc.Plain(inls) }), 'latex')
  return (s:gsub('%s+$', ''))
end

local TT_UNESC = {
  textbackslash = '\\', textquotesingle = "'", textasciigrave = '`',
  textasciitilde = '~', textless = '<', textgreater = '>',
  textquotedbl = '"', textbar = '|', allowbreak = '',
}

-- The text of a \\texttt{...} that latex_code made.
local function tt_text(tex)
  local inner = tex:match('^\\texttt{(.*)}$')
  if not inner then return nil end
  inner = inner:gsub('\\(%a+){}', function(name) return TT_UNESC[name] end)
  return (inner:gsub('{}', ''):gsub('\\(.)', '%1'))
end

-- A heading with math or code: pandoc's PDF-bookmark text would show the
-- TeX source ("\\sigma") or drop the code; write the heading here, with a
-- \\texorpdfstring whose second part is plain Unicode text.
local function header_with_math(h)
  local special = false
  pandoc.walk_block(h, {
    Math = function() special = true end,
    RawInline = function(r) if tt_text(r.text) then special = true end end,
  })
  if not special or h.classes:includes('unnumbered') or not pandoc.write
      or not SECTION[h.level] then
    return nil
  end
  local tex = latex_inlines(h.content)
  local plain = latex_inlines(pandoc.walk_block(pandoc.Plain(h.content), {
    Math = function(m) return pandoc.Str(math_to_text(m.text)) end,
    RawInline = function(r)
      local t = tt_text(r.text)
      if t then return pandoc.Str(t) end
    end,
  }).content)
  local cmd = string.format('\\%s{\\texorpdfstring{%s}{%s}}', SECTION[h.level], tex, plain)
  if h.identifier ~= '' then
    local l = tolabel(h.identifier)
    cmd = string.format('\\hypertarget{%s}{%%\n%s\\label{%s}}', l, cmd, l)
  end
  return rawblock(cmd)
end

function main.Header(h)
  if not is_latex() then return nil end
  h.level = math.max(1, h.level - (min_level - 1))
  -- no heading alone at the foot of a page (\\Needspace is in report.latex)
  local need = tonumber(h.attributes['rfbi-before-table'] or '') or 5
  h.attributes['rfbi-before-table'] = nil
  local out = { rawblock(string.format('\\Needspace{%d\\baselineskip}', need)),
    header_with_math(h) or h }
  if h.level == 1 then
    -- floats stay in their section: a figure placed after the paragraph
    -- that cites it does not drift past the next section (a subsection it
    -- may: a barrier there would flush it onto a page of its own)
    table.insert(out, 1, rawblock('\\FloatBarrier'))
  end
  return out
end

return { scan, main }
