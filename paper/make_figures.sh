#!/usr/bin/env bash
# Regenerates every simulation figure of the paper and fills the report.
#
#   bash paper/make_figures.sh BUILD_DIR [PRESET]      (the Makefile: `make figures [PRESET=...]`)
#
# Builds nothing (the Makefile has built BUILD_DIR/bin). For each workflows/fig*.json it runs
#   BUILD_DIR/bin/rodbead run WORKFLOW --preset PRESET -j JOBS --bin BUILD_DIR/bin
# then, for every figure stage of that run (stages named fig<NN>..., executable rb-figure), looks
# the stored file up in results/index.sqlite, exports /figure/png and /figure/summary with
# `h5dump -b`, runs `rodbead audit` on the file, and finally writes paper/report.md from
# paper/report.template.md with those numbers, the preset and the provenance filled in.
# Environment: JOBS (default 2), RESULTS (results directory, default results), ONLY (a
# space-separated list of workflow names to run; default all).
set -uo pipefail

ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$ROOT" || exit 1
BUILD=${1:-build}
PRESET=${2:-smoke}
JOBS=${JOBS:-2}
RESULTS=${RESULTS:-results}
BIN=$(cd "$BUILD/bin" 2>/dev/null && pwd) || { echo "make_figures: no $BUILD/bin (build first: make build)" >&2; exit 2; }
RODBEAD=$BIN/rodbead
FIGDIR=paper/figures
REPORT=paper/report.md
TEMPLATE=paper/report.template.md

for tool in sqlite3 h5dump gnuplot; do
  command -v "$tool" >/dev/null || { echo "make_figures: $tool is missing (make deps installs it)" >&2; exit 2; }
done
[ -x "$RODBEAD" ] || { echo "make_figures: $RODBEAD is missing (make build)" >&2; exit 2; }
[ -x "$BIN/rb-figure" ] || { echo "make_figures: $BIN/rb-figure is missing (make build)" >&2; exit 2; }

mkdir -p "$FIGDIR/logs" "$FIGDIR/fragments"
DB=$RESULTS/index.sqlite

case $PRESET in
  smoke) NOTE="smoke: wiring check, not physics" ;;
  small) NOTE="small: laptop size, indicative only" ;;
  paper) NOTE="paper size" ;;
  *) NOTE="preset $PRESET" ;;
esac

sql() { sqlite3 -batch -noheader "$DB" "$@"; }
now() { date +%s.%N; }
elapsed() { awk -v a="$1" -v b="$2" 'BEGIN { printf "%.1f", b - a }'; }

# ---------------------------------------------------------------------------------------------
# 1. Run the workflows.

WORKFLOWS=()
for wf in workflows/fig*.json; do
  name=$(basename "$wf" .json)
  if [ -n "${ONLY:-}" ] && [[ " $ONLY " != *" $name "* ]]; then continue; fi
  WORKFLOWS+=("$name")
