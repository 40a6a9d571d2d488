# gnuplot script for panel fig5f of fig5, written by rfbi figures from figures/fig5.ini.
# ratio of σ_{a5}, isolated to fixed base
# Plots fig5f.dat; writes out.png and out.pdf (out = "fig5f" unless set).
if (!exists("out")) out = "fig5f"
set encoding utf8
set terminal pngcairo size 1200,800 enhanced font "DejaVu Sans,17" linewidth 2
set output out.".png"
set title "ratio of σ_{a5}, isolated to fixed base" font ",15"
set xlabel "T_s (s)"
set ylabel "σ_{a5, isolated} / σ_{a5, fixed}"
set xrange [0.062000000000000006:2.0379999999999998]
set grid lw 0.5 lc rgb "#c0c0c0"
set key outside top center horizontal Left reverse samplen 3 spacing 1.1 maxcols 3 font ",13"
set border lw 1
set tics out nomirror
plot \
  "fig5f.dat" using 1:2 with linespoints lw 1.5 dt 1 lc rgb "#0072B2" pt 7 ps 1.1 pi 19 title "ξ_b = ξ_e = 0.05", \
  "fig5f.dat" using 1:3 with linespoints lw 1.5 dt 2 lc rgb "#D55E00" pt 5 ps 1.1 pi 19 title "ξ_b = ξ_e = 0.10", \
  "fig5f.dat" using 1:4 with linespoints lw 1.5 dt 3 lc rgb "#009E73" pt 9 ps 1.1 pi 19 title "ξ_b = ξ_e = 0.15", \
  "fig5f.dat" using 1:5 with linespoints lw 1.5 dt 4 lc rgb "#CC79A7" pt 13 ps 1.1 pi 19 title "ξ_b = ξ_e = 0.20", \
  "fig5f.dat" using 1:6 with linespoints lw 1.5 dt 5 lc rgb "#E69F00" pt 6 ps 1.1 pi 19 title "ξ_b = ξ_e = 0.25"
set terminal pdfcairo size 4.8in,3.4in enhanced font "DejaVu Sans,9" linewidth 1.5
unset title
set key font ",8"
set output out.".pdf"
replot
unset output
