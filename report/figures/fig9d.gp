# gnuplot script for panel fig9d of fig9, written by rfbi figures from figures/fig9.ini.
# SCT 1985 E-W: base displacement of the isolated building
# Plots fig9d.dat; writes out.png and out.pdf (out = "fig9d" unless set).
if (!exists("out")) out = "fig9d"
set encoding utf8
set terminal pngcairo size 1200,800 enhanced font "DejaVu Sans,17" linewidth 2
set output out.".png"
set title "SCT 1985 E-W: base displacement of the isolated building" font ",15"
set xlabel "t (s)"
set ylabel "y_b (mm)"
set xrange [0:120]
set grid lw 0.5 lc rgb "#c0c0c0"
set key outside top center horizontal Left reverse samplen 3 spacing 1.1 maxcols 3 font ",13"
set border lw 1
set tics out nomirror
plot \
  "fig9d.dat" using 1:2 with lines lw 0.9 dt 1 lc rgb "#0072B2" title "isolated, μ′ = 0.05"
set terminal pdfcairo size 4.8in,3.4in enhanced font "DejaVu Sans,9" linewidth 1.5
unset title
set key font ",8"
set output out.".pdf"
replot
unset output