done
[ ${#WORKFLOWS[@]} -gt 0 ] || { echo "make_figures: no workflows/fig*.json selected" >&2; exit 2; }

declare -A RC WALL
failed=()
t_all=$(now)
echo "make_figures: preset $PRESET, -j $JOBS, results in $RESULTS/, ${#WORKFLOWS[@]} workflows"
for name in "${WORKFLOWS[@]}"; do
  t0=$(now)
  "$RODBEAD" run "workflows/$name.json" --preset "$PRESET" -j "$JOBS" --bin "$BIN" \
    --results "$RESULTS" > "$FIGDIR/logs/$name.log" 2>&1
  RC[$name]=$?
  WALL[$name]=$(elapsed "$t0" "$(now)")
  summary=$(tail -n 1 "$FIGDIR/logs/$name.log")
  printf '  %-24s %7s s  %s\n' "$name" "${WALL[$name]}" "$summary"
  if [ "${RC[$name]}" -ne 0 ]; then
    failed+=("$name")
    echo "    FAILED (exit ${RC[$name]}); see $FIGDIR/logs/$name.log" >&2
  fi
done
T_RUN=$(elapsed "$t_all" "$(now)")

# ---------------------------------------------------------------------------------------------
# 2. Export the figures and audit them.

# fig<NN>... stage name of a stage id "workflow/fig02a" (figure stages have no sweep).
declare -A FIG_WF FIG_FILE FIG_KEY
FIGS=()
for name in "${WORKFLOWS[@]}"; do
  run_id=$(sql "SELECT MAX(run_id) FROM runs WHERE workflow='$name' AND preset='$PRESET'")
  [ -n "$run_id" ] || continue
  while IFS='|' read -r stage key file; do
    [ -n "$stage" ] || continue
    fig=${stage#"$name/"}
    FIGS+=("$fig")
    FIG_WF[$fig]=$name
    FIG_KEY[$fig]=$key
    FIG_FILE[$fig]=$RESULTS/$file
  done < <(sql "SELECT e.stage, e.key, a.file FROM events e JOIN artifacts a ON a.key = e.key
                WHERE e.run_id = $run_id AND e.kind IN ('finished', 'cache_hit')
                  AND e.stage GLOB '$name/fig[0-9]*' ORDER BY e.stage")
done

export_bytes() { # FILE DATASET OUT
  h5dump -b -d "$2" -o "$3" "$1" > /dev/null 2>&1
}

declare -A AUDIT_OK
for fig in "${FIGS[@]}"; do
  file=${FIG_FILE[$fig]}
  export_bytes "$file" /figure/png "$FIGDIR/$fig.png"
  export_bytes "$file" /figure/summary "$FIGDIR/fragments/$fig.summary.md"
  export_bytes "$file" /figure/summary_json "$FIGDIR/$fig.json"
  if "$RODBEAD" audit "$file" --results "$RESULTS" > "$FIGDIR/$fig.audit.txt" 2>&1; then
    AUDIT_OK[$fig]=1
  else
    AUDIT_OK[$fig]=0
  fi
done

# ---------------------------------------------------------------------------------------------
# 3. The report.

# One figure's block: image, provenance summary, the measured numbers with the preset's caveat.
fragment() { # FIG
  local fig=$1 wf=${FIG_WF[$1]} key=${FIG_KEY[$1]} audit=$FIGDIR/$1.audit.txt
  local files sims verdict executables status
  files=$(grep -E '^ *artifact [0-9a-f]{64}' "$audit" | awk '{print $2}' | sort -u | wc -l)
  sims=$(grep -E '^ *artifact [0-9a-f]{64}  stage [^ ]*/sim' "$audit" | awk '{print $2}' | sort -u | wc -l)
  verdict=$(tail -n 1 "$audit")
  executables=$(awk '/^ *executable / { name = $2 }
                     / identity / { for (i = 1; i < NF; i++) if ($i == "identity") print name " " substr($(i + 1), 1, 12) }' \
                "$audit" | sort -u | awk '{ printf "%s%s `%s`", (NR > 1 ? ", " : ""), $1, $2 }')
  status=$([ "${AUDIT_OK[$fig]}" = 1 ] && echo "every stored file matches its recorded SHA-256" || echo "**AUDIT FAILED**")
  echo "![$fig](figures/$fig.png)"
  echo
  echo "Made by \`workflows/$wf.json\`, stage \`$fig\`, preset **$PRESET**; artifact \`${key:0:16}\`"
  echo "(\`${FIG_FILE[$fig]}\`). Provenance: \`rodbead audit\` re-hashed the $files stored files of the"
  echo "lineage ($sims simulations): $status ($verdict). Executables (identity): $executables."
  echo "Full lineage: [figures/$fig.audit.txt](figures/$fig.audit.txt); numbers as JSON:"
  echo "[figures/$fig.json](figures/$fig.json); plotted data and gnuplot script: \`/figure/script\` in the artifact."
  echo
  awk -v note="$NOTE" '
    /^\| quantity \| value \|$/ { print "| quantity | value | preset |"; next }
    /^\|---\|---\|$/           { print "|---|---|---|"; next }
    /^\| /                     { print $0 " " note " |"; next }
                               { print }' "$FIGDIR/fragments/$fig.summary.md"
}

for fig in "${FIGS[@]}"; do
  fragment "$fig" > "$FIGDIR/fragments/$fig.md"
done

{
  echo "| workflow | exit | wall s now | stages run now | cached | wall s / CPU s of all its stages, as first computed |"
  echo "|---|---|---|---|---|---|"
  for name in "${WORKFLOWS[@]}"; do
    run_id=$(sql "SELECT MAX(run_id) FROM runs WHERE workflow='$name' AND preset='$PRESET'")
    [ -n "$run_id" ] || run_id=-1
    done_n=$(sql "SELECT COUNT(*) FROM events WHERE run_id=$run_id AND kind='finished'")
    hit_n=$(sql "SELECT COUNT(*) FROM events WHERE run_id=$run_id AND kind='cache_hit'")
    cost=$(sql "SELECT printf('%.1f / %.1f', COALESCE(SUM(s.wall_s), 0), COALESCE(SUM(s.cpu_s), 0))
                FROM (SELECT DISTINCT key FROM events WHERE run_id=$run_id
                        AND kind IN ('finished', 'cache_hit')) e
                JOIN artifacts a ON a.key = e.key JOIN stages s ON s.stage_run = a.stage_run")
    echo "| \`$name\` | ${RC[$name]} | ${WALL[$name]} | $done_n | $hit_n | $cost |"
  done
} > "$FIGDIR/fragments/runs.md"

HOST=$(hostname)
DATE=$(date -u +%Y-%m-%dT%H:%M:%SZ)
GIT=$(git rev-parse --short HEAD 2>/dev/null || echo unknown)
git diff --quiet HEAD 2>/dev/null || GIT="$GIT (with uncommitted changes)"

awk -v preset="$PRESET" -v note="$NOTE" -v host="$HOST" -v date="$DATE" -v git="$GIT" \
    -v total="$T_RUN" -v jobs="$JOBS" -v dir="$FIGDIR/fragments" '
  {
    gsub(/@PRESET@/, preset); gsub(/@NOTE@/, note); gsub(/@HOST@/, host); gsub(/@DATE@/, date);
    gsub(/@GIT@/, git); gsub(/@TOTAL@/, total); gsub(/@JOBS@/, jobs)
  }
  /^<!-- figure: [A-Za-z0-9_-]+ -->$/ {
    fig = $3; file = dir "/" fig ".md"
    if ((getline line < file) > 0) {
      print line
      while ((getline line < file) > 0) print line
      close(file)
    } else {
      print "*Figure " fig " was not produced in this run (see the run table below).*"
    }
    next
  }
  /^<!-- runs -->$/ {
    file = dir "/runs.md"
    while ((getline line < file) > 0) print line
    close(file)
    next
  }
  { print }' "$TEMPLATE" > "$REPORT.tmp" && mv "$REPORT.tmp" "$REPORT"

# ---------------------------------------------------------------------------------------------
echo "make_figures: all workflows in $T_RUN s"
echo "  figures:    $FIGDIR/*.png (${#FIGS[@]}): ${FIGS[*]}"
echo "  numbers:    $FIGDIR/*.json; provenance: $FIGDIR/*.audit.txt; run logs: $FIGDIR/logs/"
echo "  report:     $REPORT"
echo "  results:    $RESULTS/ (index.sqlite, store/); rodbead log / audit / status read it"
if [ ${#failed[@]} -gt 0 ]; then
  echo "make_figures: FAILED workflows: ${failed[*]}" >&2
  exit 1
fi
for fig in "${FIGS[@]}"; do
  [ "${AUDIT_OK[$fig]}" = 1 ] || { echo "make_figures: audit failed for $fig" >&2; exit 1; }
done
