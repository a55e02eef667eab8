# Figures of docs/ACCURACY.md from the data/plot_*.dat files that tables.sh writes (and, for the
# seed means of panel (iv), data/flock_dt{,_seeds}.jsonl through jq):
#   gnuplot -e "dir='tests/bench/accuracy/data'; out='docs/figures'" tests/bench/accuracy/accuracy.gp
if (!exists("dir")) dir = 'tests/bench/accuracy/data'
if (!exists("out")) out = 'docs/figures'
set terminal pngcairo size 1300,950 font "DejaVu Sans,11"
set grid
set key top right

# ---------------------------------------------------------------- accuracy.png: error vs cost
# Series of the default of 8ea12aa and later (solver.late_impacts = first_order), drawn where
# tables.sh found their data: has_data(f) says whether a plot input is there.
has_data(f) = system("[ -s ".f." ] && echo 1 || echo 0") eq "1"
fo_impacts = dir.'/plot_impacts_first_order.dat'
fo_rod = dir.'/plot_rod_first_order.dat'
fo_bed = dir.'/plot_bed_first_order.dat'
fo_flock = dir.'/plot_flock_starts_first_order.dat'
set output out.'/accuracy.png'
set multiplot layout 2,2 title "Error against run time (labels: dt in us; CPU time of one core on a shared machine)"

set title "(i) bouncing bead: impact times vs exact"
set logscale xy
set xlabel "CPU s per simulated s"
set ylabel "median |t - t_{exact}| over 40 heights (us)"
set format y "10^{%T}"
fo_i = has_data(fo_impacts) ? ", fo_impacts u 6:($3 > 0 ? $3*1e6 : 1e-4) w lp pt 9 lc rgb 'dark-green' t 'impact 3, first\\_order (default for beads)'" : ""
eval("plot dir.'/plot_impacts.dat' u 6:($2*1e6) w lp pt 7 t 'impact 2, end\\_of\\_step', '' u 6:($3*1e6) w lp pt 5 t 'impact 3, end\\_of\\_step', '' u 6:($3*1e6):(sprintf('%g', $1*1e6)) w labels offset 1.5,0.7 notitle, '' u 6:($1*1e6) w l dt 2 lc rgb 'gray' t 'dt itself'".fo_i)
unset format y

set title "(ii) single rod: mean speed along the axis"
unset logscale y
set logscale x
set ylabel "v(dt) - v(0.625 us)  (mm/s)"
set key top left
fo_r = has_data(fo_rod) ? ", fo_rod u 4:2:3 w yerrorbars pt 9 lc rgb 'dark-green' t 'first\\_order (default until 12-24), +-1 s.e.'" : ""
eval("plot dir.'/plot_rod.dat' u 4:2:3 w yerrorbars pt 7 t '16 starts x 2 s, end\\_of\\_step, +-1 s.e.', '' u 4:2:(sprintf('%g', $1*1e6)) w labels offset 0,1.2 notitle, 0 w l lc rgb 'gray' notitle".fo_r)

set title "(iii) L = 14 bead bed: mean |v_{xy}| of the beads"
set ylabel "v(dt) - v(0.625 us)  (mm/s)"
fo_b = has_data(fo_bed) ? ", fo_bed u 4:2:3 w yerrorbars pt 9 lc rgb 'dark-green' t 'first\\_order (default for beads), 1 bed, vs its 1.25 us'" : ""
eval("plot dir.'/plot_bed.dat' u 4:2:3 w yerrorbars pt 7 t '3 beds x 1 s after 0.2 s, end\\_of\\_step (0.625 us: 1 x 0.5 s)', '' u 4:2:(sprintf('%g', $1*1e6)) w labels offset 0,1.2 notitle, 0 w l lc rgb 'gray' notitle".fo_b)

