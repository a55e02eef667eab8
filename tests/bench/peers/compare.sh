#!/usr/bin/env bash
# Side-by-side peer benchmark (issue 2, "Speed"): LAMMPS on bead_bed.lmp and rod_scene.lmp, soft
# and stiff, and rodbead's own bench scenes beads_only_L14 and flock_L14, on this machine in one
# go; prints sphere-steps per second, wall seconds per simulated second and rodbead/LAMMPS ratios.
#
# usage: tests/bench/peers/compare.sh            (from anywhere; about 1-3 minutes on one core)
# environment (all optional):
#   LMP=lmp                    LAMMPS binary (Debian package "lammps"; serial, one process)
#   RODBEAD=path               rodbead binary (default build/bin/rodbead, else build-core/bin/rodbead)
#   WALLS=wiggle|region        LAMMPS plate implementation (see bead_bed.lmp; default wiggle)
#   VXY=0                      LAMMPS initial horizontal bead speed scale, m/s (default 0: at rest)
#   SOFT_WARM=2000 SOFT_STEPS=4000     LAMMPS untimed / timed steps, soft (dt 2.5 us)
#   STIFF_WARM=1000 STIFF_STEPS=4000   LAMMPS untimed / timed steps, stiff (dt 71 ns)
#   RB_WARMUP= RB_STEPS=       rodbead bench --warmup / --steps (default: the bench's own, 0.1 s
#                              of simulated time each at the scene's default time step)
#   REPEAT=1                   run every case REPEAT times and keep the fastest (shared machines)
#   KEEP=dir                   keep the LAMMPS logs and rodbead JSON in dir
# Single-core numbers: run it on an otherwise idle machine; it prints the load average it saw.
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(cd "$here/../../.." && pwd)
LMP=${LMP:-lmp}
WALLS=${WALLS:-wiggle}
VXY=${VXY:-0}
SOFT_WARM=${SOFT_WARM:-2000}; SOFT_STEPS=${SOFT_STEPS:-4000}
STIFF_WARM=${STIFF_WARM:-1000}; STIFF_STEPS=${STIFF_STEPS:-4000}
rb_window=()
[[ -z "${RB_WARMUP:-}" ]] || rb_window+=(--warmup "$RB_WARMUP")
[[ -z "${RB_STEPS:-}" ]] || rb_window+=(--steps "$RB_STEPS")
REPEAT=${REPEAT:-1}
[[ "$REPEAT" =~ ^[1-9][0-9]*$ ]] || { echo "compare.sh: REPEAT must be a positive integer" >&2; exit 2; }

die() { echo "compare.sh: $*" >&2; exit 2; }

command -v "$LMP" >/dev/null 2>&1 ||
  die "LAMMPS binary '$LMP' not found (Debian: apt-get install -y lammps; or set LMP=path)"
"$LMP" -h 2>/dev/null | grep -q 'rigid/small' ||
  die "'$LMP' lacks the RIGID package (fix rigid/small); rod_scene.lmp needs it"
"$LMP" -h 2>/dev/null | grep -q 'wall/gran' ||
  die "'$LMP' lacks the GRANULAR package"
if [[ -n "${RODBEAD:-}" && ! -x "$RODBEAD" ]]; then
  die "RODBEAD=$RODBEAD is not an executable file"
elif [[ -z "${RODBEAD:-}" ]]; then
  for c in "$root/build/bin/rodbead" "$root/build-core/bin/rodbead"; do
    [[ -x "$c" ]] && { RODBEAD=$c; break; }
  done
fi
[[ -n "${RODBEAD:-}" && -x "$RODBEAD" ]] ||
  die "no rodbead binary (looked for build/bin/rodbead and build-core/bin/rodbead; run 'make test' or set RODBEAD=path)"
command -v python3 >/dev/null 2>&1 || die "python3 is needed to read the JSON and print the table"

tmp=$(mktemp -d "${TMPDIR:-/tmp}/rodbead-peers.XXXXXX")
cleanup() { if [[ -n "${KEEP:-}" ]]; then mkdir -p "$KEEP" && cp -r "$tmp"/. "$KEEP"/; fi; rm -rf "$tmp"; }
trap cleanup EXIT

echo "# machine: $(lscpu 2>/dev/null | sed -n 's/^Model name:[[:space:]]*//p' | head -1), $(nproc) cores visible"
echo "# date: $(date -u +%Y-%m-%dT%H:%M:%SZ)"
echo "# LAMMPS: $("$LMP" -h 2>/dev/null | grep -m1 -o 'Simulator - .*' | sed 's/Simulator - //')"
echo "# rodbead: $RODBEAD ($(git -C "$root" rev-parse --short HEAD 2>/dev/null || echo '?') + working tree)"
echo "# load average before: $(cut -d' ' -f1-3 /proc/loadavg)"

