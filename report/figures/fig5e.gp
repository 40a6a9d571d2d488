# gnuplot script for panel fig5e of fig5, written by rfbi figures from figures/fig5.ini.
# σ of the 5th-floor (solid) and base (dashed) absolute accelerations
# Plots fig5e.dat; writes out.png and out.pdf (out = "fig5e" unless set), 8.1 x 5.8 cm as printed, text 7.5 pt.
if (!exists("out")) out = "fig5e"
set encoding utf8
set terminal pngcairo size 478,343 enhanced font "DejaVu Sans,7.5" fontscale 1.5625 linewidth 1.2
set output out.".png"
set xlabel "T_{/=7 s} (s)"
set ylabel "σ (m/s^{/=7 2})"
set xrange [0.062000000000000006:2.0379999999999998]
set grid lw 0.5 lc rgb "#c8c8c8"
set key outside top center horizontal Left reverse maxcols 3 samplen 2.5 spacing 1.0 width -1 font ",7.5"
set key title "ξ_{/=7 b} = ξ_{/=7 e}:"
set border lw 1
set tics out nomirror scale 0.6
mk0 = " 4 28 51 75 99 123 146 170 "
mk1 = " 8 32 55 79 103 127 150 174 "
mk2 = " 12 36 59 83 107 131 154 178 "
mk3 = " 16 40 63 87 111 135 158 182 "
mk4 = " 20 44 67 91 115 139 162 186 "
mark(s, i) = strstrt(s, sprintf(" %d ", int(i))) > 0
plot \
  "fig5e.dat" using 1:2 with lines lw 1.5 dt 1 lc rgb "#0072B2" notitle, \
  "fig5e.dat" using 1:(mark(mk0, $0) ? column(2) : NaN) with points pt 7 ps 0.6 lc rgb "#0072B2" notitle, \
  "fig5e.dat" using 1:3 with lines lw 1.5 dt (6,3) lc rgb "#0072B2" notitle, \
  "fig5e.dat" using 1:(mark(mk0, $0) ? column(3) : NaN) with points pt 7 ps 0.6 lc rgb "#0072B2" notitle, \
  "fig5e.dat" using 1:4 with lines lw 1.5 dt 1 lc rgb "#D55E00" notitle, \
  "fig5e.dat" using 1:(mark(mk1, $0) ? column(4) : NaN) with points pt 5 ps 0.6 lc rgb "#D55E00" notitle, \
  "fig5e.dat" using 1:5 with lines lw 1.5 dt (6,3) lc rgb "#D55E00" notitle, \
  "fig5e.dat" using 1:(mark(mk1, $0) ? column(5) : NaN) with points pt 5 ps 0.6 lc rgb "#D55E00" notitle, \
  "fig5e.dat" using 1:6 with lines lw 1.5 dt 1 lc rgb "#009E73" notitle, \
  "fig5e.dat" using 1:(mark(mk2, $0) ? column(6) : NaN) with points pt 9 ps 0.6 lc rgb "#009E73" notitle, \
  "fig5e.dat" using 1:7 with lines lw 1.5 dt (6,3) lc rgb "#009E73" notitle, \
  "fig5e.dat" using 1:(mark(mk2, $0) ? column(7) : NaN) with points pt 9 ps 0.6 lc rgb "#009E73" notitle, \
  "fig5e.dat" using 1:8 with lines lw 1.5 dt 1 lc rgb "#CC79A7" notitle, \
  "fig5e.dat" using 1:(mark(mk3, $0) ? column(8) : NaN) with points pt 13 ps 0.6 lc rgb "#CC79A7" notitle, \
  "fig5e.dat" using 1:9 with lines lw 1.5 dt (6,3) lc rgb "#CC79A7" notitle, \
  "fig5e.dat" using 1:(mark(mk3, $0) ? column(9) : NaN) with points pt 13 ps 0.6 lc rgb "#CC79A7" notitle, \
  "fig5e.dat" using 1:10 with lines lw 1.5 dt 1 lc rgb "#E69F00" notitle, \
  "fig5e.dat" using 1:(mark(mk4, $0) ? column(10) : NaN) with points pt 6 ps 0.6 lc rgb "#E69F00" notitle, \
  "fig5e.dat" using 1:11 with lines lw 1.5 dt (6,3) lc rgb "#E69F00" notitle, \
  "fig5e.dat" using 1:(mark(mk4, $0) ? column(11) : NaN) with points pt 6 ps 0.6 lc rgb "#E69F00" notitle, \
  NaN with linespoints lw 1.5 dt 1 pt 7 ps 0.6 lc rgb "#0072B2" title "0.05", \
  NaN with linespoints lw 1.5 dt 1 pt 5 ps 0.6 lc rgb "#D55E00" title "0.10", \
  NaN with linespoints lw 1.5 dt 1 pt 9 ps 0.6 lc rgb "#009E73" title "0.15", \
  NaN with linespoints lw 1.5 dt 1 pt 13 ps 0.6 lc rgb "#CC79A7" title "0.20", \
  NaN with linespoints lw 1.5 dt 1 pt 6 ps 0.6 lc rgb "#E69F00" title "0.25", \
  NaN with lines lw 1.5 dt 1 lc rgb "#000000" title "{/Symbol s}_{/=7 a5}", \
  NaN with lines lw 1.5 dt (6,3) lc rgb "#000000" title "{/Symbol s}_{/=7 ab}"
set terminal pdfcairo size 8.10cm,5.80cm enhanced font "DejaVu Sans,7.5" fontscale 0.75 linewidth 1.2
set output out.".pdf"
replot
unset output