set title "(iv) flock scene (106 rods, 4738 beads): rod speed along the axis"
set ylabel "v(dt) - v(1.25 us)  (mm/s)"
vf = real(system("awk 'NR==1 || $1 < m {m = $1; v = $2} END {print v}' ".dir."/plot_flock_dt.dat"))
ef = real(system("awk 'NR==1 || $1 < m {m = $1; e = $3} END {print e}' ".dir."/plot_flock_dt.dat"))
# The five realisations per dt (seed 1 of flock_dt.jsonl, seeds 2-5 of flock_dt_seeds.jsonl), as in
# the second table of (iv) in tables.sh: dt, mean - mean at the smallest dt, s.e. of that
# difference (s.e. over the seeds), mean CPU s per simulated s.
set key bottom left Left reverse
flock_seed_means = "< cat ".dir."/flock_dt.jsonl ".dir."/flock_dt_seeds.jsonl | jq -s -r 'group_by(.dt) | map(map(.rod_along) as $x | ($x|length) as $n | ($x|add/$n) as $m | [.[0].dt, $m, ((($x|map((. - $m)*(. - $m))|add)/($n-1)/$n)|sqrt), (map(.cpu_per_sim_s)|add/length)]) | min_by(.[0]) as $r | .[] | [.[0], .[1] - $r[1], ((.[2]*.[2] + $r[2]*$r[2])|sqrt), .[3]] | @tsv'"
# The independent starts of flock_dt_starts (plot_flock_starts.dat from tables.sh: dt, mean, s.e.,
# ..., CPU s per simulated s in column 8, realisations in column 9), against their own 1.25 us mean
# (the set may include 0.625 us, flock_dt_starts_fine).
fs = dir.'/plot_flock_starts.dat'
starts = ""
if (system("[ -s ".fs." ] && echo 1 || echo 0") eq "1") {
  vs = real(system("awk '$1 > 1.2e-6 && $1 < 1.3e-6 {print $2}' ".fs))
  es = real(system("awk '$1 > 1.2e-6 && $1 < 1.3e-6 {print $3}' ".fs))
  starts = ", fs u 8:($2 - vs):(sqrt($3**2 + es**2)) w yerrorbars pt 9 ps 1.5 lc rgb 'dark-blue' t 'independent starts, 16-40 per dt (60c4ffc), +-1 s.e.'"
}
if (has_data(fo_flock)) {
  vfo = real(system("awk '$1 > 1.2e-6 && $1 < 1.3e-6 {print $2}' ".fo_flock))
  efo = real(system("awk '$1 > 1.2e-6 && $1 < 1.3e-6 {print $3}' ".fo_flock))
  starts = starts.", fo_flock u 8:($2 - vfo):(sqrt($3**2 + efo**2)) w yerrorbars pt 11 ps 1.5 lc rgb 'dark-green' t 'independent starts, first\\_order (default until 12-24), 40-160 per dt, +-1 s.e.'"
}
# time_of_impact (the default since 2026-12-24, (iv m)) against first_order at 0.625 us
in_time = dir.'/plot_flock_starts_in_time.dat'
if (has_data(in_time)) {
  starts = starts.", in_time u 4:2:3 w yerrorbars pt 13 ps 1.5 lc rgb 'orange-red' t 'time\\_of\\_impact, 160 starts (5, 4, 3.125, 2.5 us, left to right)'"
}
plot dir.'/plot_flock_dt.dat' u 6:($2 - vf):(sqrt($3**2 + ef**2)) w yerrorbars pt 7 t "seed 1: 0.5 s after 0.3 s, +-1 s.e. (blocks)", \
     ''                       u 6:($2 - vf):(sprintf("%g", $1*1e6)) w labels offset 0,1.2 notitle, \
     flock_seed_means u 4:2:3 w yerrorbars pt 5 lc rgb "dark-red" t "mean of seeds 1-5 (one start), +-1 s.e. over seeds", \
     ''               u 4:2:(sprintf("%g", $1*1e6)) w labels offset 0,-1.2 tc rgb "dark-red" notitle, \
     0 w l lc rgb "gray" notitle @starts
