set terminal svg size 900,380 dynamic font 'sans,11'
set output 'accuracy_mass_properties.svg'
set multiplot layout 1,2
set logscale xy
set grid
set key bottom left
set format y '%.0e'
set xlabel 'sample points'
set ylabel 'relative error (RMS over 8 seeds)'
set title 'Volume error'
plot 'accuracy_mass_properties.dat' i 0 u 1:3 w lp pt 7 t 'Monte Carlo', \
     '' i 1 u 1:3 w lp pt 5 t 'quasi-Monte Carlo', '' i 2 u 1:3 w lp pt 9 t 'grid'
set xlabel 'CPU time per estimate [s]'
set title 'Principal moment error against run time'
plot 'accuracy_mass_properties.dat' i 0 u 2:4 w lp pt 7 t 'Monte Carlo', \
     '' i 1 u 2:4 w lp pt 5 t 'quasi-Monte Carlo', '' i 2 u 2:4 w lp pt 9 t 'grid'
unset multiplot
