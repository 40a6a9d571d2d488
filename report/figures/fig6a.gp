# gnuplot script for panel fig6a of fig6, written by rfbi figures from figures/fig6.ini.
# σ of the 5th-floor (solid) and base (dashed) displacements
# Plots fig6a.dat; writes out.png and out.pdf (out = "fig6a" unless set), 8.1 x 6.0 cm as printed, text 7.5 pt.
if (!exists("out")) out = "fig6a"
set encoding utf8
set terminal pngcairo size 478,354 enhanced font "DejaVu Sans,7.5" fontscale 1.5625 linewidth 1.2
set output out.".png"
set xlabel "ξ_{/=7 b}"
set ylabel "σ (mm)"
set xrange [0.012400000000000001:0.40760000000000002]
set grid lw 0.5 lc rgb "#c8c8c8"
set key outside top center horizontal Left reverse maxcols 3 samplen 2.5 spacing 1.0 width -1 font ",7.5"
set key title "T_{/=7 s}:"
set border lw 1
set tics out nomirror scale 0.6
mk0 = " 2 11 21 30 40 49 59 68 "
mk1 = " 3 13 22 32 41 51 60 70 "
mk2 = " 5 14 24 33 43 52 62 71 "
mk3 = " 6 16 25 35 44 54 63 73 "
mk4 = " 8 17 27 36 46 55 65 74 "
mark(s, i) = strstrt(s, sprintf(" %d ", int(i))) > 0
plot \
  "fig6a.dat" using 1:2 with lines lw 1.5 dt 1 lc rgb "#0072B2" notitle, \
  "fig6a.dat" using 1:(mark(mk0, $0) ? column(2) : NaN) with points pt 7 ps 0.6 lc rgb "#0072B2" notitle, \
  "fig6a.dat" using 1:3 with lines lw 1.5 dt (6,3) lc rgb "#0072B2" notitle, \
  "fig6a.dat" using 1:(mark(mk0, $0) ? column(3) : NaN) with points pt 7 ps 0.6 lc rgb "#0072B2" notitle, \
  "fig6a.dat" using 1:4 with lines lw 1.5 dt 1 lc rgb "#D55E00" notitle, \
  "fig6a.dat" using 1:(mark(mk1, $0) ? column(4) : NaN) with points pt 5 ps 0.6 lc rgb "#D55E00" notitle, \
  "fig6a.dat" using 1:5 with lines lw 1.5 dt (6,3) lc rgb "#D55E00" notitle, \
  "fig6a.dat" using 1:(mark(mk1, $0) ? column(5) : NaN) with points pt 5 ps 0.6 lc rgb "#D55E00" notitle, \
  "fig6a.dat" using 1:6 with lines lw 1.5 dt 1 lc rgb "#009E73" notitle, \
  "fig6a.dat" using 1:(mark(mk2, $0) ? column(6) : NaN) with points pt 9 ps 0.6 lc rgb "#009E73" notitle, \
  "fig6a.dat" using 1:7 with lines lw 1.5 dt (6,3) lc rgb "#009E73" notitle, \
  "fig6a.dat" using 1:(mark(mk2, $0) ? column(7) : NaN) with points pt 9 ps 0.6 lc rgb "#009E73" notitle, \
  "fig6a.dat" using 1:8 with lines lw 1.5 dt 1 lc rgb "#CC79A7" notitle, \
  "fig6a.dat" using 1:(mark(mk3, $0) ? column(8) : NaN) with points pt 13 ps 0.6 lc rgb "#CC79A7" notitle, \
  "fig6a.dat" using 1:9 with lines lw 1.5 dt (6,3) lc rgb "#CC79A7" notitle, \
  "fig6a.dat" using 1:(mark(mk3, $0) ? column(9) : NaN) with points pt 13 ps 0.6 lc rgb "#CC79A7" notitle, \
  "fig6a.dat" using 1:10 with lines lw 1.5 dt 1 lc rgb "#E69F00" notitle, \
  "fig6a.dat" using 1:(mark(mk4, $0) ? column(10) : NaN) with points pt 6 ps 0.6 lc rgb "#E69F00" notitle, \
  "fig6a.dat" using 1:11 with lines lw 1.5 dt (6,3) lc rgb "#E69F00" notitle, \
  "fig6a.dat" using 1:(mark(mk4, $0) ? column(11) : NaN) with points pt 6 ps 0.6 lc rgb "#E69F00" notitle, \
  NaN with linespoints lw 1.5 dt 1 pt 7 ps 0.6 lc rgb "#0072B2" title "0.1 s", \
  NaN with linespoints lw 1.5 dt 1 pt 5 ps 0.6 lc rgb "#D55E00" title "0.5 s", \
  NaN with linespoints lw 1.5 dt 1 pt 9 ps 0.6 lc rgb "#009E73" title "1.0 s", \
  NaN with linespoints lw 1.5 dt 1 pt 13 ps 0.6 lc rgb "#CC79A7" title "1.5 s", \
  NaN with linespoints lw 1.5 dt 1 pt 6 ps 0.6 lc rgb "#E69F00" title "2.0 s", \
  NaN with lines lw 1.5 dt 1 lc rgb "#000000" title "{/Symbol s}_{/=7 y5}", \
  NaN with lines lw 1.5 dt (6,3) lc rgb "#000000" title "{/Symbol s}_{/=7 yb}"
set terminal pdfcairo size 8.10cm,6.00cm enhanced font "DejaVu Sans,7.5" fontscale 0.75 linewidth 1.2
set output out.".pdf"
replot
unset output
