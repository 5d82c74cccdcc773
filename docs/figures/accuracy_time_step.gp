set terminal svg size 900,380 dynamic font 'sans,11'
set output 'accuracy_time_step.svg'
set multiplot layout 1,2
set logscale xy
set grid
set key top left
set format y '%.0e'
set xlabel 'time step / Rayleigh time'
set ylabel 'relative error'
set title 'Error against time step'
plot 'accuracy_time_step.dat' u 1:3 w lp pt 7 t 'restitution (RMS)', \
     '' u 1:4 w lp pt 6 t 'restitution (max)', \
     '' u 1:5 w lp pt 5 t 'energy, e = 1 gas (max)'
set xlabel 'CPU time [s] (512-sphere gas, same simulated time)'
set key bottom left
set title 'Error against run time'
plot 'accuracy_time_step.dat' u 2:3 w lp pt 7 t 'restitution (RMS)', \
     '' u 2:5 w lp pt 5 t 'energy (max)'
unset multiplot
