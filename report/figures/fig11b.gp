# gnuplot script for panel fig11b of fig11, written by rfbi figures from figures/fig11.ini.
# σ of the 5th-floor absolute acceleration
# Plots fig11b.dat; writes out.png and out.pdf (out = "fig11b" unless set).
if (!exists("out")) out = "fig11b"
set encoding utf8
set terminal pngcairo size 1200,800 enhanced font "DejaVu Sans,17" linewidth 2
set output out.".png"
set title "σ of the 5th-floor absolute acceleration" font ",15"
set xlabel "T_b (s)"
set ylabel "σ_{a5} (m/s^2)"
set xrange [0.93999999999999995:4.0599999999999996]
set grid lw 0.5 lc rgb "#c0c0c0"
set key outside top center horizontal Left reverse samplen 3 spacing 1.1 maxcols 3 font ",13"
set border lw 1
set tics out nomirror
plot \
  "fig11b.dat" using 1:2 with linespoints lw 1.5 dt 1 lc rgb "#0072B2" pt 7 ps 1.1 pi 6 title "ξ_e = 0.10 held", \
  "fig11b.dat" using 1:3 with linespoints lw 1.5 dt 2 lc rgb "#D55E00" pt 5 ps 1.1 pi 6 title "ξ_e = 0.20 held", \
  "fig11b.dat" using 1:4 with linespoints lw 1.5 dt 3 lc rgb "#009E73" pt 9 ps 1.1 pi 6 title "μ′ = 0.01 held", \
  "fig11b.dat" using 1:5 with linespoints lw 1.5 dt 4 lc rgb "#CC79A7" pt 13 ps 1.1 pi 6 title "μ′ = 0.05 held"
set terminal pdfcairo size 4.8in,3.4in enhanced font "DejaVu Sans,9" linewidth 1.5
unset title
set key font ",8"
set output out.".pdf"
replot
unset output
