# gnuplot script for panel fig12b of fig12, written by rfbi figures from figures/fig12.ini.
# the base shear coefficient V/W (W = N m g, the superstructure weight)
# Plots fig12b.dat; writes out.png and out.pdf (out = "fig12b" unless set), 8.1 x 6.4 cm as printed, text 7.5 pt.
if (!exists("out")) out = "fig12b"
set encoding utf8
set terminal pngcairo size 478,378 enhanced font "DejaVu Sans,7.5" fontscale 1.5625 linewidth 1.2
set output out.".png"
set xlabel "μ′"
set ylabel "peak V / W"
set xrange [-0.0060000000000000001:0.30599999999999999]
set grid lw 0.5 lc rgb "#c8c8c8"
set key outside top center horizontal Left reverse maxcols 2 samplen 2.5 spacing 1.0 width -1 font ",7.5"
set key title "base, expected PGA:"
set border lw 1
set tics out nomirror scale 0.6
mk0 = " 0 2 4 6 8 10 12 13 "
mk1 = " 1 3 4 6 8 10 12 14 "
mk2 = " 1 3 5 7 9 10 12 14 "
mk3 = " 1 3 5 7 9 11 13 15 "
mark(s, i) = strstrt(s, sprintf(" %d ", int(i))) > 0
plot \
  "fig12b.dat" using 1:2 with lines lw 1.5 dt 1 lc rgb "#0072B2" notitle, \
  "fig12b.dat" using 1:(mark(mk0, $0) ? column(2) : NaN) with points pt 7 ps 0.6 lc rgb "#0072B2" notitle, \
  "fig12b.dat" using 1:3 with lines lw 1.5 dt (6,3) lc rgb "#0072B2" notitle, \
  "fig12b.dat" using 1:(mark(mk0, $0) ? column(3) : NaN) with points pt 7 ps 0.6 lc rgb "#0072B2" notitle, \
  "fig12b.dat" using 1:4 with lines lw 1.5 dt 1 lc rgb "#D55E00" notitle, \
  "fig12b.dat" using 1:(mark(mk1, $0) ? column(4) : NaN) with points pt 5 ps 0.6 lc rgb "#D55E00" notitle, \
  "fig12b.dat" using 1:5 with lines lw 1.5 dt (6,3) lc rgb "#D55E00" notitle, \
  "fig12b.dat" using 1:(mark(mk1, $0) ? column(5) : NaN) with points pt 5 ps 0.6 lc rgb "#D55E00" notitle, \
  "fig12b.dat" using 1:6 with lines lw 1.5 dt 1 lc rgb "#0072B2" notitle, \
  "fig12b.dat" using 1:(mark(mk2, $0) ? column(6) : NaN) with points pt 9 ps 0.6 lc rgb "#0072B2" notitle, \
  "fig12b.dat" using 1:7 with lines lw 1.5 dt (6,3) lc rgb "#0072B2" notitle, \
  "fig12b.dat" using 1:(mark(mk2, $0) ? column(7) : NaN) with points pt 9 ps 0.6 lc rgb "#0072B2" notitle, \
  "fig12b.dat" using 1:8 with lines lw 1.5 dt 1 lc rgb "#D55E00" notitle, \
  "fig12b.dat" using 1:(mark(mk3, $0) ? column(8) : NaN) with points pt 13 ps 0.6 lc rgb "#D55E00" notitle, \
  "fig12b.dat" using 1:9 with lines lw 1.5 dt (6,3) lc rgb "#D55E00" notitle, \
  "fig12b.dat" using 1:(mark(mk3, $0) ? column(9) : NaN) with points pt 13 ps 0.6 lc rgb "#D55E00" notitle, \
  NaN with linespoints lw 1.5 dt 1 pt 7 ps 0.6 lc rgb "#0072B2" title "isolated, 0.19 g", \
  NaN with linespoints lw 1.5 dt 1 pt 5 ps 0.6 lc rgb "#D55E00" title "isolated, 0.35 g", \
  NaN with linespoints lw 1.5 dt 1 pt 9 ps 0.6 lc rgb "#0072B2" title "fixed, 0.19 g", \
  NaN with linespoints lw 1.5 dt 1 pt 13 ps 0.6 lc rgb "#D55E00" title "fixed, 0.35 g", \
  NaN with lines lw 1.5 dt 1 lc rgb "#000000" title "mean peak", \
  NaN with lines lw 1.5 dt (6,3) lc rgb "#000000" title "84 % peak"
set terminal pdfcairo size 8.10cm,6.40cm enhanced font "DejaVu Sans,7.5" fontscale 0.75 linewidth 1.2
set output out.".pdf"
replot
unset output
