# gnuplot script for panel fig11a of fig11, written by rfbi figures from figures/fig11.ini.
# the base displacement y_b
# Plots fig11a.dat; writes out.png and out.pdf (out = "fig11a" unless set), 8.1 x 6.2 cm as printed, text 7.5 pt.
if (!exists("out")) out = "fig11a"
set encoding utf8
set terminal pngcairo size 478,366 enhanced font "DejaVu Sans,7.5" fontscale 1.5625 linewidth 1.2
set output out.".png"
set xlabel "frequency f (Hz)"
set ylabel "S_{/=7 yb} (m^{/=7 2}/Hz)"
set logscale x
set xrange [0.0060000000000000001:10]
set logscale y
set format y "10^{/=7 %L}"
set grid lw 0.5 lc rgb "#c8c8c8"
set key outside top center horizontal Left reverse maxcols 3 samplen 2.5 spacing 1.0 width -1 font ",7.5"
set border lw 1
set tics out nomirror scale 0.6
mk0 = " 0 2 7 19 50 128 323 817 "
mk1 = " 1 3 9 24 63 161 408 1030 "
mk2 = " 1 4 12 31 80 203 514 1299 "
mark(s, i) = strstrt(s, sprintf(" %d ", int(i))) > 0
plot \
  "fig11a.dat" using 1:2 with lines lw 1.5 dt 1 lc rgb "#0072B2" notitle, \
  "fig11a.dat" using 1:(mark(mk0, $0) ? column(2) : NaN) with points pt 7 ps 0.6 lc rgb "#0072B2" notitle, \
  "fig11a.dat" using 1:3 with lines lw 1.5 dt (6,3) lc rgb "#0072B2" notitle, \
  "fig11a.dat" using 1:(mark(mk0, $0) ? column(3) : NaN) with points pt 6 ps 0.6 lc rgb "#0072B2" notitle, \
  "fig11a.dat" using 1:4 with lines lw 1.5 dt 1 lc rgb "#D55E00" notitle, \
  "fig11a.dat" using 1:(mark(mk1, $0) ? column(4) : NaN) with points pt 5 ps 0.6 lc rgb "#D55E00" notitle, \
  "fig11a.dat" using 1:5 with lines lw 1.5 dt (6,3) lc rgb "#D55E00" notitle, \
  "fig11a.dat" using 1:(mark(mk1, $0) ? column(5) : NaN) with points pt 4 ps 0.6 lc rgb "#D55E00" notitle, \
  "fig11a.dat" using 1:6 with lines lw 1.5 dt 1 lc rgb "#009E73" notitle, \
  "fig11a.dat" using 1:(mark(mk2, $0) ? column(6) : NaN) with points pt 9 ps 0.6 lc rgb "#009E73" notitle, \
  "fig11a.dat" using 1:7 with lines lw 1.5 dt (6,3) lc rgb "#009E73" notitle, \
  "fig11a.dat" using 1:(mark(mk2, $0) ? column(7) : NaN) with points pt 8 ps 0.6 lc rgb "#009E73" notitle, \
  NaN with linespoints lw 1.5 dt 1 pt 7 ps 0.6 lc rgb "#0072B2" title "μ′ = 0.01", \
  NaN with linespoints lw 1.5 dt 1 pt 5 ps 0.6 lc rgb "#D55E00" title "μ′ = 0.05", \
  NaN with linespoints lw 1.5 dt 1 pt 9 ps 0.6 lc rgb "#009E73" title "μ′ = 0.10", \
  NaN with lines lw 1.5 dt 1 lc rgb "#000000" title "Monte Carlo", \
  NaN with lines lw 1.5 dt (6,3) lc rgb "#000000" title "equivalent linearization"
set terminal pdfcairo size 8.10cm,6.20cm enhanced font "DejaVu Sans,7.5" fontscale 0.75 linewidth 1.2
set output out.".pdf"
replot
unset output
