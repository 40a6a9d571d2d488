# gnuplot script for panel fig8b of fig8, written by rfbi figures from figures/fig8.ini.
# σ of the 5th-floor absolute acceleration
# Plots fig8b.dat; writes out.png and out.pdf (out = "fig8b" unless set), 5.4 x 5.6 cm as printed, text 7.5 pt.
if (!exists("out")) out = "fig8b"
set encoding utf8
set terminal pngcairo size 319,331 enhanced font "DejaVu Sans,7.5" fontscale 1.5625 linewidth 1.2
set output out.".png"
set xlabel "T_{/=7 b} (s)"
set ylabel "σ_{/=7 a5} (m/s^{/=7 2})"
set xrange [0.93999999999999995:4.0599999999999996]
set grid lw 0.5 lc rgb "#c8c8c8"
set key outside top center horizontal Left reverse maxcols 2 samplen 2.5 spacing 1.0 width -1 font ",7.5"
set key title "held as T_{/=7 b} grows:"
set border lw 1
set tics out nomirror scale 0.6
mk0 = " 1 9 17 24 32 39 47 54 "
mk1 = " 3 10 18 25 33 41 48 56 "
mk2 = " 5 12 20 27 34 42 49 57 "
mk3 = " 6 14 21 28 36 43 51 58 "
mark(s, i) = strstrt(s, sprintf(" %d ", int(i))) > 0
plot \
  "fig8b.dat" using 1:2 with lines lw 1.5 dt 1 lc rgb "#0072B2" notitle, \
  "fig8b.dat" using 1:(mark(mk0, $0) ? column(2) : NaN) with points pt 7 ps 0.6 lc rgb "#0072B2" notitle, \
  "fig8b.dat" using 1:3 with lines lw 1.5 dt (6,3) lc rgb "#D55E00" notitle, \
  "fig8b.dat" using 1:(mark(mk1, $0) ? column(3) : NaN) with points pt 5 ps 0.6 lc rgb "#D55E00" notitle, \
  "fig8b.dat" using 1:4 with lines lw 1.5 dt (2,2) lc rgb "#009E73" notitle, \
  "fig8b.dat" using 1:(mark(mk2, $0) ? column(4) : NaN) with points pt 9 ps 0.6 lc rgb "#009E73" notitle, \
  "fig8b.dat" using 1:5 with lines lw 1.5 dt (8,3,2,3) lc rgb "#CC79A7" notitle, \
  "fig8b.dat" using 1:(mark(mk3, $0) ? column(5) : NaN) with points pt 13 ps 0.6 lc rgb "#CC79A7" notitle, \
  NaN with linespoints lw 1.5 dt 1 pt 7 ps 0.6 lc rgb "#0072B2" title "ξ_{/=7 e} = 0.10", \
  NaN with linespoints lw 1.5 dt (6,3) pt 5 ps 0.6 lc rgb "#D55E00" title "ξ_{/=7 e} = 0.20", \
  NaN with linespoints lw 1.5 dt (2,2) pt 9 ps 0.6 lc rgb "#009E73" title "μ′ = 0.01", \
  NaN with linespoints lw 1.5 dt (8,3,2,3) pt 13 ps 0.6 lc rgb "#CC79A7" title "μ′ = 0.05"
set terminal pdfcairo size 5.40cm,5.60cm enhanced font "DejaVu Sans,7.5" fontscale 0.75 linewidth 1.2
set output out.".pdf"
replot
unset output
