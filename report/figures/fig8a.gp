# gnuplot script for panel fig8a of fig8, written by rfbi figures from figures/fig8.ini.
# σ_{MC} / σ_{EL} of base displacement, roof displacement and roof acceleration
# Plots fig8a.dat; writes out.png and out.pdf (out = "fig8a" unless set).
if (!exists("out")) out = "fig8a"
set encoding utf8
set terminal pngcairo size 1200,800 enhanced font "DejaVu Sans,17" linewidth 2
set output out.".png"
set title "σ_{MC} / σ_{EL} of base displacement, roof displacement and roof acceleration" font ",15"
set xlabel "T_s (s)"
set ylabel "σ_{MC} / σ_{EL}"
set xrange [0.062000000000000006:2.0379999999999998]
set grid lw 0.5 lc rgb "#c0c0c0"
set key outside top center horizontal Left reverse samplen 3 spacing 1.1 maxcols 3 font ",13"
set border lw 1
set tics out nomirror
plot \
  1 with lines lw 1.5 lc rgb "#000000" title "equivalent linearization", \
  "fig8a.dat" using 1:($3/$2):($4/$2):($5/$2) with yerrorlines lw 1.5 dt 1 lc rgb "#0072B2" pt 7 ps 1.3 title "yb: Monte Carlo / EL, 95% interval", \
  "fig8a.dat" using 1:($7/$6):($8/$6):($9/$6) with yerrorlines lw 1.5 dt 2 lc rgb "#D55E00" pt 5 ps 1.3 title "y5: Monte Carlo / EL, 95% interval", \
  "fig8a.dat" using 1:($11/$10):($12/$10):($13/$10) with yerrorlines lw 1.5 dt 3 lc rgb "#009E73" pt 9 ps 1.3 title "a5: Monte Carlo / EL, 95% interval"
set terminal pdfcairo size 4.8in,3.4in enhanced font "DejaVu Sans,9" linewidth 1.5
unset title
set key font ",8"
set output out.".pdf"
replot
unset output
