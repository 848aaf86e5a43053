#!/usr/bin/env bash
# Sets up, builds (Release) and runs the main job: the paper reproduction.
# Until the sweep runner lands (issue 3) the main job interpolates the
# paper's Figure 1 data (four rotations at t = 1, 5, 9, 13,
# configs/data/paper-fig1.csv) with every paper method, writes the curves and
# summaries to results/fig1/, and prints a summary table.
# Usage: scripts/run.sh [DATA.csv]
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$here/scripts/setup.sh"
RIEMBEZ_TARGETS=riembez_cli "$here/scripts/build.sh" -DRIEMBEZ_BUILD_TESTS=OFF
bin="${RIEMBEZ_BUILD_DIR:-$here/build}/bin/riembez"
data="${1:-$here/configs/data/paper-fig1.csv}"
out="$here/results/fig1"
mkdir -p "$out"
for m in sa-c1 sa-c2-printed sa-c2; do
  "$bin" interpolate --method "$m" --input "$data" --samples 121 \
    --output "$out/$m.curve.csv" --json "$out/$m.summary.json"
done
/usr/bin/python3 "$here/scripts/summarize.py" "$out"/*.summary.json
