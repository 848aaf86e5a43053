#!/usr/bin/env bash
# Benchmarks (issue 6): builds bench_riembez and bench_memory (Release), runs
# them, times scipy's RotationSpline on the same data in the same run, and
# writes results/bench/{bench.csv,bench.md,construct.png,gbench.json,
# scipy.json,memory.jsonl}. bench_memory builds and evaluates N = 10^6 (one
# process per method: peak RSS). RIEMBEZ_BENCH_MEMORY_N changes that N.
# Then copies bench.md into the README between its bench markers.
# Construction scaling: bench_scaling times every general method on S^2,
# SPD(3), Gr(4,2), H^2 and SO(3) at N = 100..10^4 and
# bench_scaling_report.py writes results/bench/{scaling.csv,scaling.md,
# scaling.png,scaling.jsonl} (the fitted exponents and sa-c2-exact's S^2 /
# SO(3) ratio), copied into the README between its scaling markers. It takes
# about 25 minutes (the Ceres methods on SPD(3) and Gr(4,2) at 10^4 most).
# Python bindings: scripts/bench_python.py times curve(t) against the C++
# batch it calls (one call on a small curve, and 1e5 times), in one process,
# and writes results/bench/{python.json,python.md}, copied into the README
# between its python-bench markers (under a minute).
# RIEMBEZ_BENCH_PARTS=so3, =scaling or =python runs some of the parts
# (default all three: "so3 scaling python"); RIEMBEZ_BENCH_SCALING_ARGS
# passes flags to bench_scaling (e.g. "--N 100,1000 --methods sa-c2-exact").
#   scripts/bench.sh [extra Google Benchmark flags, e.g. --benchmark_filter=Evaluate]
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
parts="${RIEMBEZ_BENCH_PARTS:-so3 scaling python}"
"$here/scripts/setup.sh"
targets="bench_riembez bench_memory bench_scaling"
if [[ " $parts " == *" python "* ]]; then targets="$targets _riembez"; fi
RIEMBEZ_TARGETS="$targets" "$here/scripts/build.sh" -DRIEMBEZ_BUILD_BENCHMARKS=ON
build="${RIEMBEZ_BUILD_DIR:-$here/build}"
bin="$build/bin/bench_riembez"
out="$here/results/bench"
mkdir -p "$out"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
# Copies FILE into README.md between the markers "<!-- NAME: ... -->" and
# "<!-- /NAME -->".
readme_insert() {
  /usr/bin/python3 - "$here/README.md" "$1" "$2" <<'PY'
import sys
readme, table, name = sys.argv[1], open(sys.argv[2]).read(), sys.argv[3]
text = open(readme).read()
a = next((line for line in text.splitlines() if line.startswith(f"<!-- {name}:")), None)
b = f"<!-- /{name} -->"
if a is not None and b in text:
    head, rest = text.split(a, 1)
    text = head + a + "\n" + table + rest[rest.index(b):]
    open(readme, "w").write(text)
PY
}
if [[ " $parts " == *" python "* ]]; then
  PYTHONPATH="$build/python" /usr/bin/python3 "$here/scripts/bench_python.py" --json "$tmp/python.json" \
    --md "$tmp/python.md"
  mv "$tmp/python.json" "$tmp/python.md" "$out/"
  readme_insert "$out/python.md" python-bench
fi
if [[ " $parts " == *" scaling "* ]]; then
  # shellcheck disable=SC2086
  "${RIEMBEZ_BUILD_DIR:-$here/build}/bin/bench_scaling" ${RIEMBEZ_BENCH_SCALING_ARGS:-} > "$tmp/scaling.jsonl"
  /usr/bin/python3 "$here/scripts/bench_scaling_report.py" "$tmp/scaling.jsonl" --out "$out"
  mv "$tmp/scaling.jsonl" "$out/"
  readme_insert "$out/scaling.md" scaling
fi
[[ " $parts " == *" so3 "* ]] || exit 0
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
readme_insert "$out/bench.md" bench
