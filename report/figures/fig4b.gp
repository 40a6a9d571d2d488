# gnuplot script for panel fig4b of fig4, written by rfbi figures from figures/fig4.ini.
# PSD of the base displacement relative to the ground
# Plots fig4b.dat; writes out.png and out.pdf (out = "fig4b" unless set).
if (!exists("out")) out = "fig4b"
set encoding utf8
set terminal pngcairo size 1200,800 enhanced font "DejaVu Sans,17" linewidth 2
set output out.".png"
set title "PSD of the base displacement relative to the ground" font ",15"
set xlabel "frequency f (Hz)"
set ylabel "S_{yb} (m^2/Hz)"
set logscale x
set xrange [0.01:10]
set logscale y
set format y "10^{%L}"
set grid lw 0.5 lc rgb "#c0c0c0"
set key outside top center horizontal Left reverse samplen 3 spacing 1.1 maxcols 3 font ",13"
set border lw 1
set tics out nomirror
plot \
  "fig4b.dat" using 1:2 with linespoints lw 1.5 dt 1 lc rgb "#0072B2" pt 7 ps 1.1 pi 100 title "T_s = 0.1 s", \
  "fig4b.dat" using 1:3 with linespoints lw 1.5 dt 2 lc rgb "#D55E00" pt 5 ps 1.1 pi 100 title "T_s = 0.5 s", \
  "fig4b.dat" using 1:4 with linespoints lw 1.5 dt 3 lc rgb "#009E73" pt 9 ps 1.1 pi 100 title "T_s = 1.0 s", \
  "fig4b.dat" using 1:5 with linespoints lw 1.5 dt 4 lc rgb "#CC79A7" pt 13 ps 1.1 pi 100 title "T_s = 1.5 s", \
  "fig4b.dat" using 1:6 with linespoints lw 1.5 dt 5 lc rgb "#E69F00" pt 6 ps 1.1 pi 100 title "T_s = 2.0 s"
set terminal pdfcairo size 4.8in,3.4in enhanced font "DejaVu Sans,9" linewidth 1.5
unset title
set key font ",8"
set output out.".pdf"
replot
unset output
