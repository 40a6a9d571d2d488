# gnuplot script for panel fig4c of fig4, written by rfbi figures from figures/fig4.ini.
# PSD of the absolute acceleration of the 5th floor
# Plots fig4c.dat; writes out.png and out.pdf (out = "fig4c" unless set), 8.1 x 6.0 cm as printed, text 7.5 pt.
if (!exists("out")) out = "fig4c"
set encoding utf8
set terminal pngcairo size 478,354 enhanced font "DejaVu Sans,7.5" fontscale 1.5625 linewidth 1.2
set output out.".png"
set xlabel "frequency f (Hz)"
set ylabel "S_{/=7 a5} ((m/s^{/=7 2})^{/=7 2}/Hz)"
set logscale x
set xrange [0.01:10]
set logscale y
set format y "10^{/=7 %L}"
set grid lw 0.5 lc rgb "#c8c8c8"
set key outside top center horizontal Left reverse maxcols 3 samplen 2.5 spacing 1.0 width -1 font ",7.5"
set key title "T_{/=7 s}:"
set border lw 1
set tics out nomirror scale 0.6
mk0 = " 0 2 6 14 36 86 204 486 "
mk1 = " 0 2 7 17 41 99 236 561 "
mk2 = " 1 3 8 20 48 114 273 648 "
mk3 = " 1 3 9 23 55 132 315 749 "
mk4 = " 1 4 11 26 64 153 364 865 "
mark(s, i) = strstrt(s, sprintf(" %d ", int(i))) > 0
plot \
  "fig4c.dat" using 1:2 with lines lw 1.5 dt 1 lc rgb "#0072B2" notitle, \
  "fig4c.dat" using 1:(mark(mk0, $0) ? column(2) : NaN) with points pt 7 ps 0.6 lc rgb "#0072B2" notitle, \
  "fig4c.dat" using 1:3 with lines lw 1.5 dt (6,3) lc rgb "#D55E00" notitle, \
  "fig4c.dat" using 1:(mark(mk1, $0) ? column(3) : NaN) with points pt 5 ps 0.6 lc rgb "#D55E00" notitle, \
  "fig4c.dat" using 1:4 with lines lw 1.5 dt (2,2) lc rgb "#009E73" notitle, \
  "fig4c.dat" using 1:(mark(mk2, $0) ? column(4) : NaN) with points pt 9 ps 0.6 lc rgb "#009E73" notitle, \
  "fig4c.dat" using 1:5 with lines lw 1.5 dt (8,3,2,3) lc rgb "#CC79A7" notitle, \
  "fig4c.dat" using 1:(mark(mk3, $0) ? column(5) : NaN) with points pt 13 ps 0.6 lc rgb "#CC79A7" notitle, \
  "fig4c.dat" using 1:6 with lines lw 1.5 dt (3,4) lc rgb "#E69F00" notitle, \
  "fig4c.dat" using 1:(mark(mk4, $0) ? column(6) : NaN) with points pt 6 ps 0.6 lc rgb "#E69F00" notitle, \
  NaN with linespoints lw 1.5 dt 1 pt 7 ps 0.6 lc rgb "#0072B2" title "0.1 s", \
  NaN with linespoints lw 1.5 dt (6,3) pt 5 ps 0.6 lc rgb "#D55E00" title "0.5 s", \
  NaN with linespoints lw 1.5 dt (2,2) pt 9 ps 0.6 lc rgb "#009E73" title "1.0 s", \
  NaN with linespoints lw 1.5 dt (8,3,2,3) pt 13 ps 0.6 lc rgb "#CC79A7" title "1.5 s", \
  NaN with linespoints lw 1.5 dt (3,4) pt 6 ps 0.6 lc rgb "#E69F00" title "2.0 s"
set terminal pdfcairo size 8.10cm,6.00cm enhanced font "DejaVu Sans,7.5" fontscale 0.75 linewidth 1.2
set output out.".pdf"
replot
unset output
