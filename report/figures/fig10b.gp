# gnuplot script for panel fig10b of fig10, written by rfbi figures from figures/fig10.ini.
# El Centro 1940 N-S: peak base displacement of the isolated building
# Plots fig10b.dat; writes out.png and out.pdf (out = "fig10b" unless set).
if (!exists("out")) out = "fig10b"
set encoding utf8
set terminal pngcairo size 1200,800 enhanced font "DejaVu Sans,17" linewidth 2
set output out.".png"
set title "El Centro 1940 N-S: peak base displacement of the isolated building" font ",15"
set xlabel "T_s (s)"
set ylabel "max |y_b| (mm)"
set xrange [0.062000000000000006:2.0379999999999998]
set grid lw 0.5 lc rgb "#c0c0c0"
set key outside top center horizontal Left reverse samplen 3 spacing 1.1 maxcols 3 font ",13"
set border lw 1
set tics out nomirror
plot \
  "fig10b.dat" using 1:2 with linespoints lw 1.5 lc rgb "#0072B2" pt 7 ps 1.1 title "isolated, μ′ = 0.05: under the record", \
  "fig10b.dat" using 1:3 with lines lw 1.5 dt 2 lc rgb "#0072B2" title "isolated, μ′ = 0.05: predicted (peak factor x {/Symbol s}_{EL})"
set terminal pdfcairo size 4.8in,3.4in enhanced font "DejaVu Sans,9" linewidth 1.5
unset title
set key font ",8"
set output out.".pdf"
replot
unset output
