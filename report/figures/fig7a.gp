# gnuplot script for panel fig7a of fig7, written by rfbi figures from figures/fig7.ini.
# σ_{MC} / σ_{EL} of the base displacement (logarithmic axis)
# Plots fig7a.dat; writes out.png and out.pdf (out = "fig7a" unless set).
if (!exists("out")) out = "fig7a"
set encoding utf8
set terminal pngcairo size 1200,800 enhanced font "DejaVu Sans,17" linewidth 2
set output out.".png"
set title "σ_{MC} / σ_{EL} of the base displacement (logarithmic axis)" font ",15"
set xlabel "μ′"
set ylabel "σ_{MC} / σ_{EL}"
set xrange [-0.0030000000000000001:0.153]
set logscale y
set format y "10^{%L}"
set grid lw 0.5 lc rgb "#c0c0c0"
set key outside top center horizontal Left reverse samplen 3 spacing 1.1 maxcols 3 font ",13"
set border lw 1
set tics out nomirror
plot \
  1 with lines lw 1.5 lc rgb "#000000" title "equivalent linearization", \
  "fig7a.dat" using 1:($3/$2):($4/$2):($5/$2) with yerrorlines lw 1.5 dt 1 lc rgb "#0072B2" pt 7 ps 1.3 title "200 samples of 20 s: Monte Carlo / EL, 95% interval"
set terminal pdfcairo size 4.8in,3.4in enhanced font "DejaVu Sans,9" linewidth 1.5
unset title
set key font ",8"
set output out.".pdf"
replot
unset output
