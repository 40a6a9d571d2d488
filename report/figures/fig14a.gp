# gnuplot script for panel fig14a of fig14, written by rfbi figures from figures/fig14.ini.
# El Centro 1940 N-S: peak roof acceleration
# Plots fig14a.dat; writes out.png and out.pdf (out = "fig14a" unless set), 8.1 x 6.0 cm as printed, text 7.5 pt.
if (!exists("out")) out = "fig14a"
set encoding utf8
set terminal pngcairo size 478,354 enhanced font "DejaVu Sans,7.5" fontscale 1.5625 linewidth 1.2
set output out.".png"
set xlabel "T_{/=7 s} (s)"
set ylabel "max |a_{/=7 5}| (m/s^{/=7 2})"
set xrange [0.062000000000000006:2.0379999999999998]
set grid lw 0.5 lc rgb "#c8c8c8"
set key outside top center horizontal Left reverse maxcols 1 samplen 2.5 spacing 1.0 width -1 font ",7.5"
set border lw 1
set tics out nomirror scale 0.6
plot \
  "fig14a.dat" using 1:2 with linespoints lw 1.5 lc rgb "#0072B2" pt 7 ps 0.7 title "fixed base, record", \
  "fig14a.dat" using 1:3 with linespoints lw 1.5 dt 2 pt 6 ps 0.6 pi 3 lc rgb "#0072B2" title "fixed base, predicted", \
  "fig14a.dat" using 1:4 with linespoints lw 1.5 lc rgb "#D55E00" pt 5 ps 0.7 title "isolated, record", \
  "fig14a.dat" using 1:5 with linespoints lw 1.5 dt 2 pt 4 ps 0.6 pi 3 lc rgb "#D55E00" title "isolated, predicted"
set terminal pdfcairo size 8.10cm,6.00cm enhanced font "DejaVu Sans,7.5" fontscale 0.75 linewidth 1.2
set output out.".pdf"
replot
unset output