unset multiplot
set key noreverse Right

# ---------------------------------------------------- accuracy_solver.png: solver knobs, flock
# x: the mean number of Gauss-Seidel sweeps per step (the solver's work; the CPU times of these
# runs are dominated by the machine's load and are in the table).
set output out.'/accuracy_solver.png'
set terminal pngcairo size 1500,480 font "DejaVu Sans,11"
set multiplot layout 1,3 title "Solver knobs on the flock scene, dt = 5 us, 0.3 s from a common start (labels: max sweeps / velocity tolerance / position sweeps)" noenhanced
lab(a,b,c) = sprintf("%d/%g/%d", a, b, c)
unset logscale
set xlabel "mean solver sweeps per step"
set key bottom right
set title "rods: mean speed along the axis"
set ylabel "mm/s"
plot dir.'/plot_solver.dat' u 11:9:10 w yerrorbars pt 7 t "+-1 s.e. (blocks)", \
     '' u 11:9:(lab($1,$2,$3)) w labels offset 0,1 font ",8" noenhanced notitle
set title "beads: mean |v_{xy}|"
plot dir.'/plot_solver.dat' u 11:4:5 w yerrorbars pt 7 t "+-1 s.e. (blocks)", \
     '' u 11:4:(lab($1,$2,$3)) w labels offset 0,1 font ",8" noenhanced notitle
set title "unresolved contacts per step"
set logscale y
set ylabel "per step"
set key top right
plot dir.'/plot_solver.dat' u 11:($6 > 0 ? $6 : 1e-5) w p pt 7 notitle, \
     '' u 11:($6 > 0 ? $6 : 1e-5):(lab($1,$2,$3)) w labels offset 0,1 font ",8" noenhanced notitle
unset multiplot
unset logscale

# ------------------------------------------------ accuracy_tau.png: heading autocorrelation
set output out.'/accuracy_tau.png'
set terminal pngcairo size 1200,480 font "DejaVu Sans,11"
set multiplot layout 1,2 title "Single rod: heading autocorrelation C(t) = <n(t).n(0)> (dt = 5 us)"
set title "C(t) and exp(-t/tau) (dashed)"
unset logscale x
set logscale y
set xlabel "t (s)"
set ylabel "C(t)"
set yrange [0.05:1.05]
set key bottom left
epss = system("awk '{printf \"%s \", $1}' ".dir."/plot_tau.dat")
taus = system("awk '{printf \"%s \", $2}' ".dir."/plot_tau.dat")
n = words(epss)
set xrange [0:20]
plot for [i=1:n] dir.'/plot_tau_curves.dat' index (i-1) u 1:2 w l lw 2 lc i t sprintf("eps = %s", word(epss, i)), \
     for [i=1:n] exp(-x/real(word(taus, i))) w l dt 2 lc i notitle
unset xrange
unset yrange
set title "tau against eps"
set logscale xy
set xlabel "eps (1/mm)"
set ylabel "tau (s)"
set key top right
fit_b = real(system("sed -n 's/.* b = \\([-0-9.]*\\) .*/\\1/p' ".dir."/plot_tau_fit.txt"))
fit_a = real(system("sed -n 's/.*tau = \\([0-9.e-]*\\) s x.*/\\1/p' ".dir."/plot_tau_fit.txt"))
set xrange [0.01:0.5]
plot dir.'/plot_tau.dat' u 1:2:3 w yerrorbars pt 7 t "tau from C(t), jackknife s.e.", \
     ''                  u ($1*1.05):4:5 w yerrorbars pt 6 t "1/D from <dtheta^2>", \
     fit_a * x**fit_b w l t sprintf("fit: eps^{%.2f}", fit_b), \
     fit_a * 0.015**fit_b * (x/0.015)**(-2) w l dt 2 lc rgb "gray" t "eps^{-2}"
unset multiplot
