# gnuplot script for panel fig5b of fig5, written by rfbi figures from figures/fig5.ini.
# σ of the absolute acceleration of the 5th floor
# Plots fig5b.dat; writes out.png and out.pdf (out = "fig5b" unless set), 8.1 x 5.8 cm as printed, text 7.5 pt.
if (!exists("out")) out = "fig5b"
set encoding utf8
set terminal pngcairo size 478,343 enhanced font "DejaVu Sans,7.5" fontscale 1.5625 linewidth 1.2
set output out.".png"
set xlabel "T_{/=7 s} (s)"
set ylabel "σ_{/=7 a5} (m/s^{/=7 2})"
set xrange [0.062000000000000006:2.0379999999999998]
set grid lw 0.5 lc rgb "#c8c8c8"
set key outside top center horizontal Left reverse maxcols 2 samplen 2.5 spacing 1.0 width -1 font ",7.5"
set key title "ξ_{/=7 b} = ξ_{/=7 e}:"
set border lw 1
set tics out nomirror scale 0.6
mk0 = " 3 27 51 75 98 122 146 170 "
mk1 = " 7 31 54 78 102 126 149 173 "
mk2 = " 10 34 58 81 105 129 153 176 "
mk3 = " 14 37 61 85 109 132 156 180 "
mk4 = " 17 41 64 88 112 136 159 183 "
mk5 = " 20 44 68 92 115 139 163 187 "
mark(s, i) = strstrt(s, sprintf(" %d ", int(i))) > 0
plot \
  "fig5b.dat" using 1:2 with lines lw 1.5 dt 1 lc rgb "#0072B2" notitle, \
  "fig5b.dat" using 1:(mark(mk0, $0) ? column(2) : NaN) with points pt 7 ps 0.6 lc rgb "#0072B2" notitle, \
  "fig5b.dat" using 1:3 with lines lw 1.5 dt (6,3) lc rgb "#D55E00" notitle, \
  "fig5b.dat" using 1:(mark(mk1, $0) ? column(3) : NaN) with points pt 5 ps 0.6 lc rgb "#D55E00" notitle, \
  "fig5b.dat" using 1:4 with lines lw 1.5 dt (2,2) lc rgb "#009E73" notitle, \
  "fig5b.dat" using 1:(mark(mk2, $0) ? column(4) : NaN) with points pt 9 ps 0.6 lc rgb "#009E73" notitle, \
  "fig5b.dat" using 1:5 with lines lw 1.5 dt (8,3,2,3) lc rgb "#CC79A7" notitle, \
  "fig5b.dat" using 1:(mark(mk3, $0) ? column(5) : NaN) with points pt 13 ps 0.6 lc rgb "#CC79A7" notitle, \
  "fig5b.dat" using 1:6 with lines lw 1.5 dt (3,4) lc rgb "#E69F00" notitle, \
  "fig5b.dat" using 1:(mark(mk4, $0) ? column(6) : NaN) with points pt 6 ps 0.6 lc rgb "#E69F00" notitle, \
  "fig5b.dat" using 1:7 with lines lw 1.5 dt (12,3,3,3) lc rgb "#56B4E9" notitle, \
  "fig5b.dat" using 1:(mark(mk5, $0) ? column(7) : NaN) with points pt 4 ps 0.6 lc rgb "#56B4E9" notitle, \
  NaN with linespoints lw 1.5 dt 1 pt 7 ps 0.6 lc rgb "#0072B2" title "0.05", \
  NaN with linespoints lw 1.5 dt (6,3) pt 5 ps 0.6 lc rgb "#D55E00" title "0.10", \
  NaN with linespoints lw 1.5 dt (2,2) pt 9 ps 0.6 lc rgb "#009E73" title "0.15", \
  NaN with linespoints lw 1.5 dt (8,3,2,3) pt 13 ps 0.6 lc rgb "#CC79A7" title "0.20", \
  NaN with linespoints lw 1.5 dt (3,4) pt 6 ps 0.6 lc rgb "#E69F00" title "0.25", \
  NaN with linespoints lw 1.5 dt (12,3,3,3) pt 4 ps 0.6 lc rgb "#56B4E9" title "fixed base"
set terminal pdfcairo size 8.10cm,5.80cm enhanced font "DejaVu Sans,7.5" fontscale 0.75 linewidth 1.2
set output out.".pdf"
replot
unset output
