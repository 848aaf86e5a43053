#!/usr/bin/env bash
# Builds the libFuzzer harnesses of fuzz/ (clang-14, -fsanitize=fuzzer,
# address,undefined; into build-fuzz/ or $RIEMBEZ_FUZZ_BUILD_DIR) and runs
# each for SECONDS (default 60) from its committed seed corpus
# fuzz/corpus/<harness>/. An input over 1 s is a finding. The reader and
# config harnesses run with libFuzzer's -timeout=1. fuzz_interpolate runs
# the numerics, which the instrumented build (ASan, UBSan, coverage) makes
# 20-50x slower than Release, so there libFuzzer's -timeout is 60 (a hang;
# an input at 1 s in Release takes 20-50 s there),
# and the 1 s limit is checked where users run the code: afterwards every
# input of the fuzzer's corpus and every slow unit it reported is replayed
# by the Release build's replay_<harness> (fuzz/replay_main.cpp) with
# --max-seconds 1, through the same contract checks. That build is
# $RIEMBEZ_BUILD_DIR or build/; its replay binaries are built if missing.
#
#   scripts/fuzz.sh [SECONDS] [extra cmake args...]
#   RIEMBEZ_FUZZ_RUNS=1000000 scripts/fuzz.sh 3600   # stop each at 10^6 executions
#   RIEMBEZ_FUZZ_HARNESSES="fuzz_config" scripts/fuzz.sh 60
#   RIEMBEZ_FUZZ_WORKERS=2 RIEMBEZ_FUZZ_RUNS=1000000 scripts/fuzz.sh 7200   # 2 processes, 5*10^5 each
#
# New inputs go to build-fuzz/corpus/<harness>/ (the committed seeds are
# only read); a crash, leak or timeout is written to
# build-fuzz/artifacts/<harness>-crash-* (or -leak-, -timeout-) and makes the
# script exit 1 after the other harnesses have run. Reproduce one with
# `build-fuzz/bin/<harness> FILE`. Prints each harness's executions and time.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
seconds="${1:-60}"
shift $(( $# > 0 ? 1 : 0 ))
build="${RIEMBEZ_FUZZ_BUILD_DIR:-$here/build-fuzz}"
runs="${RIEMBEZ_FUZZ_RUNS:--1}"
harnesses="${RIEMBEZ_FUZZ_HARNESSES:-fuzz_data_csv fuzz_config fuzz_interpolate}"
workers="${RIEMBEZ_FUZZ_WORKERS:-1}"

# clang-14 and its runtime libraries (libFuzzer, the sanitizers), beside the
# project's own packages.
"$here/scripts/setup.sh"
missing=()
for p in clang-14 libclang-rt-14-dev; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  SUDO=""; if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
  echo "fuzz: installing ${missing[*]}" >&2
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

cmake -S "$here" -B "$build" -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_COMPILER=clang++-14 \
  -DRIEMBEZ_FUZZ=ON -DRIEMBEZ_BUILD_TESTS=OFF "$@" >/dev/null
# shellcheck disable=SC2086
cmake --build "$build" -j "${RIEMBEZ_JOBS:-$(nproc)}" --target $harnesses

status=0
summary=()
for h in $harnesses; do
  mkdir -p "$build/corpus/$h" "$build/artifacts"
  dict=()
  if [ -f "$here/fuzz/dict/$h.dict" ]; then dict=(-dict="$here/fuzz/dict/$h.dict"); fi
  # One process, or libFuzzer's -jobs: that many workers on the shared
  # corpus (each reloads the others' new inputs), each with runs/workers
  # executions; each worker logs to $build/$h.workers/fuzz-<k>.log.
  workdir="$build/$h.workers"
  rm -rf "$workdir"
  mkdir -p "$workdir"
  parallel=()
  per_worker="$runs"
  if [ "$workers" -gt 1 ]; then
    parallel=(-jobs="$workers" -workers="$workers")
    if [ "$runs" -gt 0 ]; then per_worker=$(( (runs + workers - 1) / workers )); fi
  fi
  log="$build/$h.log"
  echo "fuzz: $h for ${seconds} s (runs: $runs, workers: $workers)" >&2
  set +e
  timeout=1
  scale=()
  if [ "$h" = fuzz_interpolate ]; then
    timeout=60
    # Its corpus gathers inputs of 1-10 s instrumented (SPD(3) and Gr(4,2)
    # with msa-ceres, sa-c2-exact, popiel-noakes), and the entropic schedule
    # picked them so often that a worker ran 50 inputs a second: scaled by
    # execution time, the quick inputs are mutated up to 30x more often.
    scale=(-entropic_scale_per_exec_time=1)
  fi
  (cd "$workdir" && "$build/bin/$h" -timeout="$timeout" -report_slow_units=1 -max_total_time="$seconds" \
    -runs="$per_worker" -max_len=4096 -rss_limit_mb=2048 -print_final_stats=1 \
    -artifact_prefix="$build/artifacts/$h-" "${parallel[@]}" "${dict[@]}" "${scale[@]}" \
    "$build/corpus/$h" "$here/fuzz/corpus/$h") >"$log" 2>&1
  rc=$?
  set -e
  logs=("$log")
  if [ "$workers" -gt 1 ]; then logs=("$workdir"/fuzz-*.log); fi
  # Executions summed over the workers; the rate is per worker.
  execs=$(cat "${logs[@]}" | grep -o 'stat::number_of_executed_units: *[0-9]*' | grep -o '[0-9]*$' |
    awk '{s += $1} END {print (NR ? s : "?")}')
  secs=$(cat "${logs[@]}" | grep -o 'stat::average_exec_per_sec: *[0-9]*' | grep -o '[0-9]*$' | paste -sd/ -)
  broken=$(cat "${logs[@]}" | grep -c 'ERROR: \|contract broken\|runtime error\|Test unit written to .*-\(crash\|leak\|timeout\|oom\)-' || true)
  if [ "$rc" -ne 0 ] || [ "$broken" -ne 0 ]; then
    status=1
    summary+=("$h: FAILED (exit $rc) after $execs executions; see ${logs[*]} and $build/artifacts/")
    cat "${logs[@]}" | grep -m1 -A30 'ERROR:\|contract broken\|runtime error' >&2 || tail -n 30 "${logs[@]}" >&2
  else
    summary+=("$h: clean, $execs executions in $workers process(es) ($secs per second)")
  fi
done
# The Release replay: every corpus input, slow unit and finding within 1 s.
release="${RIEMBEZ_BUILD_DIR:-$here/build}"
replays=""
for h in $harnesses; do replays="$replays replay_$h"; done
RIEMBEZ_BUILD_DIR="$release" RIEMBEZ_TARGETS="$replays" "$here/scripts/build.sh" -DRIEMBEZ_BUILD_TESTS=ON >/dev/null
for h in $harnesses; do
  # The slow units of this run and the committed findings of this harness
  # (fuzz/findings/<prefix>-*).
  case "$h" in fuzz_data_csv) prefix=data-csv ;; fuzz_config) prefix=config ;; *) prefix=interpolate ;; esac
  slow=()
  while IFS= read -r -d '' f; do slow+=("$f"); done \
    < <(find "$build/artifacts" -maxdepth 1 -name "$h-slow-unit-*" -print0 2>/dev/null;
        find "$here/fuzz/findings" -maxdepth 1 -name "$prefix-*" -print0)
  set +e
  line=$("$release/bin/replay_$h" --max-seconds 1 "$build/corpus/$h" "$here/fuzz/corpus/$h" "${slow[@]}" 2>&1 | tail -1)
  rc=$?
  set -e
  if [ "$rc" -ne 0 ]; then
    status=1
    summary+=("$h: Release replay FAILED: $line")
  else
    summary+=("$h: Release $line")
  fi
done
printf 'fuzz: %s\n' "${summary[@]}" >&2
exit "$status"
