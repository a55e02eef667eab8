#!/usr/bin/env bash
# The accuracy study of docs/ACCURACY.md: runs accuracy_study for every measurement, one after
# the other on one core, appending one JSON line per run to tests/bench/accuracy/data/SECTION.jsonl,
# then writes the tables (tables.sh) and the figures (accuracy.gp).
#
#   tests/bench/accuracy/run_study.sh [BUILD_DIR] [SECTION ...]
#
# Sections: impacts rod rod_mu_e bed bed_seeds bed_threshold flock_dt flock_dt_seeds flock_dt_starts
# flock_dt_starts_fine flock_dt_starts_first_order rods_starts rods_starts_first_order
# solver_starts rods_probes rods_long late late_long late_lone late_lone_in_time
# late_lone_in_time_fine late_lone_substeps late_lone_substeps_fine late_lone_eps late_escape
# late_escape_in_time
# late_escape_substeps late_long_in_time late_long_substeps flock_dt_starts_in_time
# late_escape_variants late_long_end_of_step late_long_finest late_long_finest_more late_long_eps0
# late_long_fine_more late_probe_rod_rod_mu0 late_probe_rod_rod_e0 late_variants kick
# kick_transitions late_long_e067 window_lone window_rods soft_lone soft_lone_long_contact
# soft_rods soft_kicks
# soft_mixture soft_long soft_order soft_long_seed2 soft_order_seed2 soft_passes soft_kicks_n50
# soft_cheap soft_cheap_seed2 soft_newton_lone soft_newton_kicks soft_newton soft_newton_n25
# toi_starts toi_starts_fine toi_rods_starts toi_starts_finest first_order_starts_finest
# toi_starts_finest_more first_order_starts_finest_more toi_rods_starts_finest
# first_order_starts_2500ns first_order_starts_1250ns symmetric_rod symmetric_rod_soft
# symmetric_rod_sweeps symmetric_rod_sweeps200 sweeps200_starts_{a,b} sweeps1000_starts_{a,b}
# sweeps200_starts_{5000,1250,625,312}ns_{a,b} sweeps1000_starts_625ns_{a,b}
# rods_sweeps200_starts_{2500,625}ns rod_sweeps soft_starts_2500ns soft_starts_625ns_{a,b}
# late_long_sweeps200_{a,b} toi_sweeps200_starts_{a,b} toi_rods_sweeps200_starts
# ivm_starts_{a,b} ivm_rods_starts ivm_fo_625ns_{a,b} ivm_rod ivm_symmetric_rod ivm_late_long
# ivm_starts_2500ns_{a,b} ivm_sweeps{20,50,1000} ivm_sweeps{50,1000}_2500ns ivm_late_long_2500ns
# ivn_starts_{3125,4000}ns_{a,b} ivn_starts_4000ns_{c,d} ivn_cost_{a,b} ivn_rods_starts ivn_rod ivn_late_long_4000ns ivn_symmetric_rod
# flock_solver tau tau_dt
# (default:
# all but flock_dt_starts*, rods_starts*, solver_starts, rods_probes, rods_long, late*, kick*, window*,
# soft*, toi*,
# which are run by name).
# Sections name the settings they study; where they leave one to the default, it is the default of
# the engine in their meta file (until 2026-12-24 13:30 UTC: first_order at 2.5 us for rod scenes;
# then time_of_impact at 2.5 us; since 15:10 UTC time_of_impact at 4 us).
# About 20 min of CPU in all on the 2-core development machine (2026-12-13); the longest single
# run took 1.5 min of CPU (3 min wall on the shared machine).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../../.." && pwd)
build=${1:-$root/build}
[[ $# -gt 0 ]] && shift
# ACCURACY_STUDY: a given binary; ACCURACY_ENGINE: the commit it was built from (default HEAD)
bin=${ACCURACY_STUDY:-$build/bin/accuracy_study}
[[ -x $bin ]] || { echo "run_study.sh: no $bin (cmake --build $build --target accuracy_study)" >&2; exit 1; }
sections=("$@")
[[ ${#sections[@]} -gt 0 ]] || sections=(impacts rod rod_mu_e bed bed_seeds bed_threshold flock_dt flock_dt_seeds flock_solver tau tau_dt)
data=$here/data
mkdir -p "$data"
dts=(2e-5 1e-5 5e-6 2.5e-6 1.25e-6)
# (iv f): one rod alone (L = 4, the 18 mm box of `rod`: Phi_r = 0.0127 gives one rod), and the
# transient that leaves seeds 3, 6 and 8 of it in the tail-first cycle (7 s at 0.3125 us and eps =
# 0.1 /mm, with --transient 7)
lone_rod=(--set beads.area_fraction=0 --set box.L=4 --set rods.area_fraction=0.0127)
tail_first_start=(--transient-set time.dt=3.125e-7 --transient-set noise.eps=0.1)
# (iv k): a rod of 13 equal spheres (no polarity; the test
# SingleParticle.RodOfEqualSpheresHasNoDirection), 8 starts of 1 s from rest
symmetric_rod=(--seeds 1:8 --seconds 1 --transient 0 --set 'rod.sphere_counts=[13]'
  --set 'rod.sphere_diameters=[1.1]')
# (iv m): late impacts in time with the Gauss-Seidel cap out of reach
in_time_200=(--set solver.late_impacts=time_of_impact --set solver.max_sweeps=200)
first_order_200=(--set solver.late_impacts=first_order --set solver.max_sweeps=200)

run() {  # run SECTION ARGS...: one measurement, appended to data/SECTION.jsonl
  local section=$1; shift
  echo "[$(date -u +%H:%M:%S)] $section: $* (load: $(cut -d' ' -f1-3 /proc/loadavg))" >&2
  "$bin" "$@" | jq -c --arg load "$(cut -d' ' -f1-3 /proc/loadavg)" '. + {load: $load}' >> "$data/$section.jsonl"
}

starts() {  # starts SECTION DT FIRST LAST ARGS...: (iv e)'s protocol for seeds FIRST-LAST, each
  # its own random start, 0.3 s transient and 0.5 s measured
  local section=$1 dt=$2 first=$3 last=$4 seed; shift 4
  for ((seed = first; seed <= last; ++seed)); do
    run "$section" flock --independent --dt "$dt" --seeds $seed:$seed --seconds 0.5 --transient 0.3 "$@"
  done
}

for section in "${sections[@]}"; do
  rm -f "$data/$section.jsonl"
  {
    echo "{\"uptime\": \"$(uptime)\", \"commit\": \"${ACCURACY_ENGINE:-$(git -C "$root" rev-parse --short HEAD)}\", \"binary\": \"$bin\", \"dirty_core\": $(git -C "$root" status --porcelain -- core | wc -l), \"cpu\": \"$(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs)\", \"date\": \"$(date -u +%FT%TZ)\"}"
  } > "$data/$section.meta.json"
  case $section in
    impacts)
      for dt in "${dts[@]}" 6.25e-7; do run impacts impacts --dt "$dt"; done ;;
    rod)  # 16 starts, 0.2 s transient, 2 s each; one more halving as the reference
      for dt in "${dts[@]}" 6.25e-7; do run rod rod --dt "$dt" --seeds 1:16 --seconds 2 --transient 0.2; done ;;
    rod_mu_e)  # dependence on the rod-plate e and mu, dt = 5 us
      for e in 0.05 0.2 0.3; do
        run rod_mu_e rod --seeds 1:16 --seconds 2 --transient 0.2 --set materials.rod_plate.e=$e; done
      for mu in 0.01 0.1 0.3; do
        run rod_mu_e rod --seeds 1:16 --seconds 2 --transient 0.2 --set materials.rod_plate.mu=$mu; done ;;
    bed)  # L = 14 beads only, kick 10 mm/s at t = 0, 0.2 s transient, 1 s measured
      for dt in "${dts[@]}"; do run bed bed --dt "$dt" --seconds 1 --transient 0.2 --kick 10; done ;;
    bed_seeds)  # two more independent beds (seeds 2, 3): the block error misses slow fluctuations
      for seed in 2 3; do for dt in "${dts[@]}"; do
        run bed_seeds bed --dt "$dt" --seconds 1 --transient 0.2 --kick 10 --set seed=$seed; done; done ;;
    bed_threshold)  # is the step at dt = 1.25 us the restitution threshold 2 (1 + Gamma) g dt?
      run bed_threshold bed --dt 2.5e-6 --seconds 1 --transient 0.2 --kick 10 --set solver.restitution_threshold=0.1825
      run bed_threshold bed --dt 1.25e-6 --seconds 1 --transient 0.2 --kick 10 --set solver.restitution_threshold=0.365
      run bed_threshold bed --dt 6.25e-7 --seconds 0.5 --transient 0.2 --kick 10 ;;
    flock_dt)  # the flock scene at five time steps (default solver)
      for dt in "${dts[@]}"; do run flock_dt flock --dt "$dt" --seconds 0.5 --transient 0.3; done ;;
    flock_dt_seeds)  # four more realisations per dt: the same 0.3 s start as flock_dt at each dt,
      # then 0.5 s with the noise seed 2-5 (tables.sh averages them with flock_dt's seed 1); ~4 min
      for seed in 2 3 4 5; do for dt in "${dts[@]}"; do
        run flock_dt_seeds flock --dt "$dt" --seconds 0.5 --transient 0.3 --set seed=$seed; done; done ;;
    flock_dt_starts)  # fully independent realisations at 5, 2.5, 1.25 us: per seed its own random
      # start, 0.3 s transient and 0.5 s measured under the scene seed (flock --independent);
      # seed-major order so that drift of the machine's speed does not bias one dt.
      # FLOCK_STARTS seeds (default 40: ~30 CPU s per seed for the three dt at 60c4ffc, ~20 min)
      for ((seed = 1; seed <= ${FLOCK_STARTS:-40}; ++seed)); do for dt in 5e-6 2.5e-6 1.25e-6; do
        run flock_dt_starts flock --independent --dt "$dt" --seeds $seed:$seed --seconds 0.5 --transient 0.3; done; done ;;
    flock_dt_starts_fine)  # is 1.25 us converged? the same protocol at 0.625 us, seeds 1-16 (~7 min)
      for ((seed = 1; seed <= ${FLOCK_STARTS_FINE:-16}; ++seed)); do
        run flock_dt_starts_fine flock --independent --dt 6.25e-7 --seeds $seed:$seed --seconds 0.5 --transient 0.3; done ;;
    rods_starts)  # the flock's rods without its beads (Phi_b = 0), independent starts: seeds 1-40
      # at 5, 2.5, 1.25 us, seed-major, then seeds 1-20 at 0.625 us (~15 CPU min at 9e0f071)
      for ((seed = 1; seed <= 40; ++seed)); do for dt in 5e-6 2.5e-6 1.25e-6; do
        run rods_starts flock --independent --dt "$dt" --seeds $seed:$seed --seconds 0.5 --transient 0.3 \
          --set beads.area_fraction=0; done; done
      for ((seed = 1; seed <= 20; ++seed)); do
        run rods_starts flock --independent --dt 6.25e-7 --seeds $seed:$seed --seconds 0.5 --transient 0.3 \
          --set beads.area_fraction=0; done ;;
    flock_dt_starts_first_order)  # (iv e): the protocol of flock_dt_starts with the default
      # late_impacts = first_order: seeds 1-80 at 5, 2.5, 1.25 us, then 81-160 at 2.5 and 1.25 us
      # and seeds 1-40 at 20 and 10 us (~55 CPU min at 3863f8f)
      for ((seed = 1; seed <= 160; ++seed)); do for dt in 2e-5 1e-5 5e-6 2.5e-6 1.25e-6; do
        ((seed > 80)) && [[ $dt == 5e-6 ]] && continue
        ((seed > 40)) && [[ $dt == *e-5 ]] && continue
        run flock_dt_starts_first_order flock --independent --dt "$dt" --seeds $seed:$seed \
          --seconds 0.5 --transient 0.3; done; done ;;
    flock_dt_starts_in_time)  # (iv f): the protocol of flock_dt_starts_first_order with
      # late_impacts = time_of_impact: seeds 1-40 at 5, 2.5 and 1.25 us (~15 CPU min at 8bf2d0c)
      for ((seed = 1; seed <= 40; ++seed)); do for dt in 5e-6 2.5e-6 1.25e-6; do
        run flock_dt_starts_in_time flock --independent --dt "$dt" --seeds $seed:$seed \
          --seconds 0.5 --transient 0.3 --set solver.late_impacts=time_of_impact; done; done ;;
    rods_starts_first_order)  # (iv e): rods_starts with first_order: seeds 1-160 at 2.5 and
      # 1.25 us, 1-40 at 5 us, 1-20 at 0.625 and 0.3125 us (~35 CPU min at 3863f8f)
      for ((seed = 1; seed <= 160; ++seed)); do for dt in 5e-6 2.5e-6 1.25e-6 6.25e-7 3.125e-7; do
        { ((seed > 40)) && [[ $dt == 5e-6 ]]; } || { ((seed > 20)) && [[ $dt == *e-7 ]]; } && continue
        run rods_starts_first_order flock --independent --dt "$dt" --seeds $seed:$seed \
          --seconds 0.5 --transient 0.3 --set beads.area_fraction=0; done; done ;;
    rods_long)  # (iv f): the rods alone over a later window, 1-3 s after a random start, at 5 and
      # 2.5 us, seeds 1-24 seed-major (~55 CPU min at dbc75b4; the data in the tree stop earlier)
      for ((seed = 1; seed <= 24; ++seed)); do for dt in 5e-6 2.5e-6; do
        run rods_long flock --independent --dt "$dt" --seeds $seed:$seed --seconds 3 --transient 1 \
          --set beads.area_fraction=0; done; done ;;
    late)  # (iv f): 8 s from a random start in 0.5 s blocks (accuracy_study flock --block): the
      # rods alone, seeds 1-8 at 5, 2.5, 1.25 us and 1-4 at 0.625 us, and the mixture, seeds 1-4
      # at 2.5 and 1.25 us (~75 CPU min at d96ae6c); data late_rods.jsonl, late_mixture.jsonl
      rm -f "$data/late_rods.jsonl" "$data/late_mixture.jsonl"
      for ((seed = 1; seed <= 8; ++seed)); do for dt in 5e-6 2.5e-6 1.25e-6 6.25e-7; do
        ((seed > 4)) && [[ $dt == 6.25e-7 ]] && continue
        run late_rods flock --independent --dt "$dt" --seeds $seed:$seed --seconds 8 --transient 0 \
          --block 0.5 --set beads.area_fraction=0; done; done
      for ((seed = 1; seed <= 4; ++seed)); do for dt in 2.5e-6 1.25e-6; do
        run late_mixture flock --independent --dt "$dt" --seeds $seed:$seed --seconds 8 \
          --transient 0 --block 0.5; done; done ;;
    late_long)  # (iv f): where the takeover settles: the rods alone over 32 s from a random
      # start, seeds 1-4 at 5, 2.5 and 1.25 us and 1-2 at 0.625 and 0.3125 us (~55 CPU min at
      # 95a36c3)
      for ((seed = 1; seed <= 4; ++seed)); do for dt in 5e-6 2.5e-6 1.25e-6 6.25e-7 3.125e-7; do
        ((seed > 2)) && [[ $dt == 6.25e-7 || $dt == 3.125e-7 ]] && continue
        run late_long flock --independent --dt "$dt" --seeds $seed:$seed --seconds 32 --transient 0 \
          --block 0.5 --set beads.area_fraction=0; done; done ;;
    late_long_sweeps200_a | late_long_sweeps200_b)  # (iv l): late_long's rods alone at 2.5 us
      # with solver.max_sweeps = 200, 16 s, seeds 1-2 (a) and 3-4 (b) (~3 CPU min each)
      first=1; [[ $section == *_b ]] && first=3
      for ((seed = first; seed < first + 2; ++seed)); do
        run "$section" flock --independent --dt 2.5e-6 --seeds $seed:$seed --seconds 16 \
          --transient 0 --block 0.5 --set beads.area_fraction=0 --set solver.max_sweeps=200
      done ;;
    late_long_finest)  # (iv f): late_long's rods alone at 0.15625 us, seeds 1-2, 16 s (where
      # 0.3125 us has settled; ~17 CPU min at 74a1370)
      for ((seed = 1; seed <= 2; ++seed)); do
        run late_long_finest flock --independent --dt 1.5625e-7 --seeds $seed:$seed --seconds 16 \
          --transient 0 --block 0.5 --set beads.area_fraction=0; done ;;
    late_long_finest_more|late_long_fine_more)  # (iv f): seeds 3-4 of late_long_finest, at
      # 0.15625 us (_finest_more) and at 0.3125 us (_fine_more), for four starts at each (~21 and
      # ~10 CPU min at 81d304c)
      dt=1.5625e-7
      [[ $section == late_long_fine_more ]] && dt=3.125e-7
      for ((seed = 3; seed <= 4; ++seed)); do
        run "$section" flock --independent --dt $dt --seeds $seed:$seed --seconds 16 \
          --transient 0 --block 0.5 --set beads.area_fraction=0; done ;;
    late_probe_rod_rod_mu0|late_probe_rod_rod_e0)  # (iv f): what drives the collective's
      # takeover: late_long's rods alone at 0.3125 us, seeds 1-2, 12 s, with frictionless
      # (mu = 0) or perfectly inelastic (e = 0) rod-rod contacts (~6 CPU min each at 2502e96)
      material=mu=0
      [[ $section == late_probe_rod_rod_e0 ]] && material=e=0
      for ((seed = 1; seed <= 2; ++seed)); do
        run "$section" flock --independent --dt 3.125e-7 --seeds $seed:$seed --seconds 12 \
          --transient 0 --block 0.5 --set beads.area_fraction=0 \
          --set materials.particle_particle.$material; done ;;
    late_long_eps0)  # (iv f): late_long's rods alone without noise (eps = 0), seeds 1-2 at
      # 0.625 and 0.3125 us, 16 s: the counterpart of the LAMMPS rods of tests/bench/peers/
      # rods_alone.lmp (~12 CPU min at 43e65ea)
      for dt in 6.25e-7 3.125e-7; do for ((seed = 1; seed <= 2; ++seed)); do
        run late_long_eps0 flock --independent --dt $dt --seeds $seed:$seed --seconds 16 \
          --transient 0 --block 0.5 --set beads.area_fraction=0 --set noise.eps=0; done; done ;;
    late_order)  # (iv h): does the takeover reach the polar order? The flock state (Phi_r =
      # 0.11, Phi_b = 0.60) in an L = 10 box over 32 s from the aligned start (every rod along +x,
      # at rest), seeds 1-3 at 2.5 and 1.25 us, with the heads' and the senses of motion's polar
      # order per block (~16 CPU min at c44136d)
      for dt in 2.5e-6 1.25e-6; do for ((seed = 1; seed <= 3; ++seed)); do
        run late_order flock --independent --dt "$dt" --seeds $seed:$seed --seconds 32 \
          --transient 0 --block 2 --set box.L=10 --set initial.type=aligned; done; done ;;
    late_lone)  # (iv f): the same 32 s for one rod alone, seeds 1-8 at 2.5 and 0.625 us (~25 CPU
      # min at 95a36c3)
      for ((seed = 1; seed <= 8; ++seed)); do for dt in 2.5e-6 6.25e-7; do
        run late_lone flock --independent --dt "$dt" --seeds $seed:$seed --seconds 32 --transient 0 \
          --block 0.5 "${lone_rod[@]}"
      done; done ;;
    late_lone_in_time|late_lone_in_time_fine|late_lone_substeps|late_lone_substeps_fine)  # (iv f):
      # late_lone with the lone rod's impacts solved at their own time (solver.late_impacts =
      # time_of_impact), seeds 1-8 at 5, 2.5 and 1.25 us, (_fine) at 0.625 us, (_substeps) at 5
      # and 2.5 us with 8 and 4 sub-steps, (_substeps_fine) at 5 us with 16 and 32 (~9, ~10, ~6
      # and ~9 CPU min)
      steps=(5e-6:1 2.5e-6:1 1.25e-6:1)
      [[ $section == late_lone_in_time_fine ]] && steps=(6.25e-7:1)
      [[ $section == late_lone_substeps ]] && steps=(5e-6:8 2.5e-6:4)
      [[ $section == late_lone_substeps_fine ]] && steps=(5e-6:16 5e-6:32)
      for ((seed = 1; seed <= 8; ++seed)); do for step in "${steps[@]}"; do
        run "$section" flock --independent --dt "${step%:*}" --seeds $seed:$seed --seconds 32 \
          --transient 0 --block 0.5 "${lone_rod[@]}" --set solver.late_impacts=time_of_impact \
          --set solver.rod_plate_substeps="${step#*:}"
      done; done ;;
    late_escape_in_time|late_escape_substeps)  # (iv f): late_escape with time_of_impact after
      # the same transient, at 0.625-5 us, and (_substeps) at 5 and 2.5 us with 8 and 4 sub-steps
      # (~11 and ~4 CPU min)
      for seed in 3 6 8; do for dt in 6.25e-7 1.25e-6 2.5e-6 5e-6; do
        substeps=1
        if [[ $section == late_escape_substeps ]]; then
          case $dt in 5e-6) substeps=8 ;; 2.5e-6) substeps=4 ;; *) continue ;; esac
        fi
        run "$section" flock --independent --dt "$dt" --seeds $seed:$seed --seconds 16 \
          --transient 7 --block 0.5 "${lone_rod[@]}" --set solver.late_impacts=time_of_impact \
          --set solver.rod_plate_substeps=$substeps "${tail_first_start[@]}" \
          --transient-set solver.late_impacts=first_order --transient-set solver.rod_plate_substeps=1
      done; done ;;
    late_long_in_time)  # (iv f): late_long's rods alone with time_of_impact, seeds 1-4 at 5, 2.5
      # and 1.25 us (~21 CPU min at 8bf2d0c)
      for ((seed = 1; seed <= 4; ++seed)); do for dt in 5e-6 2.5e-6 1.25e-6; do
        run late_long_in_time flock --independent --dt "$dt" --seeds $seed:$seed --seconds 32 \
          --transient 0 --block 0.5 --set beads.area_fraction=0 --set solver.late_impacts=time_of_impact
      done; done ;;
    late_long_substeps)  # (iv g): late_long's rods alone with time_of_impact and 8 sub-steps at
      # 5 us, seeds 1-2, 16 s (~7 CPU min at a564c45)
      for ((seed = 1; seed <= 2; ++seed)); do
        run late_long_substeps flock --independent --dt 5e-6 --seeds $seed:$seed --seconds 16 \
          --transient 0 --block 0.5 --set beads.area_fraction=0 --set solver.late_impacts=time_of_impact \
          --set solver.rod_plate_substeps=8
      done ;;
    late_lone_eps)  # (iv f): the lone rod of late_lone at eps = 0.1 /mm over 16 s, seeds 1-8 at 5,
      # 2.5, 1.25, 0.625 and 0.3125 us (~20 CPU min at 95a36c3)
      for ((seed = 1; seed <= 8; ++seed)); do for dt in 5e-6 2.5e-6 1.25e-6 6.25e-7 3.125e-7; do
        run late_lone_eps flock --independent --dt "$dt" --seeds $seed:$seed --seconds 16 \
          --transient 0 --block 0.5 "${lone_rod[@]}" --set noise.eps=0.1
      done; done ;;
    late_escape)  # (iv f): how long the lone rod stays tail first, from the same tail-first states
      # (tail_first_start), then 16 s at the default eps and 0.625, 1.25, 2.5 and 5 us (~11 CPU min
      # at 95a36c3)
      for seed in 3 6 8; do for dt in 6.25e-7 1.25e-6 2.5e-6 5e-6; do
        run late_escape flock --independent --dt "$dt" --seeds $seed:$seed --seconds 16 \
          --transient 7 --block 0.5 "${lone_rod[@]}" "${tail_first_start[@]}"
      done; done ;;
    late_escape_variants)  # (iv f): late_escape at 5 us with one setting changed (the two
      # thresholds apply to the transient too), then end_of_step after late_escape's transient at
      # 5, 2.5 and 0.625 us (~12 CPU min at d8d89dc)
      for seed in 3 6 8; do
        for variant in noise.eps=0 solver.restitution_threshold=0.05 solver.restitution_threshold=3; do
          run late_escape_variants flock --independent --dt 5e-6 --seeds $seed:$seed --seconds 16 \
            --transient 7 --block 0.5 "${lone_rod[@]}" --set "$variant" "${tail_first_start[@]}"
        done
        for dt in 5e-6 2.5e-6 6.25e-7; do
          run late_escape_variants flock --independent --dt "$dt" --seeds $seed:$seed --seconds 16 \
            --transient 7 --block 0.5 "${lone_rod[@]}" --set solver.late_impacts=end_of_step \
            "${tail_first_start[@]}" --transient-set solver.late_impacts=first_order
        done
      done ;;
    late_long_end_of_step)  # (iv f): late_long's rods alone with end_of_step late impacts, seeds
      # 1-4 at 5 and 2.5 us (~10 CPU min at d8d89dc)
      for ((seed = 1; seed <= 4; ++seed)); do for dt in 5e-6 2.5e-6; do
        run late_long_end_of_step flock --independent --dt "$dt" --seeds $seed:$seed --seconds 32 \
          --transient 0 --block 0.5 --set beads.area_fraction=0 --set solver.late_impacts=end_of_step
      done; done ;;
    late_variants)  # (iv f): the late takeover with one setting changed (rods alone, 2.5 us,
      # seeds 1-4), then diluted to Phi_r = 0.03 in an L = 28 box at 2.5 and 1.25 us (~25 CPU min)
      for variant in materials.rod_plate.e=0.3 noise.eps=0; do for ((seed = 1; seed <= 4; ++seed)); do
        run late_variants flock --independent --dt 2.5e-6 --seeds $seed:$seed --seconds 8 \
          --transient 0 --block 0.5 --set beads.area_fraction=0 --set "$variant"; done; done
      for ((seed = 1; seed <= 4; ++seed)); do for dt in 2.5e-6 1.25e-6; do
        run late_variants flock --independent --dt "$dt" --seeds $seed:$seed --seconds 8 \
          --transient 0 --block 0.5 --set beads.area_fraction=0 --set rods.area_fraction=0.03 \
          --set box.L=28; done; done ;;
    rods_probes)  # (iv e): what the 5 us error of the rods alone depends on; one model setting
      # changed per variant, seeds 1-40 at 5 and 2.5 us (~12 CPU min at e58b87f)
      for variant in materials.particle_particle.mu=0 materials.particle_particle.e=0 noise.eps=0 \
        solver.restitution_threshold=0.05; do
        for ((seed = 1; seed <= 40; ++seed)); do for dt in 5e-6 2.5e-6; do
          run rods_probes flock --independent --dt "$dt" --seeds $seed:$seed --seconds 0.5 \
            --transient 0.3 --set beads.area_fraction=0 --set "$variant"; done; done; done ;;
    solver_starts)  # solver knobs at the default 2.5 us, independent starts paired by seed with
      # flock_dt_starts_first_order's default-solver runs (seeds 1-32; ~17 CPU min at e58b87f)
      for ((seed = 1; seed <= 32; ++seed)); do
        for knob in solver.max_sweeps=5 solver.max_sweeps=10 solver.max_sweeps=20 \
          solver.velocity_tolerance=1e-2 solver.position_sweeps=5; do
          run solver_starts flock --independent --dt 2.5e-6 --seeds $seed:$seed --seconds 0.5 \
            --transient 0.3 --set "$knob"; done; done ;;
    kick)  # the single rod knocked off its cycle: 12 seeds x 30 kicks per type and dt (~3 CPU min)
      for kick in "roll 50" "tilt 20" "vz 20" "along 4"; do for dt in 5e-6 2.5e-6 1.25e-6 6.25e-7; do
        run kick kick --dt "$dt" --seeds 1:12 --kick-type ${kick% *} --kick ${kick#* } --kicks 30 --transient 0.3
      done; done ;;
    kick_transitions)  # (iv i): the lone rod kicked without noise, 16 seeds 0.4 ms apart x 30
      # kicks, transitions counted both ways: kick types at 2.5 and 0.625 us (tilt and vz also at
      # 1.25 and 0.3125 us), with exact impacts and sub-steps, and the rod-plate e (~15 CPU min)
      kt() { run kick_transitions kick --seeds 1:16 --kicks 30 --transient 0.3 --kick-shift 4e-4 \
        --set noise.eps=0 "$@"; }
      for kick in "tilt 20" "vz 20"; do for dt in 2.5e-6 1.25e-6 6.25e-7 3.125e-7; do
        kt --dt $dt --kick-type ${kick% *} --kick ${kick#* }; done; done
      for kick in "tilt 5" "vz 5" "roll 50" "yaw 20" "side 20" "along 10"; do
        for dt in 2.5e-6 6.25e-7; do kt --dt $dt --kick-type ${kick% *} --kick ${kick#* }; done; done
      for kick in "roll 50" "yaw 20" "side 20" "tilt 20" "vz 20"; do
        for step in 5e-6:8 2.5e-6:4; do kt --dt ${step%:*} --kick-type ${kick% *} --kick ${kick#* } \
          --set solver.late_impacts=time_of_impact --set solver.rod_plate_substeps=${step#*:}; done
      done
      for e in 0.067 0.08 0.09 0.12 0.15; do for kick in "tilt 20" "side 20"; do
        kt --dt 2.5e-6 --kick-type ${kick% *} --kick ${kick#* } --set materials.rod_plate.e=$e; done; done
      for kick in "tilt 20" "vz 20" "side 20" "yaw 20"; do
        kt --dt 6.25e-7 --kick-type ${kick% *} --kick ${kick#* } --set materials.rod_plate.e=0.067; done ;;
    late_long_e067)  # (iv i): late_long_eps0's rods alone at the rod-plate e = 0.067 that a
      # tail-end impact gets in LAMMPS at its nominal 0.1, seeds 1-2 at 0.625 us, 16 s (~6 CPU min)
      for ((seed = 1; seed <= 2; ++seed)); do
        run late_long_e067 flock --independent --dt 6.25e-7 --seeds $seed:$seed --seconds 16 \
          --transient 0 --block 0.5 --set beads.area_fraction=0 --set noise.eps=0 \
          --set materials.rod_plate.e=0.067; done ;;
    window_lone)  # (iv j): the lone rod without noise, 16 starts, 2 s, with the rod-plate
      # window (solver.rod_plate_window) swept at 0.625 and 2.5 us (~4 CPU min)
      for tau in 0 2.5e-7 5e-7 7.5e-7 1e-6 1.25e-6 1.5e-6 1.75e-6 2e-6 2.25e-6 2.5e-6 5e-6 2e-5; do
        run window_lone rod --dt 6.25e-7 --seeds 1:16 --seconds 2 --transient 0.2 --set noise.eps=0 \
          --set solver.rod_plate_window=$tau; done
      for tau in 0 5e-7 1e-6 1.5e-6 2e-6 2.5e-6 5e-6; do
        run window_lone rod --dt 2.5e-6 --seeds 1:16 --seconds 2 --transient 0.2 --set noise.eps=0 \
          --set solver.rod_plate_window=$tau; done ;;
    window_rods)  # (iv j): late_long's rods alone over 12 s (seed 1) with the rod-plate window
      # at 0.625 and 2.5 us (~12 CPU min)
      for tau in 0 1e-6 2e-6 5e-6; do for dt in 2.5e-6 6.25e-7; do
        run window_rods flock --independent --dt $dt --seeds 1:1 --seconds 12 --transient 0 \
          --block 1 --set beads.area_fraction=0 --set solver.rod_plate_window=$tau; done; done ;;
    soft_lone)  # (iv j): the lone rod without noise, 16 starts, 2 s, with the soft rod-plate
      # contact: contact time and sub-steps per contact time at 2.5 us, then the step (~6 CPU min)
      # (one predictor pass, the default when these ran; 200 sub-steps the default then)
      soft=(--set noise.eps=0 --set solver.rod_plate_contact=soft --set solver.rod_plate_contact_passes=1)
      for n in 50 200 800; do for T in 5e-6 1e-5 2e-5 5e-5; do
        run soft_lone rod --dt 2.5e-6 --seeds 1:16 --seconds 2 --transient 0.2 "${soft[@]}" \
          --set solver.rod_plate_contact_time=$T --set solver.rod_plate_contact_substeps=$n; done; done
      for dt in 5e-6 1.25e-6 6.25e-7; do
        run soft_lone rod --dt $dt --seeds 1:16 --seconds 2 --transient 0.2 "${soft[@]}" \
          --set solver.rod_plate_contact_substeps=200; done ;;
    soft_lone_long_contact)  # (iv j): soft_lone at contact times near LAMMPS's at E = 1e9 Pa
      # (~75 us), 200 sub-steps per contact time (~1 CPU min)
      for T in 7.5e-5 1e-4 2e-4; do
        run soft_lone_long_contact rod --dt 2.5e-6 --seeds 1:16 --seconds 2 --transient 0.2 \
          --set noise.eps=0 --set solver.rod_plate_contact=soft \
          --set solver.rod_plate_contact_substeps=200 --set solver.rod_plate_contact_passes=1 \
          --set solver.rod_plate_contact_time=$T; done ;;
    soft_rods)  # (iv j): late_long's rods alone over 12 s with the soft rod-plate contact (20 us):
      # seeds 1-2 at 2.5 us with 50 sub-steps per contact time, seed 1 with 200, at 0.625 us, and
      # without noise (~35 CPU min)
      # (50 sub-steps per contact time was the default when these ran, 2026-12-24 02:53-03:11 UTC)
      # (three predictor passes, as until 59cf00b)
      sr() { run soft_rods flock --independent --seconds 12 --transient 0 --block 1 \
        --set beads.area_fraction=0 --set solver.rod_plate_contact=soft \
        --set solver.rod_plate_contact_passes=3 "$@"; }
      n50=(--set solver.rod_plate_contact_substeps=50)
      sr --dt 2.5e-6 --seeds 1:1 "${n50[@]}"
      sr --dt 2.5e-6 --seeds 2:2 "${n50[@]}"
      sr --dt 2.5e-6 --seeds 1:1 --set solver.rod_plate_contact_substeps=200
      sr --dt 6.25e-7 --seeds 1:1 "${n50[@]}"
      sr --dt 2.5e-6 --seeds 1:1 --set noise.eps=0 "${n50[@]}" ;;
    soft_kicks)  # (iv j): kick_transitions' protocol for the lone rod with the soft rod-plate
      # contact (20 us, 200 sub-steps per contact time) at 2.5 us (~8 CPU min)
      for kick in "tilt 20" "vz 20" "roll 50" "yaw 20" "side 20"; do
        run soft_kicks kick --seeds 1:16 --kicks 30 --transient 0.3 --kick-shift 4e-4 \
          --set noise.eps=0 --dt 2.5e-6 --kick-type ${kick% *} --kick ${kick#* } \
          --set solver.rod_plate_contact=soft --set solver.rod_plate_contact_substeps=200 \
          --set solver.rod_plate_contact_passes=1; done ;;
    soft_mixture)  # (iv j): the flock's mixture (Phi_r = 0.11, Phi_b = 0.60, L = 14) over 8 s from
      # a random start, seed 1, impulses and soft rod-plate contact (50 sub-steps per contact time,
      # one predictor pass), at 2.5 us (~6 CPU min)
      for contact in impulse soft; do
        run soft_mixture flock --independent --dt 2.5e-6 --seeds 1:1 --seconds 8 --transient 0 \
          --block 1 --set solver.rod_plate_contact=$contact \
          --set solver.rod_plate_contact_substeps=50 --set solver.rod_plate_contact_passes=1; done ;;
    soft_long)  # (iv j): at 200 sub-steps per contact time and one predictor pass (the defaults until
      # bce2665), late_long's rods alone over 32 s (seed 1) and the mixture over 8 s (seed 1),
      # 2.5 us (~22 CPU min)
      n200=(--set solver.rod_plate_contact_substeps=200 --set solver.rod_plate_contact_passes=1)
      run soft_long flock --independent --dt 2.5e-6 --seeds 1:1 --seconds 32 --transient 0 \
        --block 1 --set beads.area_fraction=0 --set solver.rod_plate_contact=soft "${n200[@]}"
      run soft_long flock --independent --dt 2.5e-6 --seeds 1:1 --seconds 8 --transient 0 \
        --block 1 --set solver.rod_plate_contact=soft "${n200[@]}" ;;
    soft_long_seed2)  # (iv j): soft_long's rods alone over 32 s, seed 2 (~13 CPU min)
      run soft_long_seed2 flock --independent --dt 2.5e-6 --seeds 2:2 --seconds 32 --transient 0 \
        --block 1 --set beads.area_fraction=0 --set solver.rod_plate_contact=soft \
        --set solver.rod_plate_contact_substeps=200 --set solver.rod_plate_contact_passes=1 ;;
    soft_order_seed2)  # (iv j): soft_order at seed 2 (~12 CPU min)
      run soft_order_seed2 flock --independent --dt 2.5e-6 --seeds 2:2 --seconds 32 --transient 0 \
        --block 2 --set box.L=10 --set initial.type=aligned --set solver.rod_plate_contact=soft \
        --set solver.rod_plate_contact_substeps=200 --set solver.rod_plate_contact_passes=1 ;;
    soft_order)  # (iv j): late_order's flock from the aligned start (L = 10, 32 s), seed 1 at 2.5
      # us, with the soft rod-plate contact (200 sub-steps per contact time, one pass; ~12 CPU min)
      run soft_order flock --independent --dt 2.5e-6 --seeds 1:1 --seconds 32 --transient 0 \
        --block 2 --set box.L=10 --set initial.type=aligned --set solver.rod_plate_contact=soft \
        --set solver.rod_plate_contact_substeps=200 --set solver.rod_plate_contact_passes=1 ;;
    soft_passes)  # (iv j): the lone rod (soft_lone's protocol, T = 20 us) at 50, 200 and 800
      # sub-steps per contact time with 1-5 predictor passes, and at e = 0.3 and 0.5 (~4 CPU min)
      soft=(--dt 2.5e-6 --seeds 1:16 --seconds 2 --transient 0.2 --set noise.eps=0
        --set solver.rod_plate_contact=soft)
      for np in "50 1" "50 2" "50 3" "50 5" "200 1" "200 2" "200 3" "800 1" "800 2"; do
        run soft_passes rod "${soft[@]}" --set solver.rod_plate_contact_substeps=${np% *} \
          --set solver.rod_plate_contact_passes=${np#* }; done
      for e in 0.3 0.5; do for n in 50 800; do
        run soft_passes rod "${soft[@]}" --set materials.rod_plate.e=$e \
          --set solver.rod_plate_contact_substeps=$n --set solver.rod_plate_contact_passes=1
      done; done ;;
    soft_kicks_n50)  # (iv j): soft_kicks at 50 sub-steps per contact time and two passes (~1 CPU min)
      for kick in "tilt 20" "vz 20" "roll 50" "yaw 20" "side 20"; do
        run soft_kicks_n50 kick --seeds 1:16 --kicks 30 --transient 0.3 --kick-shift 4e-4 \
          --set noise.eps=0 --dt 2.5e-6 --kick-type ${kick% *} --kick ${kick#* } \
          --set solver.rod_plate_contact=soft --set solver.rod_plate_contact_substeps=50 \
          --set solver.rod_plate_contact_passes=2; done ;;
    soft_cheap)  # (iv j): soft_long's and soft_order's runs at 50 sub-steps per contact time and two
      # predictor passes, the soft defaults since bce2665 (~13 CPU min)
      cheap=(--set solver.rod_plate_contact=soft --set solver.rod_plate_contact_substeps=50
        --set solver.rod_plate_contact_passes=2)
      run soft_cheap flock --independent --dt 2.5e-6 --seeds 1:1 --seconds 32 --transient 0 \
        --block 1 --set beads.area_fraction=0 "${cheap[@]}"
      run soft_cheap flock --independent --dt 2.5e-6 --seeds 1:1 --seconds 8 --transient 0 \
        --block 1 "${cheap[@]}"
      run soft_cheap flock --independent --dt 2.5e-6 --seeds 1:1 --seconds 32 --transient 0 \
        --block 2 --set box.L=10 --set initial.type=aligned "${cheap[@]}" ;;
    soft_newton_lone)  # (iv j): the lone rod with the Newton predictor (the soft defaults since it:
      # 50 sub-steps per contact time, one pass) at 25-800 sub-steps and 1-4 passes (~3 CPU min)
      soft=(--dt 2.5e-6 --seeds 1:16 --seconds 2 --transient 0.2 --set noise.eps=0
        --set solver.rod_plate_contact=soft)
      for np in "25 1" "50 1" "50 2" "50 4" "200 1" "800 1"; do
        run soft_newton_lone rod "${soft[@]}" --set solver.rod_plate_contact_substeps=${np% *} \
          --set solver.rod_plate_contact_passes=${np#* }; done ;;
    soft_newton_kicks)  # (iv j): soft_kicks at the soft defaults with the Newton predictor (~1 CPU min)
      for kick in "tilt 20" "vz 20" "roll 50" "yaw 20" "side 20"; do
        run soft_newton_kicks kick --seeds 1:16 --kicks 30 --transient 0.3 --kick-shift 4e-4 \
          --set noise.eps=0 --dt 2.5e-6 --kick-type ${kick% *} --kick ${kick#* } \
          --set solver.rod_plate_contact=soft; done ;;
    soft_newton)  # (iv j): soft_cheap's runs, seeds 1 and 2, at the soft defaults with the Newton
      # predictor (~20 CPU min)
      for seed in 1 2; do
        run soft_newton flock --independent --dt 2.5e-6 --seeds $seed:$seed --seconds 32 \
          --transient 0 --block 1 --set beads.area_fraction=0 --set solver.rod_plate_contact=soft
        run soft_newton flock --independent --dt 2.5e-6 --seeds $seed:$seed --seconds 32 \
          --transient 0 --block 2 --set box.L=10 --set initial.type=aligned \
          --set solver.rod_plate_contact=soft; done
      run soft_newton flock --independent --dt 2.5e-6 --seeds 1:1 --seconds 8 --transient 0 \
        --block 1 --set solver.rod_plate_contact=soft ;;
    soft_newton_n25)  # (iv j): soft_newton's seed-1 runs at 25 sub-steps per contact time (~8 CPU min)
      n25=(--set solver.rod_plate_contact=soft --set solver.rod_plate_contact_substeps=25)
      run soft_newton_n25 flock --independent --dt 2.5e-6 --seeds 1:1 --seconds 32 --transient 0 \
        --block 1 --set beads.area_fraction=0 "${n25[@]}"
      run soft_newton_n25 flock --independent --dt 2.5e-6 --seeds 1:1 --seconds 32 --transient 0 \
        --block 2 --set box.L=10 --set initial.type=aligned "${n25[@]}"
      run soft_newton_n25 flock --independent --dt 2.5e-6 --seeds 1:1 --seconds 8 --transient 0 \
        --block 1 "${n25[@]}" ;;
    # (iv k): flock_dt_starts_in_time's protocol at 5 and 1.25 us, seeds 1-160 (~10 and ~23 CPU min)
    toi_starts) starts "$section" 5e-6 1 160 --set solver.late_impacts=time_of_impact ;;
    toi_starts_fine) starts "$section" 1.25e-6 1 160 --set solver.late_impacts=time_of_impact ;;
    toi_rods_starts)  # (iv k): the rods alone likewise at 5 and 1.25 us, seeds 1-160 (~6 CPU min)
      for ((seed = 1; seed <= 160; ++seed)); do for dt in 5e-6 1.25e-6; do
        run toi_rods_starts flock --independent --dt "$dt" --seeds $seed:$seed --seconds 0.5 \
          --transient 0.3 --set beads.area_fraction=0 --set solver.late_impacts=time_of_impact
      done; done ;;
    toi_starts_finest | toi_starts_finest_more | first_order_starts_finest | \
      first_order_starts_finest_more)  # (iv k): is 1.25 us converged? The protocol at 0.625 us
      # with time_of_impact (toi_*) or first_order, seeds 1-40 (*_finest, ~15 CPU min) and 41-160
      # (*_more, ~30 min of one core)
      late=(); [[ $section == toi_* ]] && late=(--set solver.late_impacts=time_of_impact)
      first=1 last=40; [[ $section == *_more ]] && first=41 last=160
      starts "$section" 6.25e-7 $first $last "${late[@]}" ;;
    toi_rods_starts_finest)  # (iv k): toi_rods_starts at 0.625 us, seeds 1-80 (~15 CPU min)
      starts toi_rods_starts_finest 6.25e-7 1 80 --set beads.area_fraction=0 \
        --set solver.late_impacts=time_of_impact ;;
    # (iv k): flock_dt_starts_first_order's 2.5 and 1.25 us starts again with the engine of the
    # 0.625 us sets (~17 and ~28 CPU min)
    first_order_starts_2500ns) starts "$section" 2.5e-6 1 160 ;;
    first_order_starts_1250ns) starts "$section" 1.25e-6 1 160 ;;
    symmetric_rod)  # (iv k): both schemes at 5, 2.5 and 1.25 us (~1 CPU min)
      for late in time_of_impact first_order; do for dt in 5e-6 2.5e-6 1.25e-6; do
        run symmetric_rod rod --dt "$dt" "${symmetric_rod[@]}" --set solver.late_impacts=$late
      done; done ;;
    symmetric_rod_soft)  # (iv k): with the soft rod-plate contact at 5, 2.5 and 1.25 us (~2 CPU min)
      for dt in 5e-6 2.5e-6 1.25e-6; do
        run symmetric_rod_soft rod --dt "$dt" "${symmetric_rod[@]}" \
          --set solver.rod_plate_contact=soft --set solver.rod_plate_contact_time=2e-5; done ;;
    symmetric_rod_sweeps)  # (iv k): with solver.max_sweeps = 100 and 500 (~1 CPU min)
      for sweeps in 100 500; do for late in first_order time_of_impact; do for dt in 2.5e-6 1.25e-6; do
        run symmetric_rod_sweeps rod --dt "$dt" "${symmetric_rod[@]}" \
          --set solver.late_impacts=$late --set solver.max_sweeps=$sweeps; done; done; done ;;
    symmetric_rod_sweeps200)  # (iv l): with solver.max_sweeps = 200 (the default since d8cc8a6)
      # at 5, 2.5 and 1.25 us (~1 CPU min)
      for late in first_order time_of_impact; do for dt in 5e-6 2.5e-6 1.25e-6; do
        run symmetric_rod_sweeps200 rod --dt "$dt" "${symmetric_rod[@]}" \
          --set solver.late_impacts=$late --set solver.max_sweeps=200; done; done ;;
    # (iv l): the flock's starts with solver.rod_plate_contact = soft (its defaults) at 2.5 us and
    # 0.625 us (~15 and ~25 CPU min each)
    soft_starts_2500ns) starts "$section" 2.5e-6 1 80 --set solver.rod_plate_contact=soft ;;
    soft_starts_625ns_a) starts "$section" 6.25e-7 1 40 --set solver.rod_plate_contact=soft ;;
    soft_starts_625ns_b) starts "$section" 6.25e-7 41 80 --set solver.rod_plate_contact=soft ;;
    rod_sweeps)  # (iv l): the rod section (one rod alone, 16 starts x 2 s) with solver.max_sweeps
      # = 50 and 200 (~1 CPU min)
      for sweeps in 50 200; do for dt in "${dts[@]}" 6.25e-7; do
        run rod_sweeps rod --dt "$dt" --seeds 1:16 --seconds 2 --transient 0.2 \
          --set solver.max_sweeps=$sweeps; done; done ;;
    # (iv l): the rods alone (Phi_b = 0) with solver.max_sweeps = 200 (~3 and ~13 CPU min)
    rods_sweeps200_starts_2500ns | rods_sweeps200_starts_625ns)
      dt=2.5e-6; [[ $section == *_625ns ]] && dt=6.25e-7
      starts "$section" "$dt" 1 80 --set beads.area_fraction=0 --set solver.max_sweeps=200 ;;
    # (iv k, l): first_order_starts_2500ns with the Gauss-Seidel cap solver.max_sweeps set: section,
    # dt, seeds, cap (~5 / 8 / 15 / 30 / 30 CPU min per 80 starts at 5 / 2.5 / 1.25 / 0.625 /
    # 0.3125 us)
    sweeps200_starts_a) starts "$section" 2.5e-6 1 80 --set solver.max_sweeps=200 ;;
    sweeps200_starts_b) starts "$section" 2.5e-6 81 160 --set solver.max_sweeps=200 ;;
    sweeps1000_starts_a) starts "$section" 2.5e-6 1 80 --set solver.max_sweeps=1000 ;;
    sweeps1000_starts_b) starts "$section" 2.5e-6 81 160 --set solver.max_sweeps=1000 ;;
    sweeps200_starts_5000ns_a) starts "$section" 5e-6 1 80 --set solver.max_sweeps=200 ;;
    sweeps200_starts_5000ns_b) starts "$section" 5e-6 81 160 --set solver.max_sweeps=200 ;;
    sweeps200_starts_1250ns_a) starts "$section" 1.25e-6 1 80 --set solver.max_sweeps=200 ;;
    sweeps200_starts_1250ns_b) starts "$section" 1.25e-6 81 160 --set solver.max_sweeps=200 ;;
    sweeps200_starts_625ns_a) starts "$section" 6.25e-7 1 80 --set solver.max_sweeps=200 ;;
    sweeps200_starts_625ns_b) starts "$section" 6.25e-7 81 160 --set solver.max_sweeps=200 ;;
    sweeps1000_starts_625ns_a) starts "$section" 6.25e-7 1 40 --set solver.max_sweeps=1000 ;;
    sweeps1000_starts_625ns_b) starts "$section" 6.25e-7 41 80 --set solver.max_sweeps=1000 ;;
    sweeps200_starts_312ns_a) starts "$section" 3.125e-7 1 40 --set solver.max_sweeps=200 ;;
    sweeps200_starts_312ns_b) starts "$section" 3.125e-7 41 80 --set solver.max_sweeps=200 ;;
    # (iv m): late impacts in time at 5 us with the cap out of reach (~6 CPU min per 80 starts),
    # with the engine before (toi_sweeps200_*, 27dac02) and after (ivm_*, c248a32) rod islands'
    # sweeps started in a random direction and landings simultaneous to round-off were taken
    # together; ivm_fo_625ns_* the first_order reference with the later engine (~15 CPU min per 40)
    toi_sweeps200_starts_a | ivm_starts_a) starts "$section" 5e-6 1 80 "${in_time_200[@]}" ;;
    toi_sweeps200_starts_b | ivm_starts_b) starts "$section" 5e-6 81 160 "${in_time_200[@]}" ;;
    toi_rods_sweeps200_starts | ivm_rods_starts)  # the rods alone likewise (~4 CPU min)
      starts "$section" 5e-6 1 160 --set beads.area_fraction=0 "${in_time_200[@]}" ;;
    ivm_starts_2500ns_a) starts "$section" 2.5e-6 1 80 "${in_time_200[@]}" ;;  # (~8 CPU min)
    ivm_starts_2500ns_b) starts "$section" 2.5e-6 81 160 "${in_time_200[@]}" ;;
    # (iv n): time_of_impact at the steps between 2.5 and 5 us, 160 starts each (~6 and ~5 CPU min
    # per 80 starts)
    ivn_starts_3125ns_a) starts "$section" 3.125e-6 1 80 "${in_time_200[@]}" ;;
    ivn_starts_3125ns_b) starts "$section" 3.125e-6 81 160 "${in_time_200[@]}" ;;
    ivn_starts_4000ns_a) starts "$section" 4e-6 1 80 "${in_time_200[@]}" ;;
    ivn_starts_4000ns_b) starts "$section" 4e-6 81 160 "${in_time_200[@]}" ;;
    # (iv n): 4 us again from seeds no reference set has (161-320): starts independent of the
    # references' (~5 CPU min per 80)
    ivn_starts_4000ns_c) starts "$section" 4e-6 161 240 "${in_time_200[@]}" ;;
    ivn_starts_4000ns_d) starts "$section" 4e-6 241 320 "${in_time_200[@]}" ;;
    ivn_cost_a | ivn_cost_b)  # (iv n): the CPU time of time_of_impact at 5, 4, 3.125 and 2.5 us in
      # one session, the steps interleaved per seed (seeds 1-8 and 9-16; ~3 CPU min each)
      first=1; [[ $section == ivn_cost_b ]] && first=9
      for ((seed = first; seed < first + 8; ++seed)); do for dt in 5e-6 4e-6 3.125e-6 2.5e-6; do
        run "$section" flock --independent --dt "$dt" --seeds $seed:$seed --seconds 0.5 --transient 0.3 \
          "${in_time_200[@]}"; done; done ;;
    ivn_rods_starts)  # (iv n): the rods alone at 4 us, as ivm_rods_starts (~3 CPU min)
      starts "$section" 4e-6 1 160 --set beads.area_fraction=0 "${in_time_200[@]}" ;;
    ivn_rod)  # (iv n): ivm_rod's lone rod at 4 and 3.125 us (~1 CPU min)
      for dt in 4e-6 3.125e-6; do
        run ivn_rod rod --dt "$dt" --seeds 1:16 --seconds 2 --transient 0.2 "${in_time_200[@]}"; done ;;
    ivn_late_long_4000ns)  # (iv n): ivm_late_long at 4 us (~3 CPU min)
      for ((seed = 1; seed <= 4; ++seed)); do
        run ivn_late_long_4000ns flock --independent --dt 4e-6 --seeds $seed:$seed --seconds 16 \
          --transient 0 --block 0.5 --set beads.area_fraction=0 "${in_time_200[@]}"; done ;;
    ivn_symmetric_rod)  # (iv n): ivm_symmetric_rod's rod with time_of_impact at 4 us
      for e in 0.1 0 0.5; do
        run ivn_symmetric_rod rod --dt 4e-6 "${symmetric_rod[@]}" --set solver.late_impacts=time_of_impact \
          --set solver.max_sweeps=200 --set materials.rod_plate.e=$e; done ;;
    # (iv m): the cap with time_of_impact at 5 us and at the default 2.5 us, seeds 1-40 (~3 and ~4
    # CPU min each; 200 is ivm_starts_a and ivm_starts_2500ns_a)
    ivm_sweeps20) starts "$section" 5e-6 1 40 --set solver.late_impacts=time_of_impact --set solver.max_sweeps=20 ;;
    ivm_sweeps50) starts "$section" 5e-6 1 40 --set solver.late_impacts=time_of_impact --set solver.max_sweeps=50 ;;
    ivm_sweeps1000) starts "$section" 5e-6 1 40 --set solver.late_impacts=time_of_impact --set solver.max_sweeps=1000 ;;
    ivm_sweeps50_2500ns) starts "$section" 2.5e-6 1 40 --set solver.late_impacts=time_of_impact --set solver.max_sweeps=50 ;;
    ivm_sweeps1000_2500ns) starts "$section" 2.5e-6 1 40 --set solver.late_impacts=time_of_impact --set solver.max_sweeps=1000 ;;
    ivm_late_long_2500ns)  # (iv m): ivm_late_long at the default 2.5 us (~3 CPU min)
      for ((seed = 1; seed <= 4; ++seed)); do
        run ivm_late_long_2500ns flock --independent --dt 2.5e-6 --seeds $seed:$seed --seconds 16 \
          --transient 0 --block 0.5 --set beads.area_fraction=0 "${in_time_200[@]}"; done ;;
    ivm_fo_625ns_a) starts "$section" 6.25e-7 1 40 "${first_order_200[@]}" ;;
    ivm_fo_625ns_b) starts "$section" 6.25e-7 41 80 "${first_order_200[@]}" ;;
    ivm_rod)  # (iv m): the rod section (one rod alone, 16 starts x 2 s) with time_of_impact (~2 CPU min)
      for dt in "${dts[@]}" 6.25e-7; do
        run ivm_rod rod --dt "$dt" --seeds 1:16 --seconds 2 --transient 0.2 "${in_time_200[@]}"; done ;;
    ivm_late_long)  # (iv m): late_long's rods alone with time_of_impact at 5 us, seeds 1-4, 16 s
      # (~2 CPU min)
      for ((seed = 1; seed <= 4; ++seed)); do
        run ivm_late_long flock --independent --dt 5e-6 --seeds $seed:$seed --seconds 16 \
          --transient 0 --block 0.5 --set beads.area_fraction=0 "${in_time_200[@]}"; done ;;
    ivm_symmetric_rod)  # (iv m): the symmetric rod, both schemes, three steps, three rod-plate e
      for e in 0.1 0 0.5; do for late in time_of_impact first_order; do for dt in 5e-6 2.5e-6 1.25e-6; do
        run ivm_symmetric_rod rod --dt "$dt" "${symmetric_rod[@]}" --set solver.late_impacts=$late \
          --set solver.max_sweeps=200 --set materials.rod_plate.e=$e; done; done; done ;;
    soft_cheap_seed2)  # (iv j): soft_cheap's rods alone and aligned flock at seed 2 (~10 CPU min)
      cheap=(--set solver.rod_plate_contact=soft --set solver.rod_plate_contact_substeps=50
        --set solver.rod_plate_contact_passes=2)
      run soft_cheap_seed2 flock --independent --dt 2.5e-6 --seeds 2:2 --seconds 32 --transient 0 \
        --block 1 --set beads.area_fraction=0 "${cheap[@]}"
      run soft_cheap_seed2 flock --independent --dt 2.5e-6 --seeds 2:2 --seconds 32 --transient 0 \
        --block 2 --set box.L=10 --set initial.type=aligned "${cheap[@]}" ;;
    flock_solver)  # solver knobs from one common state (0.3 s with the defaults), 0.3 s each
      run flock_solver flock --seconds 0.3 --transient 0.3 \
        --variant solver.max_sweeps=50 \
        --variant solver.max_sweeps=5 --variant solver.max_sweeps=10 --variant solver.max_sweeps=20 \
        --variant solver.max_sweeps=100 --variant solver.max_sweeps=200 \
        --variant solver.velocity_tolerance=1e-1 --variant solver.velocity_tolerance=1e-2 \
        --variant solver.velocity_tolerance=1e-4 --variant solver.velocity_tolerance=1e-8 \
        --variant solver.position_sweeps=1 --variant solver.position_sweeps=5 \
        --variant solver.position_sweeps=100 \
        --variant solver.max_sweeps=10,solver.velocity_tolerance=1e-2,solver.position_sweeps=5 ;;
    tau)  # heading autocorrelation, 12 starts of 40 s after 0.2 s, dt = 5 us
      for eps in 0.015 0.03 0.05 0.1 0.2 0.4; do
        run tau tau --eps "$eps" --seeds 1:12 --seconds 40 --transient 0.2; done ;;
    tau_dt)  # does tau depend on dt? eps = 0.2
      for dt in 1e-5 2.5e-6; do run tau_dt tau --dt "$dt" --eps 0.2 --seeds 1:12 --seconds 40 --transient 0.2; done ;;
    *) echo "run_study.sh: unknown section $section" >&2; exit 2 ;;
  esac
done
echo "[$(date -u +%H:%M:%S)] done; tables: $here/tables.sh, figures: gnuplot $here/accuracy.gp" >&2
