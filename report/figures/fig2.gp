# gnuplot script for panel fig2 of fig2, written by rfbi figures from figures/fig2.ini.
# Φ_g(f) for the three Table 1 fits (one-sided, per Hz)
# Plots fig2.dat; writes out.png and out.pdf (out = "fig2" unless set), 11.0 x 5.6 cm as printed, text 7.5 pt.
if (!exists("out")) out = "fig2"
set encoding utf8
set terminal pngcairo size 650,331 enhanced font "DejaVu Sans,7.5" fontscale 1.5625 linewidth 1.2
set output out.".png"
set xlabel "frequency f (Hz)"
set ylabel "Φ_{/=7 g} (cm^{/=7 2}/s^{/=7 3})"
set logscale x
set xrange [0.01:10]
set logscale y
set format y "10^{/=7 %L}"
set grid lw 0.5 lc rgb "#c8c8c8"
set key outside top center horizontal Left reverse maxcols 4 samplen 2.5 spacing 1.0 width -1 font ",7.5"
set border lw 1
set tics out nomirror scale 0.6
mk0 = " 0 2 6 16 38 92 220 522 "
mk1 = " 1 3 8 20 48 114 273 648 "
mk2 = " 1 4 10 24 59 142 339 805 "
mark(s, i) = strstrt(s, sprintf(" %d ", int(i))) > 0
plot \
  "fig2.dat" using 1:2 with lines lw 1.5 dt 1 lc rgb "#0072B2" notitle, \
  "fig2.dat" using 1:(mark(mk0, $0) ? column(2) : NaN) with points pt 7 ps 0.6 lc rgb "#0072B2" notitle, \
  "fig2.dat" using 1:3 with lines lw 1.5 dt (6,3) lc rgb "#D55E00" notitle, \
  "fig2.dat" using 1:(mark(mk1, $0) ? column(3) : NaN) with points pt 5 ps 0.6 lc rgb "#D55E00" notitle, \
  "fig2.dat" using 1:4 with lines lw 1.5 dt (2,2) lc rgb "#009E73" notitle, \
  "fig2.dat" using 1:(mark(mk2, $0) ? column(4) : NaN) with points pt 9 ps 0.6 lc rgb "#009E73" notitle, \
  NaN with linespoints lw 1.5 dt 1 pt 7 ps 0.6 lc rgb "#0072B2" title "M = 7.3", \
  NaN with linespoints lw 1.5 dt (6,3) pt 5 ps 0.6 lc rgb "#D55E00" title "M = 6.7", \
  NaN with linespoints lw 1.5 dt (2,2) pt 9 ps 0.6 lc rgb "#009E73" title "M = 6.0"
set terminal pdfcairo size 11.00cm,5.60cm enhanced font "DejaVu Sans,7.5" fontscale 0.75 linewidth 1.2
set output out.".pdf"
replot
unset output
