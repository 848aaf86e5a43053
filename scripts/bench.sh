#!/usr/bin/env bash
# Benchmarks (issue 6): builds bench_riembez and bench_memory (Release), runs
# them, times scipy's RotationSpline on the same data in the same run, and
# writes results/bench/{bench.csv,bench.md,construct.png,gbench.json,
# scipy.json,memory.jsonl}. bench_memory builds and evaluates N = 10^6 (one
# process per method: peak RSS). RIEMBEZ_BENCH_MEMORY_N changes that N.
# Then copies bench.md into the README between its bench markers.
#   scripts/bench.sh [extra Google Benchmark flags, e.g. --benchmark_filter=Evaluate]
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$here/scripts/setup.sh"
RIEMBEZ_TARGETS="bench_riembez bench_memory" "$here/scripts/build.sh" -DRIEMBEZ_BUILD_BENCHMARKS=ON
bin="${RIEMBEZ_BUILD_DIR:-$here/build}/bin/bench_riembez"
out="$here/results/bench"
mkdir -p "$out"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
RIEMBEZ_BENCH_DATA="$tmp/data.csv" "$bin" --benchmark_format=json --benchmark_out="$tmp/gbench.json" \
  --benchmark_out_format=json "$@" >/dev/null
/usr/bin/python3 "$here/scripts/bench_scipy.py" "$tmp/data.csv" > "$tmp/scipy.json"
memN="${RIEMBEZ_BENCH_MEMORY_N:-1000000}"
for m in sa-c1-local sa-c2-exact rotation-spline; do
  "${RIEMBEZ_BUILD_DIR:-$here/build}/bin/bench_memory" "$m" "$memN" 1000000 >> "$tmp/memory.jsonl"
done
/usr/bin/python3 "$here/scripts/bench_report.py" "$tmp/gbench.json" "$tmp/scipy.json" --memory "$tmp/memory.jsonl" \
  --out "$out"
mv "$tmp/gbench.json" "$tmp/scipy.json" "$tmp/memory.jsonl" "$out/"
/usr/bin/python3 - "$here/README.md" "$out/bench.md" <<'PY'
import sys
readme, table = sys.argv[1], open(sys.argv[2]).read()
text = open(readme).read()
a, b = "<!-- bench: scripts/bench.sh writes this table -->", "<!-- /bench -->"
if a in text and b in text:
    head, rest = text.split(a, 1)
    text = head + a + "\n" + table + rest[rest.index(b):]
    open(readme, "w").write(text)
PY