run_lammps() {  # name input variant warm steps
  local name=$1 input=$2 variant=$3 warm=$4 steps=$5
  echo "# LAMMPS $name ..." >&2
  (cd "$tmp" && "$LMP" -in "$here/$input" -log "$tmp/$name.log" -screen none -var peers "$here" \
     -var variant "$variant" -var walls "$WALLS" -var vxy "$VXY" -var nwarm "$warm" \
     -var nsteps "$steps") || die "LAMMPS failed on $input ($variant); log: see KEEP=dir, tail:
$(tail -5 "$tmp/$name.log" 2>/dev/null)"
  grep -q '^Loop time of' "$tmp/$name.log" || die "no 'Loop time' in the LAMMPS log for $name"
}
for ((k = 1; k <= REPEAT; k++)); do
  run_lammps bead_soft.$k  bead_bed.lmp  soft  "$SOFT_WARM"  "$SOFT_STEPS"
  run_lammps bead_stiff.$k bead_bed.lmp  stiff "$STIFF_WARM" "$STIFF_STEPS"
  run_lammps rods_soft.$k  rod_scene.lmp soft  "$SOFT_WARM"  "$SOFT_STEPS"
  run_lammps rods_stiff.$k rod_scene.lmp stiff "$STIFF_WARM" "$STIFF_STEPS"
  for scene in beads_only_L14 flock_L14; do
    echo "# rodbead bench --scene $scene ..." >&2
    # process CPU time over elapsed time, a contention check (the bench reports wall time only)
    start=$(date +%s.%N); t0=$(awk '{print $14+$15+$16+$17}' /proc/$$/stat)
    "$RODBEAD" bench --scene "$scene" "${rb_window[@]}" >"$tmp/$scene.$k.json" ||
      die "rodbead bench --scene $scene failed"
    t1=$(awk '{print $14+$15+$16+$17}' /proc/$$/stat); end=$(date +%s.%N)
    awk -v a="$t0" -v b="$t1" -v s="$start" -v e="$end" -v hz="$(getconf CLK_TCK)" \
      'BEGIN { printf "%.1f\n", 100 * (b - a) / hz / (e - s) }' >"$tmp/$scene.$k.cpu"
  done
done
echo "# load average after:  $(cut -d' ' -f1-3 /proc/loadavg)"

python3 - "$tmp" "$REPEAT" <<'PY'
import json, re, sys
tmp, repeat = sys.argv[1], int(sys.argv[2])

def lammps1(name):
    text = open(f"{tmp}/{name}.log").read()
    loop = re.findall(r"^Loop time of (\S+) on (\d+) procs for (\d+) steps with (\d+) atoms", text, re.M)[-1]
    cpu = float(re.findall(r"^([\d.]+)% CPU use", text, re.M)[-1])
    dt = float(re.findall(r"^\S+ variant=\S+ walls=\S+ E=\S+ dt=(\S+)", text, re.M)[-1])
    wall, procs, steps, atoms = float(loop[0]), int(loop[1]), int(loop[2]), int(loop[3])
    return dict(spheres=atoms, dt=dt, steps=steps, wall=wall, cpu=cpu,
                sss=atoms * steps / wall / procs, wps=wall / (steps * dt))

def rodbead1(name):
    j = json.loads(open(f"{tmp}/{name}.json").read().strip().splitlines()[-1])
    return dict(spheres=int(j["spheres"]), dt=j["dt"], steps=j["steps"], wall=j["wall_s"],
                cpu=float(open(f"{tmp}/{name}.cpu").read()),
                sss=j["sphere_steps_per_s_per_core"], wps=j["wall_s_per_sim_s"])

def best(read, name):  # the fastest of the REPEAT runs
    return max((read(f"{name}.{k}") for k in range(1, repeat + 1)), key=lambda d: d["sss"])

def lammps(name): return best(lammps1, name)
def rodbead(name): return best(rodbead1, name)

# issue 2's reference LAMMPS figures (one core): sphere-steps/s, wall s per simulated s
ref = {"bead_soft": (3.2e7, 60), "bead_stiff": (3.5e7, 1900),
       "rods_soft": (1.4e7, 170), "rods_stiff": (1.4e7, 5400)}
rows = [("bead bed, soft", "bead_soft", "beads_only_L14"), ("bead bed, stiff", "bead_stiff", "beads_only_L14"),
        ("rods+beads, soft", "rods_soft", "flock_L14"), ("rods+beads, stiff", "rods_stiff", "flock_L14")]
rb = {s: rodbead(s) for s in ("beads_only_L14", "flock_L14")}
print()
print("| case | LAMMPS spheres | LAMMPS dt (s) | LAMMPS sphere-steps/s | LAMMPS wall s/sim s | LAMMPS %CPU | "
      "issue-2 ref (sph-steps/s, wall s/sim s) | rodbead scene (spheres, dt) | rodbead sphere-steps/s | "
      "rodbead wall s/sim s | rodbead %CPU | ratio sphere-steps/s rodbead/LAMMPS | ratio wall s/sim s rodbead/LAMMPS |")
print("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
for label, lname, rname in rows:
    l, r = lammps(lname), rb[rname]
    print(f"| {label} | {l['spheres']} | {l['dt']:.3g} | {l['sss']:.3g} | {l['wps']:.4g} | {l['cpu']:.0f} | "
          f"{ref[lname][0]:.2g}, {ref[lname][1]:,} | {rname} ({r['spheres']}, {r['dt']:.3g}) | "
          f"{r['sss']:.3g} | {r['wps']:.4g} | {r['cpu']:.0f} | {r['sss'] / l['sss']:.3g} | {r['wps'] / l['wps']:.3g} |")
print()
print("sphere-steps/s ratio > 1: rodbead does more sphere-steps per second; wall s/sim s ratio < 1: "
      "rodbead simulates a second faster (1/ratio = speed-up). LAMMPS runs serially (1 process). "
      "%CPU well under 100 means the run shared its core: the numbers are then low.")
PY
