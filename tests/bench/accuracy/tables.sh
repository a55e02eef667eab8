#!/usr/bin/env bash
# Tables of docs/ACCURACY.md from tests/bench/accuracy/data/*.jsonl (written by run_study.sh),
# printed as Markdown; also writes the gnuplot inputs data/plot_*.dat for accuracy.gp.
#   tests/bench/accuracy/tables.sh
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
d=$here/data
# sig2: a positive number to two significant digits (1.1e-4), prepended to the filters that use it
SIG='def sig2: if . == 0 then "0" else (log10|floor) as $e | (. / pow(10;$e) * 10 | round / 10) as $m | "\($m)e\($e)" end; '
# ms(f): mean, standard error and count of f over an array, prepended to the filters that use it
MS='def ms(f): map(f) as $x | ($x|length) as $n | ($x|add/$n) as $m
  | {m: $m, se: (if $n > 1 then (($x|map((. - $m)*(. - $m))|add)/($n-1)/$n)|sqrt else 0 end), n: $n}; '
# pm(s; k): an ms result as "mean +- s.e." rounded to 1/k
PM='def pm(s; k): "\(s.m*k|round/k) +- \(s.se*k|round/k)"; '

echo "### (i) Bouncing bead: impact times against the event-driven reference"
echo
echo "| dt (us) | impact 2, h0 = 0.2 mm (us) | impact 3, h0 = 0.2 mm (us) | median abs. error, impact 2 / 3 (us) | mean abs. error, impact 2 / 3 (us) | heights off by > 0.2 ms (of 40) | CPU s per sim. s |"
echo "|---|---|---|---|---|---|---|"
jq -r '"| \(.dt*1e6) | \(.["h0_0.2"].errors_s[1]*1e6*100|round/100) | \(.["h0_0.2"].errors_s[2]*1e6*100|round/100) | \(.median_abs_error_s[1]*1e6*100|round/100) / \(.median_abs_error_s[2]*1e6*100|round/100) | \(.mean_abs_error_s[1]*1e6*10|round/10) / \(.mean_abs_error_s[2]*1e6*10|round/10) | \(.["heights_off_by_over_0.2ms"]) | \(.cpu_per_sim_s*1000|round/1000) |"' "$d/impacts.jsonl"
jq -r '"\(.dt) \(.median_abs_error_s[1]) \(.median_abs_error_s[2]) \(.mean_abs_error_s[1]) \(.mean_abs_error_s[2]) \(.cpu_per_sim_s)"' "$d/impacts.jsonl" > "$d/plot_impacts.dat"

echo
echo "### (ii) Single rod: mean speed along the axis (16 starts x 2 s after 0.2 s)"
echo
ref=$(jq -s 'min_by(.dt) | [.mean_speed, .speed_error] | @tsv' -r "$d/rod.jsonl")
read -r vref eref <<< "$ref"
echo "Reference: the smallest time step, $(jq -s -r 'min_by(.dt) | "dt = \(.dt*1e6) us: \(.mean_speed*10000|round/10000) +- \(.speed_error*10000|round/10000) mm/s"' "$d/rod.jsonl")."
echo
echo "| dt (us) | mean speed (mm/s) | s.e. over starts | s.d. over starts | head-first starts | v - v_ref (mm/s) | rel. error | kicks per s | CPU s per sim. s |"
echo "|---|---|---|---|---|---|---|---|---|"
jq -r --argjson v "$vref" --argjson e "$eref" "$SIG"'"| \(.dt*1e6) | \(.mean_speed*10000|round/10000) | \(.speed_error|sig2) | \(.speed_sd|sig2) | \(.head_first_starts)/\(.starts) | \((.mean_speed-$v)*10000|round/10000) +- \(((.speed_error*.speed_error+$e*$e)|sqrt)*10000|round/10000) | \((.mean_speed-$v)/$v*100000|round/1000) % | \([.per_seed[].kicks_per_s]|add/length|round) | \(.cpu_per_sim_s*1000|round/1000) |"' "$d/rod.jsonl"
jq -r --argjson v "$vref" --argjson e "$eref" '"\(.dt) \(.mean_speed-$v) \((.speed_error*.speed_error+$e*$e)|sqrt) \(.cpu_per_sim_s) \(.mean_speed) \(.speed_error)"' "$d/rod.jsonl" > "$d/plot_rod.dat"

