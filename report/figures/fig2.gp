# gnuplot script for panel fig2 of fig2, written by rfbi figures from figures/fig2.ini.
# Φ_g(f) for the three Table 1 fits (one-sided, per Hz)
# Plots fig2.dat; writes out.png and out.pdf (out = "fig2" unless set).
if (!exists("out")) out = "fig2"
set encoding utf8
set terminal pngcairo size 1200,800 enhanced font "DejaVu Sans,17" linewidth 2
set output out.".png"
set title "Φ_g(f) for the three Table 1 fits (one-sided, per Hz)" font ",15"
set xlabel "frequency f (Hz)"
set ylabel "Φ_g (cm^2/s^3)"
set logscale x
set xrange [0.01:10]
set logscale y
set format y "10^{%L}"
set grid lw 0.5 lc rgb "#c0c0c0"
set key outside top center horizontal Left reverse samplen 3 spacing 1.1 maxcols 3 font ",13"
set border lw 1
set tics out nomirror
plot \
  "fig2.dat" using 1:2 with linespoints lw 1.5 dt 1 lc rgb "#0072B2" pt 7 ps 1.1 pi 100 title "M = 7.3", \
  "fig2.dat" using 1:3 with linespoints lw 1.5 dt 2 lc rgb "#D55E00" pt 5 ps 1.1 pi 100 title "M = 6.7", \
  "fig2.dat" using 1:4 with linespoints lw 1.5 dt 3 lc rgb "#009E73" pt 9 ps 1.1 pi 100 title "M = 6.0"
set terminal pdfcairo size 4.8in,3.4in enhanced font "DejaVu Sans,9" linewidth 1.5
unset title
set key font ",8"
set output out.".pdf"
replot
unset output
