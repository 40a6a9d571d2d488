# gnuplot script for panel fig13a of fig13, written by rfbi figures from figures/fig13.ini.
# El Centro 1940 N-S: roof absolute acceleration
# Plots fig13a.dat; writes out.png and out.pdf (out = "fig13a" unless set), 8.1 x 5.4 cm as printed, text 7.5 pt.
if (!exists("out")) out = "fig13a"
set encoding utf8
set terminal pngcairo size 478,319 enhanced font "DejaVu Sans,7.5" fontscale 1.5625 linewidth 1.2
set output out.".png"
set xlabel "t (s)"
set ylabel "a_{/=7 5} (m/s^{/=7 2})"
set xrange [0:30]
set grid lw 0.5 lc rgb "#c8c8c8"
set key outside top center horizontal Left reverse maxcols 1 samplen 2.5 spacing 1.0 width -1 font ",7.5"
set border lw 1
set tics out nomirror scale 0.6
plot \
  "fig13a.dat" using 1:2 with lines lw 0.9 dt 1 lc rgb "#56B4E9" title "fixed base", \
  "fig13a.dat" using 1:3 with lines lw 1.0 dt 1 lc rgb "#000000" title "isolated, μ′ = 0.05"
set terminal pdfcairo size 8.10cm,5.40cm enhanced font "DejaVu Sans,7.5" fontscale 0.75 linewidth 1.2
set output out.".pdf"
replot
unset output
