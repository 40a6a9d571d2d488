# gnuplot script for panel fig10a of fig10, written by rfbi figures from figures/fig10.ini.
# the base displacement y_b
# Plots fig10a.dat; writes out.png and out.pdf (out = "fig10a" unless set), 5.4 x 5.6 cm as printed, text 7.5 pt.
if (!exists("out")) out = "fig10a"
set encoding utf8
set terminal pngcairo size 319,331 enhanced font "DejaVu Sans,7.5" fontscale 1.5625 linewidth 1.2
set output out.".png"
set xlabel "μ′g / σ_{/=7 ag}"
set ylabel "T_{/=7 s} (s)"
set xrange [0:3]
set yrange [0.10000000000000001:2]
set grid lw 0.5 lc rgb "#c8c8c8"
set key outside top center horizontal Left reverse maxcols 2 samplen 2.5 spacing 1.0 width -1 font ",7.5"
set border lw 1
set tics out nomirror scale 0.6
set palette defined (0 "#ffffff", 1 "#d9d9d9", 2 "#969696", 3 "#525252")
set colorbox vertical user origin graph 1.03, graph 0 size graph 0.04, graph 1
set cblabel "|σ_{/=7 EL} / σ_{/=7 MC} − 1|"
set rmargin at screen 0.70
set key width 1.5 samplen 2
set contour base
set cntrparam levels discrete 0.050000000000000003, 0.10000000000000001, 0.20000000000000001
unset surface
set table $cont
splot "fig10a.dat" using 1:2:3
unset table
unset contour
plot "fig10a.dat" using 1:2:3 with image notitle, \
  $cont using 1:(abs($3 - 0.050000000000000003) <= 1e-5 * abs(0.050000000000000003) ? $2 : NaN) with lines lw 2 dt 1 lc rgb "#000000" title "5 %", \
  $cont using 1:(abs($3 - 0.10000000000000001) <= 1e-5 * abs(0.10000000000000001) ? $2 : NaN) with lines lw 2 dt (6,3) lc rgb "#000000" title "10 %", \
  $cont using 1:(abs($3 - 0.20000000000000001) <= 1e-5 * abs(0.20000000000000001) ? $2 : NaN) with lines lw 2 dt (2,2) lc rgb "#000000" title "20 %"
set terminal pdfcairo size 5.40cm,5.60cm enhanced font "DejaVu Sans,7.5" fontscale 0.75 linewidth 1.2
set output out.".pdf"
replot
unset output
