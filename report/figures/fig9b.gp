# gnuplot script for panel fig9b of fig9, written by rfbi figures from figures/fig9.ini.
# the roof displacement y_5 (to the base)
# Plots fig9b.dat; writes out.png and out.pdf (out = "fig9b" unless set), 8.1 x 6.6 cm as printed, text 7.5 pt.
if (!exists("out")) out = "fig9b"
set encoding utf8
set terminal pngcairo size 478,390 enhanced font "DejaVu Sans,7.5" fontscale 1.5625 linewidth 1.2
set output out.".png"
set xlabel "μ′g / σ_{/=7 ag}"
set ylabel "σ_{/=7 EL} / σ_{/=7 MC} − 1"
set xrange [-0.059999999999999998:3.0600000000000001]
set grid lw 0.5 lc rgb "#c8c8c8"
set key outside top center horizontal Left reverse maxcols 2 samplen 2.5 spacing 1.0 width -1 font ",7.5"
set border lw 1
set tics out nomirror scale 0.6
mk0 = " 0 2 3 5 6 8 9 11 "
mk1 = " 0 2 3 5 6 8 9 11 "
mk2 = " 0 2 3 5 6 8 9 11 "
mk3 = " 1 2 4 5 7 8 10 11 "
mk4 = " 1 2 4 5 7 8 10 11 "
mk5 = " 1 2 4 5 7 8 10 11 "
mk6 = " 1 3 4 6 7 9 10 12 "
mk7 = " 1 3 4 6 7 9 10 12 "
mk8 = " 1 3 4 6 7 9 10 12 "
mark(s, i) = strstrt(s, sprintf(" %d ", int(i))) > 0
plot \
  "fig9b.dat" using 1:2 with lines lw 1.5 dt 1 lc rgb "#0072B2" notitle, \
  "fig9b.dat" using 1:(mark(mk0, $0) ? column(2) : NaN) with points pt 7 ps 0.6 lc rgb "#0072B2" notitle, \
  "fig9b.dat" using 1:3 with lines lw 1.5 dt 1 lc rgb "#D55E00" notitle, \
  "fig9b.dat" using 1:(mark(mk1, $0) ? column(3) : NaN) with points pt 5 ps 0.6 lc rgb "#D55E00" notitle, \
  "fig9b.dat" using 1:4 with lines lw 1.5 dt 1 lc rgb "#009E73" notitle, \
  "fig9b.dat" using 1:(mark(mk2, $0) ? column(4) : NaN) with points pt 9 ps 0.6 lc rgb "#009E73" notitle, \
  "fig9b.dat" using 1:5 with lines lw 1.5 dt (6,3) lc rgb "#0072B2" notitle, \
  "fig9b.dat" using 1:(mark(mk3, $0) ? column(5) : NaN) with points pt 7 ps 0.6 lc rgb "#0072B2" notitle, \
  "fig9b.dat" using 1:6 with lines lw 1.5 dt (6,3) lc rgb "#D55E00" notitle, \
  "fig9b.dat" using 1:(mark(mk4, $0) ? column(6) : NaN) with points pt 5 ps 0.6 lc rgb "#D55E00" notitle, \
  "fig9b.dat" using 1:7 with lines lw 1.5 dt (6,3) lc rgb "#009E73" notitle, \
  "fig9b.dat" using 1:(mark(mk5, $0) ? column(7) : NaN) with points pt 9 ps 0.6 lc rgb "#009E73" notitle, \
  "fig9b.dat" using 1:8 with lines lw 1.5 dt (2,2) lc rgb "#0072B2" notitle, \
  "fig9b.dat" using 1:(mark(mk6, $0) ? column(8) : NaN) with points pt 7 ps 0.6 lc rgb "#0072B2" notitle, \
  "fig9b.dat" using 1:9 with lines lw 1.5 dt (2,2) lc rgb "#D55E00" notitle, \
  "fig9b.dat" using 1:(mark(mk7, $0) ? column(9) : NaN) with points pt 5 ps 0.6 lc rgb "#D55E00" notitle, \
  "fig9b.dat" using 1:10 with lines lw 1.5 dt (2,2) lc rgb "#009E73" notitle, \
  "fig9b.dat" using 1:(mark(mk8, $0) ? column(10) : NaN) with points pt 9 ps 0.6 lc rgb "#009E73" notitle, \
  NaN with points pt 7 ps 0.6 lc rgb "#0072B2" title "M 7.3", \
  NaN with points pt 5 ps 0.6 lc rgb "#D55E00" title "M 6.7", \
  NaN with points pt 9 ps 0.6 lc rgb "#009E73" title "M 6.0", \
  NaN with lines lw 1.5 dt 1 lc rgb "#000000" title "T_{/=7 s} = 0.5 s", \
  NaN with lines lw 1.5 dt (6,3) lc rgb "#000000" title "T_{/=7 s} = 1.0 s", \
  NaN with lines lw 1.5 dt (2,2) lc rgb "#000000" title "T_{/=7 s} = 2.0 s"
set terminal pdfcairo size 8.10cm,6.60cm enhanced font "DejaVu Sans,7.5" fontscale 0.75 linewidth 1.2
set output out.".pdf"
replot
unset output
