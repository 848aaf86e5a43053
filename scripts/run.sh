#!/usr/bin/env bash
# Sets up, builds (Release) and runs the main job: the paper reproduction.
#   scripts/run.sh           configs/paper.yaml -> out/results/paper/, the Fig. 1
#                            curves -> out/results/fig1/, their plots, and the
#                            report out/paper/reproduction.md
#   scripts/run.sh --all     every shipped config (configs/*.yaml) -> out/results/<name>/,
#                            then the same Fig. 1, plots and report
#   scripts/run.sh CONFIG    one config -> out/results/<name>/ and its plots
#   --update-results         (with any of the above) write the committed results/
#                            and paper/ instead of out/
# By default nothing tracked is touched: every run differs from the last in
# its timings and timestamps, so a fresh clone would otherwise be left dirty
# and a real change hard to tell from that noise. out/ is in .gitignore;
# RIEMBEZ_OUT names another folder. The report in out/ reads the committed
# results of the configs this run did not redo (linked from results/).
# Each sweep runs with --overwrite: finished results of a previous run in that
# folder are replaced. RIEMBEZ_JOBS sets the worker count (default: all cores).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"

usage() {
  echo "usage: scripts/run.sh [--update-results] [--all | CONFIG]" >&2
  exit 2
}
update=0 mode="" config=""
for a in "$@"; do
  case "$a" in
    --update-results) update=1 ;;
    --all) [ -z "$mode" ] || usage; mode=all ;;
    -*) usage ;;
    *) [ -z "$mode" ] || usage; mode=config; config="$a" ;;
  esac
done

if [ "$update" = 1 ]; then
  root="$here"
else
  root="${RIEMBEZ_OUT:-$here/out}"
fi
results="$root/results"
report="$root/paper/reproduction.md"

"$here/scripts/setup.sh"
RIEMBEZ_TARGETS=riembez_cli "$here/scripts/build.sh" -DRIEMBEZ_BUILD_TESTS=OFF
bin="${RIEMBEZ_BUILD_DIR:-$here/build}/bin/riembez"
jobs="${RIEMBEZ_JOBS:-$(nproc)}"
py=/usr/bin/python3
cd "$here"
mkdir -p "$results"

sweep() {  # sweep CONFIG: run it, summarise it, plot it
  local config="$1" name
  name="$(basename "$config" .yaml)"
  # A link to the committed results left by an earlier report: never write through it.
  if [ -L "$results/$name" ]; then rm "$results/$name"; fi
  "$bin" run "$config" --overwrite --jobs "$jobs" --out "$results/$name"
  "$py" "$here/scripts/summarize_table.py" "$results/$name/table.csv"
  "$py" "$here/scripts/plot.py" "$results/$name" >/dev/null
}

fig1() {  # the paper's Figure 1: curves, jets, summaries, the die and the jets plot
  local out="$results/fig1" m
  if [ -L "$out" ]; then rm "$out"; fi
  mkdir -p "$out"
  for m in sa-c1 sa-c2-printed sa-c2 sa-c2-exact msa-ceres riemannian-cubic rotation-spline; do
    "$bin" interpolate --method "$m" --input "$here/configs/data/paper-fig1.csv" --samples 121 \
      --output "$out/$m.curve.csv" --json "$out/$m.summary.json" --jets "$out/$m.jets.csv"
  done
  "$py" "$here/scripts/summarize.py" "$out"/*.summary.json
  "$py" "$here/scripts/render_fig1.py" sa-c1 riemannian-cubic --fig1-dir "$out" >/dev/null
}

report() {  # the report of $results; in out/, the configs not rerun come from results/
  local d name
  if [ "$update" = 0 ]; then
    for d in "$here"/results/*/; do
      name="$(basename "$d")"
      [ -e "$results/$name" ] || ln -s "$here/results/$name" "$results/$name"
    done
  fi
  mkdir -p "$(dirname "$report")"
  "$py" "$here/scripts/make_report.py" --results "$results" --out "$report"
}

case "$mode" in
  "")
    sweep "$here/configs/paper.yaml"
    fig1
    report
    ;;
  all)
    for c in "$here"/configs/*.yaml; do sweep "$c"; done
    fig1
    report
    ;;
  config)
    sweep "$config"
    ;;
esac

what="$results/"
[ "$mode" = config ] || what="$what and $report"
if [ "$update" = 1 ]; then
  echo "run.sh: regenerated the committed $what (see git status)"
else
  echo "run.sh: wrote $what (untracked; ./scripts/run.sh --update-results writes results/ and paper/)"
fi