for scheme in "" _first_order; do
  [[ -s $d/rod_mu_e$scheme.jsonl ]] || continue
  echo
  label=${scheme#_}
  echo "Rod-plate e and mu (dt = 5 us, 16 starts x 2 s, late impacts ${label:-end_of_step}; the default is e = 0.1, mu = 0.03):"
  echo
  echo "| setting | mean speed (mm/s) | s.e. | s.d. over starts | head-first starts |"
  echo "|---|---|---|---|---|"
  jq -r "$SIG"'"| \(.sets|join(" ")) | \(.mean_speed*1000|round/1000) | \(.speed_error|sig2) | \(.speed_sd|sig2) | \(.head_first_starts)/\(.starts) |"' "$d/rod_mu_e$scheme.jsonl"
done

echo
echo "### (iii) L = 14 bead bed: mean horizontal bead speed (beads only, Phi_b = 0.60)"
echo
# Three independent beds (seeds 1-3) per dt: bed.jsonl (seed 1) and bed_seeds.jsonl (2, 3).
# plus the default-threshold run at 0.625 us of bed_threshold.jsonl (seed 1, 0.5 s).
beds=$( { cat "$d/bed.jsonl" "$d/bed_seeds.jsonl"; jq -c 'select(.sets == [])' "$d/bed_threshold.jsonl"; } 2>/dev/null | jq -s -c '
  group_by(.dt) | map({dt: .[0].dt, v: map(.mean_vxy), blk: map(.vxy_error), cpu: map(.cpu_per_sim_s),
    wall: map(.wall_per_sim_s), contacts: (map(.contacts_per_step)|add/length),
    overlap: (map(.max_overlap_over_diameter)|max)})
  | map(. + {n: (.v|length), mean: (.v|add/length)})
  | map(. + {se: (if .n > 1 then ((.v|map(. - 0)|. as $x | ($x|map(.*.)|add) - (($x|add)*($x|add)/($x|length)))/(.n-1)/.n|sqrt) else .blk[0] end),
             cpu_mean: (.cpu|add/length), wall_mean: (.wall|add/length)})
  | sort_by(-.dt)')
read -r vref eref <<< "$(jq -r 'min_by(.dt) | "\(.mean) \(.se)"' <<< "$beds")"
echo "Reference: the smallest time step, $(jq -r 'min_by(.dt) | "dt = \(.dt*1e6) us: \(.mean*1000|round/1000) +- \(.se*1000|round/1000) mm/s (\(.n) bed(s); the error is the s.e. over beds, or the block error for one bed)"' <<< "$beds")."
echo
echo "| dt (us) | <\|v_xy\|> per bed, seeds 1 / 2 / 3 (mm/s) | block error of one bed | mean of the beds (mm/s) | s.e. over beds | v - v_ref (mm/s) | rel. error | contacts per step | max overlap / d | CPU s per sim. s | wall s per sim. s |"
echo "|---|---|---|---|---|---|---|---|---|---|---|"
jq -r --argjson v "$vref" --argjson e "$eref" "$SIG"'.[] | "| \(.dt*1e6) | \(.v|map(.*1000|round/1000|tostring)|join(" / ")) | \(.blk|add/length*1000|round/1000) | \(.mean*1000|round/1000) | \(.se*1000|round/1000) | \((.mean-$v)*1000|round/1000) +- \(((.se*.se+$e*$e)|sqrt)*1000|round/1000) | \((.mean-$v)/$v*10000|round/100) % | \(.contacts*10|round/10) | \(.overlap|sig2) | \(.cpu_mean*10|round/10) | \(.wall_mean*10|round/10) |"' <<< "$beds"
jq -r --argjson v "$vref" --argjson e "$eref" '.[] | "\(.dt) \(.mean-$v) \((.se*.se+$e*$e)|sqrt) \(.cpu_mean) \(.mean) \(.se)"' <<< "$beds" > "$d/plot_bed.dat"
if [[ -s $d/bed_threshold.jsonl ]]; then
  echo
  echo "Restitution threshold swapped between dt = 2.5 and 1.25 us, and one bed at 0.625 us (seed 1):"
  echo
  echo "| dt (us) | solver.restitution_threshold (mm/s) | <\|v_xy\|> (mm/s) | block error | seconds measured |"
  echo "|---|---|---|---|---|"
  jq -r '"| \(.dt*1e6) | \(if (.sets|length) > 0 then .sets[0]|split("=")[1] else "default (\(2*7.4407*9810*.dt*1000|round/1000))" end) | \(.mean_vxy*1000|round/1000) | \(.vxy_error*1000|round/1000) | \(.seconds) |"' "$d/bed_threshold.jsonl"
fi

if [[ -s $d/flock_dt.jsonl ]]; then
  echo
  echo "### (iv) Flock scene (L = 14, Phi_r = 0.11, Phi_b = 0.60) against dt, default solver"
  echo
  echo "| dt (us) | bead <\|v_xy\|> (mm/s) | rod <\|v_xy\|> (mm/s) | rod speed along axis (mm/s) | unresolved per step | energy clamps per step | max overlap / d | mean sweeps per step | CPU s per sim. s |"
  echo "|---|---|---|---|---|---|---|---|---|"
  jq -r "$SIG"'"| \(.dt*1e6) | \(.bead_vxy*1000|round/1000) +- \(.bead_vxy_error*1000|round/1000) | \(.rod_vxy*1000|round/1000) +- \(.rod_vxy_error*1000|round/1000) | \(.rod_along*1000|round/1000) +- \(.rod_along_error*1000|round/1000) | \(.unresolved_per_step|sig2) | \(.energy_clamps_per_step) | \(.max_overlap_over_diameter|sig2) | \(.mean_sweeps_per_step*100|round/100) | \(.cpu_per_sim_s*100|round/100) |"' "$d/flock_dt.jsonl"
  jq -r '"\(.dt) \(.rod_along) \(.rod_along_error) \(.bead_vxy) \(.bead_vxy_error) \(.cpu_per_sim_s)"' "$d/flock_dt.jsonl" > "$d/plot_flock_dt.dat"
fi

if [[ -s $d/flock_dt.jsonl && -s $d/flock_dt_seeds.jsonl ]]; then
  # Five realisations per dt: seed 1 of flock_dt.jsonl and seeds 2-5 of flock_dt_seeds.jsonl (same
  # 0.3 s start per dt); mean and s.e. over them, relative to the smallest dt. accuracy.gp reads
  # the same means through flock_seed_means (defined there).
  echo
  echo "Five realisations per dt (the table's seed 1 and seeds 2-5), mean and standard error over them,"
  echo "relative to 1.25 us:"
  echo
  echo "| dt (us) | rod speed along axis, seeds 1 / 2 / 3 / 4 / 5 (mm/s) | mean (mm/s) | v - v(1.25 us), relative | bead <\|v_xy\|> (mm/s) | relative | unresolved per step | max overlap / d, min - max | CPU s per sim. s, mean |"
  echo "|---|---|---|---|---|---|---|---|---|"
  cat "$d/flock_dt.jsonl" "$d/flock_dt_seeds.jsonl" | jq -s -r "$SIG$MS"'
    group_by(.dt) | map({dt: .[0].dt, per: map(.rod_along*100|round/100|tostring)|join(" / "),
      a: ms(.rod_along), b: ms(.bead_vxy), u: (map(.unresolved_per_step)|add/length),
      o: "\(map(.max_overlap_over_diameter)|min|sig2) - \(map(.max_overlap_over_diameter)|max|sig2)",
      c: (map(.cpu_per_sim_s)|add/length)}) | min_by(.dt) as $r | sort_by(-.dt)[]
    | "| \(.dt*1e6) | \(.per) | \(.a.m*1000|round/1000) +- \(.a.se*1000|round/1000) | \((.a.m-$r.a.m)/$r.a.m*1000|round/10) +- \(((.a.se*.a.se+$r.a.se*$r.a.se)|sqrt)/$r.a.m*1000|round/10) % | \(.b.m*1000|round/1000) +- \(.b.se*1000|round/1000) | \((.b.m-$r.b.m)/$r.b.m*10000|round/100) % | \(.u|sig2) | \(.o) | \(.c*10|round/10) |"'
fi

if [[ -s $d/flock_solver.jsonl ]]; then
  echo
  echo "### Solver knobs on the flock scene (dt = 5 us, common start after 0.3 s, 0.3 s each)"
  echo
  echo "| max_sweeps | velocity_tolerance (mm/s) | position_sweeps | bead <\|v_xy\|> (mm/s) | rod speed along axis (mm/s) | unresolved per step | max overlap / d | mean sweeps per step | solve / projection share of the step | CPU s per sim. s |"
  echo "|---|---|---|---|---|---|---|---|---|---|"
  jq -r "$SIG"'"| \(.max_sweeps) | \(.velocity_tolerance) | \(.position_sweeps) | \(.bead_vxy*1000|round/1000) +- \(.bead_vxy_error*1000|round/1000) | \(.rod_along*100|round/100) +- \(.rod_along_error*100|round/100) | \(.unresolved_per_step|sig2) | \(.max_overlap_over_diameter|sig2) | \(.mean_sweeps_per_step*100|round/100) | \(if .stage_fractions then "\(.stage_fractions.solve*100|round) % / \(.stage_fractions.projection*100|round) %" else "-" end) | \(.cpu_per_sim_s*10|round/10) |"' "$d/flock_solver.jsonl"
  jq -r '"\(.max_sweeps) \(.velocity_tolerance) \(.position_sweeps) \(.bead_vxy) \(.bead_vxy_error) \(.unresolved_per_step) \(.max_overlap_over_diameter) \(.cpu_per_sim_s) \(.rod_along) \(.rod_along_error) \(.mean_sweeps_per_step) \(.stage_fractions.solve // "NaN") \(.stage_fractions.projection // "NaN")"' "$d/flock_solver.jsonl" > "$d/plot_solver.dat"
fi

# The heading autocorrelation table, its plot inputs and the fit of tau ~ eps^b, for one set:
# tau_tables SUFFIX HEADING reads tau$SUFFIX.jsonl and tau_dt$SUFFIX.jsonl (if present).
tau_tables() {
  local suffix=$1 heading=$2
  echo
  echo "### $heading"
  echo
  echo "| eps (1/mm) | starts x s | tau from C(t) (s) | tau = 1/D from <dtheta^2> (s) | fit window (s) | C at window end | mean speed (mm/s) | starts with mean speed > 0 | kicks per s | CPU s per sim. s |"
  echo "|---|---|---|---|---|---|---|---|---|---|"
  for f in tau$suffix tau_dt$suffix; do
    [[ -s $d/$f.jsonl ]] || continue
    jq -r '"| \(.eps)\(if .dt != 5e-6 then " (dt \(.dt*1e6) us)" else "" end) | \(.starts) x \(.seconds) | \(.tau|tostring|.[0:6]) +- \(.tau_error|tostring|.[0:5]) | \(.tau_msd|tostring|.[0:6]) +- \(.tau_msd_error|tostring|.[0:5]) | \(.fit_window*100|round/100) | \(.C_at_window_end*1000|round/1000) | \(.mean_speed*100|round/100) +- \(.speed_error*100|round/100) | \([.per_seed[]|select(.speed>0)]|length)/\(.starts) | \(.kicks_per_s|round) | \(.cpu_per_sim_s*1000|round/1000) |"' "$d/$f.jsonl"
  done
  jq -r '"\(.eps) \(.tau) \(.tau_error) \(.tau_msd) \(.tau_msd_error)"' "$d/tau$suffix.jsonl" > "$d/plot_tau$suffix.dat"
  : > "$d/plot_tau_curves$suffix.dat"
  jq -r '"# eps \(.eps) tau \(.tau)\n" + ([.curve[]|"\(.[0]) \(.[1])"]|join("\n")) + "\n\n"' "$d/tau$suffix.jsonl" >> "$d/plot_tau_curves$suffix.dat"
  # Weighted least squares of ln tau = a + b ln eps (sigma = error / tau), chi^2-scaled error.
  echo
  jq -s -r '
    [.[] | {x: (.eps|log), y: (.tau|log), w: (1 / ((.tau_error/.tau) * (.tau_error/.tau)))}] as $p
    | ($p|map(.w)|add) as $sw | ($p|map(.w*.x)|add) as $sx | ($p|map(.w*.y)|add) as $sy
    | ($p|map(.w*.x*.x)|add) as $sxx | ($p|map(.w*.x*.y)|add) as $sxy
    | ($sw*$sxx - $sx*$sx) as $det | (($sw*$sxy - $sx*$sy)/$det) as $b | (($sy - $b*$sx)/$sw) as $a
    | ($p|map(.w*(.y-$a-$b*.x)*(.y-$a-$b*.x))|add) as $chi2
    | (($sw/$det) * ([1, $chi2/(($p|length)-2)]|max) | sqrt) as $sb
    | "Fit of tau from C(t): tau = \($a|exp|tostring|.[0:6]) s x (eps / (1/mm))^b with b = \($b*1000|round/1000) +- \($sb*1000|round/1000) (chi^2 = \($chi2*100|round/100) for \($p|length) points; error scaled by sqrt(chi^2/dof) when > 1)."
  ' "$d/tau$suffix.jsonl" | tee "$d/plot_tau_fit$suffix.txt"
}
[[ ! -s $d/tau.jsonl ]] ||
  tau_tables "" "Single rod: heading autocorrelation time against eps (dt = 5 us, end_of_step)"
[[ ! -s $d/tau_first_order.jsonl ]] ||
  tau_tables _first_order "Single rod: heading autocorrelation time against eps (dt = 5 us, first_order)"

# Tables of a set of fully independent realisations (flock --independent): per seed its own random
# start, transient and measurement. Arguments: heading, file for the plot data ('' for none), file of
# JSON lines, and the reference time step in s (default 1.25e-6; it must be one of the file's).
independent_starts_tables() {
  local heading=$1 plot=$2 input=$3 ref=${4:-1.25e-6} starts
  # Fully independent realisations (flock --independent): per seed its own random start, transient
  # and measurement (flock_dt_starts: 5, 2.5, 1.25 us; flock_dt_starts_fine: 0.625 us, if run).
  # Mean and s.e. over the seeds per dt; differences to the reference dt with the s.e. of
  # the difference of two independent means, sqrt(se^2 + se_ref^2), and a 95 % interval
  # diff +- t * se with Student's t at Welch's degrees of freedom (Cornish-Fisher expansion).
  starts=$(jq -s -c "$MS"'
    map(select(.summary|not)) | group_by(.dt) | map({dt: .[0].dt, n: length,
      seeds: (map(.seed)|sort|"\(first)-\(last)"),
      a: ms(.rod_along), r: ms(.rod_vxy), b: ms(.bead_vxy), u: ms(.unresolved_per_step),
      o: ms(.max_overlap_over_diameter), omax: (map(.max_overlap_over_diameter)|max),
      k: ms(.energy_clamps_per_step), c: ms(.cpu_per_sim_s), w: ms(.wall_per_sim_s),
      loads: (map(.load|split(" ")[0]|tonumber?)|if length > 0 then "\(min) - \(max)" else "not recorded" end)}) | sort_by(-.dt)' \
    "$input")
  echo
  echo "### $heading"
  echo
  echo "Per dt, mean +- standard error over the independent realisations (each its own random start, 0.3 s transient, 0.5 s measured; seeds $(jq -r 'map("\(.seeds) at \(.dt*1e6) us")|join(", ")' <<< "$starts")):"
  echo
  echo "| dt (us) | realisations | rod speed along axis (mm/s) | rod <\|v_xy\|> (mm/s) | bead <\|v_xy\|> (mm/s) | unresolved per step | max overlap / d, mean (max) | energy clamps per step | CPU s per sim. s | wall s per sim. s |"
  echo "|---|---|---|---|---|---|---|---|---|---|"
  jq -r "$SIG"'.[] | "| \(.dt*1e6) | \(.n) | \(.a.m*1000|round/1000) +- \(.a.se*1000|round/1000) | \(.r.m*1000|round/1000) +- \(.r.se*1000|round/1000) | \(.b.m*1000|round/1000) +- \(.b.se*1000|round/1000) | \(.u.m|sig2) +- \(.u.se|sig2) | \(.o.m|sig2) +- \(.o.se|sig2) (\(.omax|sig2)) | \(.k.m) +- \(.k.se) | \(.c.m*100|round/100) +- \(.c.se*100|round/100) | \(.w.m*100|round/100) |"' <<< "$starts"
  echo
  echo "Difference to $(jq -n "$ref*1e6") us (dt - ref), its standard error sqrt(se^2 + se_ref^2), in units of that s.e., relative to the reference's mean, and the 95 % interval of the relative difference:"
  echo
  echo "| dt (us) | observable | difference | s.e. of difference | difference / s.e. | relative | 95 % interval, relative |"
  echo "|---|---|---|---|---|---|---|"
  jq -r --argjson ref "$ref" "$SIG"'
    def t975(df): 1.959964 as $z | $z + ($z*$z*$z + $z)/(4*df) + (5*pow($z;5) + 16*$z*$z*$z + 3*$z)/(96*df*df);
    def fmt: if (.|fabs) >= 0.01 or . == 0 then (.*1000|round/1000|tostring) else sig2 end;
    def num: if . < 0 then "-" + (-. | fmt) else fmt end;
    (map(select((.dt - $ref)|fabs < 1e-12))[0]) as $r | .[] | select(.dt != $r.dt) as $x
    | [["rod speed along axis (mm/s)", "a"], ["rod <|v_xy|> (mm/s)", "r"], ["bead <|v_xy|> (mm/s)", "b"],
       ["unresolved per step", "u"], ["max overlap / d", "o"], ["energy clamps per step", "k"],
       ["CPU s per sim. s", "c"]][]
    | .[1] as $key | .[0] as $name | $x[$key] as $p | $r[$key] as $q
    | ($p.m - $q.m) as $diff | (($p.se*$p.se + $q.se*$q.se)|sqrt) as $se
    | (if $se > 0 then (($p.se*$p.se + $q.se*$q.se)*($p.se*$p.se + $q.se*$q.se)
        / (pow($p.se;4)/($p.n-1) + pow($q.se;4)/($q.n-1))) else 1e9 end) as $df
    | t975($df) as $t
    | "| \($x.dt*1e6) | \($name|gsub("\\|"; "\\|")) | \($diff|num) | \($se|num) | \(if $se > 0 then ($diff/$se*10|round/10) else "-" end) | \(if $q.m != 0 then "\($diff/$q.m*1000|round/10) % +- \($se/$q.m*1000|round/10) %" else "-" end) | \(if $q.m != 0 and $se > 0 then "\(($diff - $t*$se)/$q.m*1000|round/10) to \(($diff + $t*$se)/$q.m*1000|round/10) %" else "-" end) |"' <<< "$starts"
  echo
  echo "Rod speed along the axis between successive time steps (independent sets): $(jq -r '[range(0; length-1) as $i | .[$i] as $p | .[$i+1] as $q
    | (($p.a.se*$p.a.se + $q.a.se*$q.a.se)|sqrt) as $se
    | "\($p.dt*1e6) - \($q.dt*1e6) us: \(($p.a.m-$q.a.m)*1000|round/1000) +- \($se*1000|round/1000) mm/s (\(($p.a.m-$q.a.m)/$se*10|round/10) s.e.)"] | join("; ")' <<< "$starts")."
  [[ -z $plot ]] || jq -r '.[] | "\(.dt) \(.a.m) \(.a.se) \(.b.m) \(.b.se) \(.r.m) \(.r.se) \(.c.m) \(.n)"' <<< "$starts" > "$plot"
}

if [[ -s $d/flock_dt_starts.jsonl ]]; then
  # (iv b): engine 60c4ffc, dt-proportional restitution threshold; flock_dt_starts: 5, 2.5, 1.25 us;
  # flock_dt_starts_fine: 0.625 us, if run.
  independent_starts_tables "(iv b) Flock scene: independent starts" "$d/plot_flock_starts.dat" \
    <(cat "$d/flock_dt_starts.jsonl" "$d/flock_dt_starts_fine.jsonl" 2>/dev/null)
fi
if [[ -s $d/flock_dt_starts.jsonl && -s $d/flock_dt_starts_cdba27b.jsonl ]]; then
  # (iv c): the threshold fixed at its 5 us value below 5 us (engine cdba27b); the 5 us rows of
  # (iv b) have that threshold too and are reused.
  independent_starts_tables "(iv c) Flock scene: independent starts, threshold fixed" "" \
    <(jq -c 'select(.dt == 5e-6)' "$d/flock_dt_starts.jsonl"; cat "$d/flock_dt_starts_cdba27b.jsonl")
fi

if [[ -s $d/rods_starts.jsonl ]]; then
  # (iv d): the flock's rods without beads, independent starts.
  independent_starts_tables "(iv d) The flock's rods alone (Phi_b = 0): independent starts" "" "$d/rods_starts.jsonl"
fi
if [[ -s $d/kick.jsonl ]]; then
  echo
  echo "### (iv d) The single rod knocked off its cycle"
  echo
  echo "| kick | dt (us) | speed before (mm/s) | lost per kick (mm) | reversed (% of kicks) | CPU s |"
  echo "|---|---|---|---|---|---|"
  jq -r '"| \(.kick_type) \(.kick) \(if .kick_type == "along" or .kick_type == "vz" then "mm/s" else "rad/s" end) | \(.dt*1e6) | \(.speed_before*1000|round/1000) | \(.lost_mm*1000|round/1000) +- \(.lost_mm_error*1000|round/1000) | \(.reversed_fraction*1000|round/10) +- \(.reversed_fraction_error*1000|round/10) | \(.cpu_s|round) |"' "$d/kick.jsonl"
fi

if [[ -s $d/kick_transitions.jsonl ]]; then
  echo
  echo "### (iv i) The lone rod knocked without noise: transitions between its cycles"
  echo
  echo "| kick | dt (us) | settings | head -> tail (of kicks from head first) | tail -> head (of kicks from tail first) | tail first after kicks (%) | CPU s |"
  echo "|---|---|---|---|---|---|---|"
  jq -r '"| \(.kick_type) \(.kick) | \(.dt*1e6) | \([.sets[] | select(. != "noise.eps=0")] | join(", ")) | \(.head_to_tail) / \(.kicks_from_head_first) | \(.tail_to_head) / \(.kicks_from_tail_first) | \(.reversed_fraction*1000|round/10) | \(.cpu_s|round) |"' "$d/kick_transitions.jsonl"
fi

# The default of 8ea12aa and later (solver.late_impacts = first_order): the sections re-run with
# it, as plot inputs beside end_of_step's (accuracy.gp draws both) and the mixture's table.
if [[ -s $d/impacts_first_order.jsonl ]]; then
  jq -r '"\(.dt) \(.median_abs_error_s[1]) \(.median_abs_error_s[2]) \(.mean_abs_error_s[1]) \(.mean_abs_error_s[2]) \(.cpu_per_sim_s)"' "$d/impacts_first_order.jsonl" > "$d/plot_impacts_first_order.dat"
fi
if [[ -s $d/rod_first_order.jsonl ]]; then
  read -r vref eref <<< "$(jq -s -r 'min_by(.dt) | [.mean_speed, .speed_error] | @tsv' "$d/rod_first_order.jsonl")"
  jq -r --argjson v "$vref" --argjson e "$eref" '"\(.dt) \(.mean_speed-$v) \((.speed_error*.speed_error+$e*$e)|sqrt) \(.cpu_per_sim_s) \(.mean_speed) \(.speed_error)"' "$d/rod_first_order.jsonl" > "$d/plot_rod_first_order.dat"
fi
if [[ -s $d/bed_first_order.jsonl ]]; then
  read -r vref eref <<< "$(jq -s -r 'min_by(.dt) | [.mean_vxy, .vxy_error] | @tsv' "$d/bed_first_order.jsonl")"
  jq -r --argjson v "$vref" --argjson e "$eref" '"\(.dt) \(.mean_vxy-$v) \((.vxy_error*.vxy_error+$e*$e)|sqrt) \(.cpu_per_sim_s) \(.mean_vxy) \(.vxy_error)"' "$d/bed_first_order.jsonl" > "$d/plot_bed_first_order.dat"
fi
if [[ -s $d/flock_dt_starts_first_order.jsonl ]]; then
  independent_starts_tables "(iv e) Flock scene with first_order late impacts: independent starts" \
    "$d/plot_flock_starts_first_order.dat" "$d/flock_dt_starts_first_order.jsonl"
fi
if [[ -s $d/rods_starts_first_order.jsonl ]]; then
  independent_starts_tables "(iv e) The flock's rods alone with first_order late impacts: independent starts" \
    "" "$d/rods_starts_first_order.jsonl"
fi
if [[ -s $d/solver_starts.jsonl && -s $d/flock_dt_starts_first_order.jsonl ]]; then
  # Solver knobs at the default 2.5 us: each knob's independent starts against the default solver's
  # runs of the same seeds (flock_dt_starts_first_order at 2.5 us), paired by seed: the start is the
  # same, so the pair's difference is free of most of the scatter between starts.
  echo
  echo "### Solver knobs at dt = 2.5 us: independent starts, paired by seed with the default solver"
  echo
  echo "| setting | starts | rod speed along axis (mm/s) | paired difference (mm/s) | bead <\|v_xy\|>, paired difference (mm/s) | tail first, paired difference | unresolved per step | max overlap / d (mean) | mean sweeps per step | solve / projection share | CPU s per sim. s |"
  echo "|---|---|---|---|---|---|---|---|---|---|---|"
  jq -s -r "$SIG$MS$PM"'
    (map(select(.summary|not)) | group_by(.sets | map(select(startswith("seed=")|not)) | join(","))) as $groups
    | ($default | map(select((.dt - 2.5e-6)|fabs < 1e-12))
       | map({key: (.seed|tostring), value: .}) | from_entries) as $ref
    | $groups[] as $g
    | ($g | map(select($ref[.seed|tostring]))) as $p
    | ($p | map(. as $x | $ref[$x.seed|tostring] as $r
        | {a: .rod_along, da: (.rod_along - $r.rod_along), db: (.bead_vxy - $r.bead_vxy),
           dr: (.rod_reversed_fraction - $r.rod_reversed_fraction), u: .unresolved_per_step,
           o: .max_overlap_over_diameter, s: .mean_sweeps_per_step, c: .cpu_per_sim_s,
           fs: .stage_fractions.solve, fp: .stage_fractions.projection})) as $q
    | "| \($g[0].sets|map(select(startswith("solver.")))|join(", ")) | \($q|length) | \($q|ms(.a)|pm(.;1000)) | \($q|ms(.da)|pm(.;1000)) | \($q|ms(.db)|pm(.;1000)) | \($q|ms(.dr*100)|pm(.;10)) % | \($q|ms(.u).m|sig2) | \($q|ms(.o).m|sig2) | \($q|ms(.s).m*100|round/100) | \($q|ms(.fs).m*100|round) % / \($q|ms(.fp).m*100|round) % | \($q|ms(.c).m*100|round/100) |"
  ' --slurpfile default "$d/flock_dt_starts_first_order.jsonl" "$d/solver_starts.jsonl"
  jq -s -r "$SIG$MS"'
    map(select(.dt != null and ((.dt - 2.5e-6)|fabs < 1e-12) and .seed <= 32 and (.sets|map(startswith("solver."))|any|not)))
    | "| default (max_sweeps 50, velocity_tolerance 1e-6 mm/s, position_sweeps 20) | \(length) | \(ms(.rod_along).m*1000|round/1000) | - | - | - | \(ms(.unresolved_per_step).m|sig2) | \(ms(.max_overlap_over_diameter).m|sig2) | \(ms(.mean_sweeps_per_step).m*100|round/100) | \(ms(.stage_fractions.solve).m*100|round) % / \(ms(.stage_fractions.projection).m*100|round) % | \(ms(.cpu_per_sim_s).m*100|round/100) |"
  ' "$d/flock_dt_starts_first_order.jsonl"
fi
if [[ -s $d/rods_probes.jsonl ]]; then
  # (iv e) probes: the rods alone with one model setting changed; the 5 us - 2.5 us step of the rods'
  # speed along the axis and of the share running tail first, against the defaults' (rods_starts_first_order).
  echo
  echo "### (iv e) What the rods' 5 us error depends on (rods alone, 5 against 2.5 us)"
  echo
  echo "| setting | starts per dt | speed along axis, 5 / 2.5 us (mm/s) | step (mm/s) | tail first, 5 / 2.5 us | step |"
  echo "|---|---|---|---|---|---|"
  jq -s -r "$MS"'
    def row(name): (map(select(.dt == 5e-6))) as $a | (map(select((.dt - 2.5e-6)|fabs < 1e-12))) as $b
      | ($a|ms(.rod_along)) as $va | ($b|ms(.rod_along)) as $vb
      | ($a|ms(.rod_reversed_fraction*100)) as $ra | ($b|ms(.rod_reversed_fraction*100)) as $rb
      | "| \(name) | \($va.n) / \($vb.n) | \($va.m*1000|round/1000) / \($vb.m*1000|round/1000) | \(($va.m-$vb.m)*1000|round/1000) +- \((($va.se*$va.se+$vb.se*$vb.se)|sqrt)*1000|round/1000) | \($ra.m*10|round/10) / \($rb.m*10|round/10) % | \(($ra.m-$rb.m)*10|round/10) +- \((($ra.se*$ra.se+$rb.se*$rb.se)|sqrt)*10|round/10) % |";
    (.[0] | map(select(.sets|map(startswith("beads.area_fraction"))|any)) | row("defaults (rods_starts_first_order)")),
    (.[1] | group_by(.sets|map(select(startswith("seed=") or startswith("beads.") | not))|join(","))[]
      | row(.[0].sets|map(select(startswith("seed=") or startswith("beads.") | not))|join(", ")))
  ' <(jq -s -c 'map(select(.dt == 5e-6 or ((.dt - 2.5e-6)|fabs < 1e-12)))' "$d/rods_starts_first_order.jsonl") \
    <(jq -s -c '.' "$d/rods_probes.jsonl")
fi
# (iv f) late times: from a random start, per dt the mean over seeds (+- s.e.) of the share of rods
# running tail first and of their speed along the axis in columns of WIDTH s (default 1; each the
# mean of WIDTH / block blocks of accuracy_study flock --block); late_tables HEADING FILE [WIDTH]
late_tables() {
  local heading=$1 input=$2 width=${3:-1} seconds columns header="| dt (us) | starts | quantity |"
  seconds=$(jq -s '.[0].seconds | floor' "$input")
  columns=$((seconds / width))
  for ((k = 0; k < columns; ++k)); do header+=" $((k * width))-$(((k + 1) * width)) s |"; done
  echo
  echo "### $heading"
  echo
  echo "$header"
  echo "|---|---|---$(printf '|---%.0s' $(seq "$columns"))|"
  jq -s -r --argjson width "$width" "$MS$PM"'
    def column($k; $per): .[$k * $per : ($k + 1) * $per] | add / $per;
    group_by(.dt) | sort_by(-.[0].dt) | .[] | . as $g
    | ($width / $g[0].block | round) as $per
    | ([range(0; ($g[0].rod_reversed_blocks|length) / $per)]) as $columns
    | "| \($g[0].dt*1e6) | \($g|length) | tail first (%) | "
        + ($columns | map(. as $k | $g | ms(.rod_reversed_blocks | column($k; $per) * 100) | pm(.; 1)) | join(" | ")) + " |",
      "| \($g[0].dt*1e6) | \($g|length) | along axis (mm/s) | "
        + ($columns | map(. as $k | $g | ms(.rod_along_blocks | column($k; $per)) | pm(.; 100)) | join(" | ")) + " |",
      (select($g[0].polar_order_blocks)
       | "| \($g[0].dt*1e6) | \($g|length) | P of the heads | "
           + ($columns | map(. as $k | $g | ms(.polar_order_blocks | column($k; $per)) | pm(.; 100)) | join(" | ")) + " |",
         "| \($g[0].dt*1e6) | \($g|length) | P of the motion | "
           + ($columns | map(. as $k | $g | ms(.motion_order_blocks | column($k; $per)) | pm(.; 100)) | join(" | ")) + " |")
  ' "$input"
}
[[ ! -s $d/late_rods.jsonl ]] ||
  late_tables "(iv f) The rods alone over 8 s from a random start (first_order)" "$d/late_rods.jsonl"
[[ ! -s $d/late_mixture.jsonl ]] ||
  late_tables "(iv f) The mixture's rods over 8 s from a random start (first_order)" "$d/late_mixture.jsonl"
[[ ! -s $d/late_long.jsonl ]] ||
  late_tables "(iv f) The rods alone over 32 s from a random start (first_order), 4 s columns" "$d/late_long.jsonl" 4
[[ ! -s $d/late_long_finest.jsonl ]] ||
  late_tables "(iv f) The rods alone over 16 s at 0.15625 us (first_order), 4 s columns" "$d/late_long_finest.jsonl" 4
[[ ! -s $d/late_long_eps0.jsonl ]] ||
  late_tables "(iv f) The rods alone over 16 s without noise (eps = 0), 4 s columns" "$d/late_long_eps0.jsonl" 4
[[ ! -s $d/late_long_e067.jsonl ]] ||
  late_tables "(iv i) The rods alone over 16 s without noise at rod-plate e = 0.067, 4 s columns" "$d/late_long_e067.jsonl" 4
if [[ -s $d/late_long_finest_more.jsonl && -s $d/late_long_fine_more.jsonl ]]; then
  # four starts at each step: seeds 1-2 of late_long (0.3125 us, its first 16 s) and of
  # late_long_finest, seeds 3-4 of the _more sections
  four=$(mktemp)
  jq -c 'select(.dt == 3.125e-7 and .seed <= 2) | .seconds = 16 | .rod_reversed_blocks |= .[0:32]
         | .rod_along_blocks |= .[0:32]' "$d/late_long.jsonl" > "$four"
  cat "$d/late_long_finest.jsonl" "$d/late_long_finest_more.jsonl" "$d/late_long_fine_more.jsonl" >> "$four"
  late_tables "(iv f) The rods alone over 16 s at 0.3125 and 0.15625 us, four starts each (first_order), 4 s columns" "$four" 4
  rm -f "$four"
fi
for probe in mu0 e0; do
  [[ ! -s $d/late_probe_rod_rod_$probe.jsonl ]] ||
    late_tables "(iv f) The rods alone over 12 s at 0.3125 us with rod-rod ${probe/0/ = 0} (first_order), 4 s columns" \
      "$d/late_probe_rod_rod_$probe.jsonl" 4
done
[[ ! -s $d/late_long_end_of_step.jsonl ]] ||
  late_tables "(iv f) The rods alone over 32 s from a random start (end_of_step), 4 s columns" "$d/late_long_end_of_step.jsonl" 4
[[ ! -s $d/late_lone.jsonl ]] ||
  late_tables "(iv f) One rod alone over 32 s from a random start (first_order), 4 s columns" "$d/late_lone.jsonl" 4
[[ ! -s $d/late_order.jsonl ]] ||
  late_tables "(iv h) The flock state at L = 10 over 32 s from the aligned start (first_order), 4 s columns" "$d/late_order.jsonl" 4
# (iv f) a lone rod's switches between its cycles: each --block counted tail first when more than
# half of its samples are; per dt, over all starts, the time tail first and the switches per
# second spent in the cycle left; switch_table HEADING FILE...
switch_table() {
  local heading=$1
  shift
  echo
  echo "### $heading"
  echo
  echo "| dt (us) | sub-steps | starts | time tail first | head -> tail (events / s head first) | tail -> head (events / s tail first) |"
  echo "|---|---|---|---|---|---|"
  cat "$@" | jq -s -r '
    def flags: .rod_reversed_blocks | map(. > 0.5);
    def switches($from): [range(1; length) as $i | select(.[$i - 1] == $from and .[$i] != $from)] | length;
    def substeps: (.sets | map(select(startswith("solver.rod_plate_substeps=")) | ltrimstr("solver.rod_plate_substeps=") | tonumber) | .[0]) // 1;
    group_by([.dt, substeps]) | sort_by(-(.[0].dt / (.[0] | substeps))) | .[] | . as $g | ($g[0].block) as $block
    | ($g | map(flags)) as $runs
    | ($runs | map(map(select(.)) | length) | add) as $tail
    | ($runs | map(length) | add) as $all
    | ($runs | map(switches(false)) | add) as $enter | ($runs | map(switches(true)) | add) as $leave
    | "| \($g[0].dt * 1e6) | \($g[0] | substeps) | \($g | length) | \($tail * 100 / $all | round) % | \($enter) / \(($all - $tail) * $block) | \($leave) / \($tail * $block) |"'
}
[[ ! -s $d/late_lone.jsonl ]] ||
  switch_table "(iv f) One rod alone: switches between the cycles (first_order)" "$d/late_lone.jsonl"
[[ ! -s $d/late_lone_in_time.jsonl ]] ||
  switch_table "(iv f) One rod alone: switches between the cycles (time_of_impact)" \
    "$d"/late_lone_in_time*.jsonl
[[ ! -s $d/late_lone_substeps.jsonl ]] ||
  switch_table "(iv f) One rod alone: switches between the cycles (time_of_impact with sub-steps)" \
    "$d"/late_lone_substeps*.jsonl
# (iv f) from the same tail-first states (late_escape*): per dt, per seed, the time tail first and
# the first exit from the tail-first cycle (the start of the first --block counted head first);
# escape_table HEADING FILE
escape_table() {
  echo
  echo "### $1"
  echo
  echo "| dt (us) | time tail first (seeds) | first exit (s) |"
  echo "|---|---|---|"
  jq -s -r '
    def flags: .rod_reversed_blocks | map(. > 0.5);
    def first_exit: (flags | index(false)) as $i | if $i == null then "none" else ($i * .block | tostring) end;
    group_by(.dt) | sort_by(.[0].dt) | .[] | sort_by(.sets | map(select(startswith("seed="))) | join(""))
    | "| \(.[0].dt * 1e6) | \(map(.rod_reversed_fraction * 100 | round | tostring) | join(", ")) % | \(map(first_exit) | join(", ")) |"' "$2"
}
[[ ! -s $d/late_escape.jsonl ]] ||
  escape_table "(iv f) From the same tail-first states (first_order)" "$d/late_escape.jsonl"
[[ ! -s $d/late_escape_in_time.jsonl ]] ||
  escape_table "(iv f) From the same tail-first states (time_of_impact)" "$d/late_escape_in_time.jsonl"
[[ ! -s $d/late_escape_substeps.jsonl ]] ||
  escape_table "(iv f) From the same tail-first states (time_of_impact, 8 sub-steps at 5 us, 4 at 2.5 us)" \
    "$d/late_escape_substeps.jsonl"
[[ ! -s $d/flock_dt_starts_in_time.jsonl ]] ||
  independent_starts_tables "(iv g) Flock scene with time_of_impact: independent starts" "" \
    "$d/flock_dt_starts_in_time.jsonl"
[[ ! -s $d/toi_starts.jsonl || ! -s $d/toi_starts_fine.jsonl ]] ||
  independent_starts_tables "(iv k) Flock scene with time_of_impact: 160 independent starts (engine 99d7a5d)" "" \
    <(cat "$d/toi_starts.jsonl" "$d/toi_starts_fine.jsonl" "$d"/toi_starts_finest*.jsonl)
[[ ! -s $d/first_order_starts_finest.jsonl ]] ||
  independent_starts_tables "(iv k) Flock scene with first_order: (iv e)'s starts (12-19) and 0.625 us (engine 99d7a5d)" "" \
    <(cat "$d/flock_dt_starts_first_order.jsonl" "$d"/first_order_starts_finest*.jsonl)
[[ ! -s $d/first_order_starts_2500ns.jsonl ]] ||
  independent_starts_tables "(iv k) Flock scene with first_order, every dt with engine 99d7a5d" "" \
    <(cat "$d"/first_order_starts_2500ns.jsonl "$d"/first_order_starts_1250ns.jsonl \
      "$d"/first_order_starts_finest*.jsonl)
[[ ! -s $d/sweeps200_starts_a.jsonl ]] ||
  independent_starts_tables "(iv l) Flock scene with first_order and solver.max_sweeps = 200 (engine 99d7a5d)" "" \
    <(cat "$d"/sweeps200_starts_[ab].jsonl "$d"/sweeps200_starts_*ns_[ab].jsonl) 6.25e-7
[[ ! -s $d/sweeps1000_starts_a.jsonl ]] ||
  independent_starts_tables "(iv l) Flock scene with first_order and solver.max_sweeps = 1000 (engine 99d7a5d)" "" \
    <(cat "$d"/sweeps1000_starts_*.jsonl) 6.25e-7
[[ ! -s $d/rods_sweeps200_starts_2500ns.jsonl ]] ||
  independent_starts_tables "(iv l) The rods alone with first_order and solver.max_sweeps = 200 (engine 99d7a5d)" "" \
    <(cat "$d"/rods_sweeps200_starts_*.jsonl) 6.25e-7
[[ ! -s $d/soft_starts_2500ns.jsonl ]] ||
  independent_starts_tables "(iv l) Flock scene with the soft rod-plate contact (engine d8cc8a6)" "" \
    <(cat "$d"/soft_starts_*.jsonl) 6.25e-7
# (iv m): time_of_impact at 5 us against first_order's 0.625 and 0.3125 us of (iv l)
[[ ! -s $d/toi_sweeps200_starts_a.jsonl ]] ||
  independent_starts_tables "(iv m) Flock scene: time_of_impact at 5 us (engine 27dac02) against first_order (99d7a5d), max_sweeps 200" "" \
    <(cat "$d"/toi_sweeps200_starts_[ab].jsonl "$d"/sweeps200_starts_625ns_[ab].jsonl "$d"/sweeps200_starts_312ns_[ab].jsonl) 6.25e-7
[[ ! -s $d/ivm_starts_a.jsonl ]] ||
  independent_starts_tables "(iv m) Flock scene: time_of_impact at 5 us (engine c248a32) against first_order (99d7a5d), max_sweeps 200" "" \
    <(cat "$d"/ivm_starts_[ab].jsonl "$d"/sweeps200_starts_625ns_[ab].jsonl "$d"/sweeps200_starts_312ns_[ab].jsonl) 6.25e-7
[[ ! -s $d/ivm_fo_625ns_a.jsonl ]] ||
  independent_starts_tables "(iv m) Flock scene: time_of_impact at 5 and 2.5 us against first_order at 0.625 us, all with the engine of c248a32" "" \
    <(cat "$d"/ivm_starts_[ab].jsonl "$d"/ivm_starts_2500ns_*.jsonl "$d"/ivm_fo_625ns_*.jsonl) 6.25e-7
# (iv m), (iv n): the work-precision points of time_of_impact for panel (iv) of accuracy.gp: dt,
# its rods' speed along the axis minus first_order's at 0.625 us (both engines' sets pooled), the
# s.e. of that difference, CPU s per simulated s (from ivn_cost_*, every step in one session,
# where it has the step; else the set's own)
if [[ -s $d/ivm_starts_2500ns_a.jsonl ]]; then
  cat "$d"/ivm_starts_[ab].jsonl "$d"/ivm_starts_2500ns_[ab].jsonl "$d"/ivn_starts_*ns_[ab].jsonl | jq -s -r --slurpfile ref \
    <(cat "$d"/sweeps200_starts_625ns_[ab].jsonl "$d"/ivm_fo_625ns_[ab].jsonl | jq -s -c "$MS"'ms(.rod_along)') \
    --slurpfile cost <(cat "$d"/ivn_cost_[ab].jsonl 2>/dev/null | jq -s -c "$MS"'group_by(.dt) | map({key: (.[0].dt|tostring), value: ms(.cpu_per_sim_s).m}) | from_entries') "$MS"'
    $ref[0] as $r | group_by(.dt)[] | ms(.rod_along) as $a
    | "\(.[0].dt) \($a.m - $r.m) \((($a.se*$a.se + $r.se*$r.se)|sqrt)) \($cost[0][.[0].dt|tostring] // ms(.cpu_per_sim_s).m)"' \
    > "$d/plot_flock_starts_in_time.dat"
fi

# criterion_table TITLE REF PAIR SET...: per step of the SET files (grouped by dt), the observables
# of the criterion against the starts in REF: the difference relative to REF's mean, in units of
# the s.e. of the difference of independent means, and, paired by seed against the starts in
# PAIR (one per seed), in units of the s.e. of the mean paired difference. The (iv) sets share
# their seeds, so their starts share their initial configurations (P, set by the initial headings
# in the first second, correlates at r = 0.99 between sets, the speeds at 0.2-0.5).
criterion_table() {
  local title=$1 ref=$2 pair=$3; shift 3
  echo
  echo "### $title"
  echo
  echo "| dt (us) | starts | along the axis | tail first | rod <\|v_xy\|> | bead <\|v_xy\|> | P |"
  echo "|---|---|---|---|---|---|---|"
  cat "$@" | jq -s -r --slurpfile ref <(jq -s -c 'map(select(.summary|not))' "$ref") \
    --slurpfile pair <(jq -s -c 'map(select(.summary|not))' "$pair") "$MS"'
    def cell(g; k): (g | ms(.[k])) as $a | ($ref[0] | ms(.[k])) as $r
      | (($a.se*$a.se + $r.se*$r.se)|sqrt) as $se
      | ($pair[0] | map({key: (.seed|tostring), value: .[k]}) | from_entries) as $p
      | [g[] | select($p[.seed|tostring] != null) | .[k] - $p[.seed|tostring]] as $d
      | ($d|length) as $n
      | (if $n > 1 then ($d|add/$n) as $dm
          | "\($dm/((($d|map((. - $dm)*(. - $dm))|add)/($n-1)/$n)|sqrt)*10|round/10)" else "-" end) as $paired
      | "\(($a.m - $r.m)/$r.m*10000|round/100) % (\(($a.m - $r.m)/$se*10|round/10); paired \($paired))";
    map(select(.summary|not)) | group_by(.dt) | sort_by(-.[0].dt)[] as $g
    | "| \($g[0].dt*1e6) | \($g|length) | \(cell($g; "rod_along")) | \(cell($g; "rod_reversed_fraction")) | \(cell($g; "rod_vxy")) | \(cell($g; "bead_vxy")) | \(cell($g; "polar_order")) |"'
}
# (iv n): time_of_impact at 5, 4, 3.125 and 2.5 us against first_order at 0.625 us (both engines'
# sets pooled; paired with 99d7a5d's seeds 1-160) and at 0.3125 us (seeds 1-80)
if [[ -s $d/ivn_starts_4000ns_a.jsonl ]]; then
  ivn_sets=("$d"/ivm_starts_[ab].jsonl "$d"/ivn_starts_4000ns_[ab].jsonl "$d"/ivn_starts_3125ns_[ab].jsonl
    "$d"/ivm_starts_2500ns_[ab].jsonl)
  criterion_table "(iv n) time_of_impact against first_order at 0.625 us (240 starts; paired: 160)" \
    <(cat "$d"/sweeps200_starts_625ns_[ab].jsonl "$d"/ivm_fo_625ns_[ab].jsonl) \
    <(cat "$d"/sweeps200_starts_625ns_[ab].jsonl) "${ivn_sets[@]}"
  criterion_table "(iv n) time_of_impact against first_order at 0.3125 us (80 starts, paired)" \
    <(cat "$d"/sweeps200_starts_312ns_[ab].jsonl) <(cat "$d"/sweeps200_starts_312ns_[ab].jsonl) \
    "${ivn_sets[@]}"
  [[ ! -s $d/ivn_starts_4000ns_c.jsonl ]] ||
    criterion_table "(iv n) time_of_impact at 4 us from seeds 161-320 (no reference set has them) against first_order at 0.625 us (240 starts)" \
      <(cat "$d"/sweeps200_starts_625ns_[ab].jsonl "$d"/ivm_fo_625ns_[ab].jsonl) \
      <(cat "$d"/sweeps200_starts_625ns_[ab].jsonl) "$d"/ivn_starts_4000ns_[cd].jsonl
  [[ ! -s $d/ivn_starts_4000ns_c.jsonl ]] ||
    criterion_table "(iv n) the same against first_order at 0.3125 us (80)" \
      <(cat "$d"/sweeps200_starts_312ns_[ab].jsonl) <(cat "$d"/sweeps200_starts_312ns_[ab].jsonl) \
      "$d"/ivn_starts_4000ns_[cd].jsonl
  independent_starts_tables "(iv n) The rods alone: time_of_impact at 5 and 4 us against first_order at 0.625 us" "" \
    <(cat "$d"/ivm_rods_starts.jsonl "$d"/ivn_rods_starts.jsonl "$d"/rods_sweeps200_starts_625ns.jsonl) 6.25e-7
fi
[[ ! -s $d/ivn_late_long_4000ns.jsonl ]] ||
  late_tables "(iv n) The rods alone over 16 s from a random start (time_of_impact at 4 us, the default; engine eff3237), 4 s columns" "$d/ivn_late_long_4000ns.jsonl" 4

# cap_table TITLE FILE...: the (iv m) sets of one step grouped by solver.max_sweeps
cap_table() {
  local title=$1; shift
  echo
  echo "### $title"
  echo
  echo "| max_sweeps | starts | rod speed along axis (mm/s) | tail first | rod <\|v_xy\|> (mm/s) | bead <\|v_xy\|> (mm/s) | unresolved per step | mean sweeps per step | CPU s per sim. s |"
  echo "|---|---|---|---|---|---|---|---|---|"
  cat "$@" | jq -s -r "$MS$SIG"'
    map(select(.summary|not)) | group_by(.max_sweeps)[]
    | "| \(.[0].max_sweeps) | \(length) | \(ms(.rod_along) | "\(.m*1000|round/1000) +- \(.se*1000|round/1000)") | \(ms(.rod_reversed_fraction) | "\(.m*1000|round/10) +- \(.se*1000|round/10) %") | \(ms(.rod_vxy) | "\(.m*1000|round/1000) +- \(.se*1000|round/1000)") | \(ms(.bead_vxy) | "\(.m*1000|round/1000) +- \(.se*1000|round/1000)") | \(ms(.unresolved_per_step).m|sig2) | \(ms(.mean_sweeps_per_step).m*100|round/100) | \(ms(.cpu_per_sim_s).m*100|round/100) |"'
}
[[ ! -s $d/ivm_sweeps20.jsonl ]] ||
  cap_table "(iv m) The Gauss-Seidel cap with time_of_impact at 5 us, seeds 1-40" \
    "$d"/ivm_sweeps{20,50,1000}.jsonl <(jq -c 'select(.seed <= 40)' "$d/ivm_starts_a.jsonl")
[[ ! -s $d/ivm_sweeps50_2500ns.jsonl ]] ||
  cap_table "(iv m) The Gauss-Seidel cap at the default (time_of_impact, 2.5 us), seeds 1-40" \
    "$d"/ivm_sweeps{50,1000}_2500ns.jsonl <(jq -c 'select(.seed <= 40)' "$d/ivm_starts_2500ns_a.jsonl")
[[ ! -s $d/toi_rods_sweeps200_starts.jsonl ]] ||
  independent_starts_tables "(iv m) The rods alone: time_of_impact at 5 us (engine 27dac02) against first_order at 0.625 us (99d7a5d)" "" \
    <(cat "$d"/toi_rods_sweeps200_starts.jsonl "$d"/rods_sweeps200_starts_625ns.jsonl) 6.25e-7
[[ ! -s $d/ivm_rods_starts.jsonl ]] ||
  independent_starts_tables "(iv m) The rods alone: time_of_impact at 5 us (engine c248a32) against first_order at 0.625 us (99d7a5d)" "" \
    <(cat "$d"/ivm_rods_starts.jsonl "$d"/rods_sweeps200_starts_625ns.jsonl) 6.25e-7
[[ ! -s $d/ivm_late_long.jsonl ]] ||
  late_tables "(iv m) The rods alone over 16 s from a random start (time_of_impact at 5 us, engine c248a32), 4 s columns" "$d/ivm_late_long.jsonl" 4
[[ ! -s $d/ivm_late_long_2500ns.jsonl ]] ||
  late_tables "(iv m) The rods alone over 16 s from a random start (time_of_impact at 2.5 us, the default; engine c5c1342), 4 s columns" "$d/ivm_late_long_2500ns.jsonl" 4
[[ ! -s $d/toi_rods_starts.jsonl ]] ||
  independent_starts_tables "(iv k) The rods alone with time_of_impact (engine 99d7a5d)" "" \
    <(cat "$d/toi_rods_starts.jsonl" "$d"/toi_rods_starts_finest.jsonl)
[[ ! -s $d/late_long_in_time.jsonl ]] ||
  late_tables "(iv g) The rods alone over 32 s from a random start (time_of_impact), 4 s columns" "$d/late_long_in_time.jsonl" 4
[[ ! -s $d/late_long_substeps.jsonl ]] ||
  late_tables "(iv g) The rods alone over 16 s from a random start (time_of_impact, 8 sub-steps), 4 s columns" "$d/late_long_substeps.jsonl" 4
# (iv j) windows and the soft rod-plate contact: the lone rod, one row per run
lone_variant_table() {
  echo
  echo "### $1"
  echo
  echo "| dt (us) | settings | along the axis (mm/s) | starts head first | their speed | CPU s per simulated s |"
  echo "|---|---|---|---|---|---|"
  jq -r '"| \(.dt*1e6) | \([.sets[] | select(. != "noise.eps=0")] | join(", ")) | \(.mean_speed*100|round/100) +- \(.speed_error*100|round/100) | \(.head_first_starts) / \(.starts) | \(.head_first_mean*100|round/100) | \(.cpu_per_sim_s*1000|round/1000) |"' "$2"
}
# ... and many rods, one row per run: tail first and along the axis per 2 s
rods_variant_table() {
  echo
  echo "### $1"
  echo
  echo "| dt (us) | settings | quantity | per 2 s | CPU s per simulated s |"
  echo "|---|---|---|---|---|"
  jq -r 'def pairs(f): [range(0; (f|length); 2) as $i | f[$i:$i+2] | add / length];
    "| \(.dt*1e6) | \([.sets[] | select(test("area_fraction") | not)] | join(", ")) | tail first (%) | \(pairs(.rod_reversed_blocks) | map(. * 100 | round | tostring) | join(", ")) | \(.cpu_per_sim_s*10|round/10) |",
    "| \(.dt*1e6) | | along the axis (mm/s) | \(pairs(.rod_along_blocks) | map(. * 10 | round / 10 | tostring) | join(", ")) | |"' "$2"
}
[[ ! -s $d/window_lone.jsonl ]] || lone_variant_table "(iv j) The lone rod with a landing window" "$d/window_lone.jsonl"
[[ ! -s $d/window_rods.jsonl ]] || rods_variant_table "(iv j) The rods alone with a landing window" "$d/window_rods.jsonl"
[[ ! -s $d/soft_lone.jsonl ]] || lone_variant_table "(iv j) The lone rod with the soft rod-plate contact" "$d/soft_lone.jsonl"
[[ ! -s $d/soft_lone_long_contact.jsonl ]] ||
  lone_variant_table "(iv j) The lone rod with longer soft contacts" "$d/soft_lone_long_contact.jsonl"
[[ ! -s $d/soft_newton_lone.jsonl ]] ||
  lone_variant_table "(iv j) The lone rod with the soft contact's Newton predictor" "$d/soft_newton_lone.jsonl"
[[ ! -s $d/soft_passes.jsonl ]] ||
  lone_variant_table "(iv j) The lone rod with the soft contact: sub-steps and predictor passes" "$d/soft_passes.jsonl"
for section in soft_rods soft_mixture soft_long soft_long_seed2 soft_order soft_order_seed2 soft_cheap soft_cheap_seed2 soft_newton soft_newton_n25; do
  [[ ! -s $d/$section.jsonl ]] || rods_variant_table "(iv j) Many rods with the soft rod-plate contact ($section)" "$d/$section.jsonl"
done
for section in soft_kicks soft_kicks_n50 soft_newton_kicks; do
  [[ -s $d/$section.jsonl ]] || continue
  echo
  echo "### (iv j) The lone rod knocked, with the soft rod-plate contact ($section)"
  echo
  echo "| kick | dt (us) | head -> tail | tail -> head | CPU s |"
  echo "|---|---|---|---|---|"
  jq -r '"| \(.kick_type) \(.kick) | \(.dt*1e6) | \(.head_to_tail) / \(.kicks_from_head_first) | \(.tail_to_head) / \(.kicks_from_tail_first) | \(.cpu_s|round) |"' "$d/$section.jsonl"
done
