#!/usr/bin/env bash
# Sets up, builds (Release) and runs every test: the GoogleTest suites via
# ctest and the Python tests of the scripts. Then it builds the same suite a
# second time with AddressSanitizer and UndefinedBehaviorSanitizer
# (RIEMBEZ_SANITIZE, in build-asan/ or $RIEMBEZ_ASAN_BUILD_DIR) and runs it
# again: a memory error, a leak or any undefined behaviour fails the run.
# RIEMBEZ_SANITIZE_PASS=0 skips that second pass (a quick local run; CI runs
# both). Times: README, "Reliability".
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$here/scripts/setup.sh"
export RIEMBEZ_REQUIRE_SCIPY=1  # scipy is installed by setup.sh: its comparison must run, not skip
jobs="${RIEMBEZ_JOBS:-$(nproc)}"

"$here/scripts/build.sh" -DRIEMBEZ_BUILD_TESTS=ON
build="${RIEMBEZ_BUILD_DIR:-$here/build}"
(cd "$build" && ctest --output-on-failure -j "$jobs")

case "${RIEMBEZ_SANITIZE_PASS:-1}" in
  1) ;;
  0)
    echo "test: sanitizer pass skipped (RIEMBEZ_SANITIZE_PASS=0)" >&2
    exit 0
    ;;
  *)
    echo "test: RIEMBEZ_SANITIZE_PASS must be 0 or 1, not '${RIEMBEZ_SANITIZE_PASS}'" >&2
    exit 2
    ;;
esac
asan="${RIEMBEZ_ASAN_BUILD_DIR:-$here/build-asan}"
RIEMBEZ_BUILD_DIR="$asan" "$here/scripts/build.sh" -DRIEMBEZ_BUILD_TESTS=ON -DRIEMBEZ_SANITIZE=ON
# Abort at the first finding, with a stack; leaks are findings too. The
# CLI that the tests start inherits these.
export ASAN_OPTIONS="halt_on_error=1:abort_on_error=1:detect_leaks=1:strict_string_checks=1:check_initialization_order=1"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1"
# The Python suites run too: they preload the ASan runtime into the plain
# python3 and turn leak detection off for the interpreter
# (the top-level CMakeLists.txt says why). Left out of this pass: the one-node Slurm
# test (label slurm). It runs the whole configs/sweep-N.yaml twice, an
# 8-task array and an unsharded run; instrumented that took more than its
# 20-minute timeout, half of CI's whole budget. What it checks is Slurm's
# side (submission, cancel and requeue, the array script, the merge of the
# shards), which the Release pass runs; the instrumented code it would
# drive (run --shard, --resume after a kill, merge) runs in this pass
# through the SweepCli tests.
#
# Also left out, by name: three tests whose instrumented run was a third of
# the pass's time (about 1300 of 3300 test-seconds, measured) and whose code
# the pass runs through other tests. Each holds a numerical claim at a size
# that only the Release pass can afford:
#  - the stress config's smoke grid (every method at sigma 3 and N = 32 on
#    four spaces; the other configs' smoke grids, sweep-manifolds' among
#    them, and MethodContract run every method on every space here);
#  - SoNJets.EqualTheGenericTaylor2JetsToOneInATrillion (the SO(4..8) jets
#    against the generic path at every size and side; the other SoNJets
#    tests run the same kernels);
#  - RiemannianCubic.YardstickBiasIsBelowOneEMinus4AtThirtyTwoPointsPerSegment
#    (a convergence claim at 32 points per segment; the other RiemannianCubic
#    tests run the same solve).
# (ctest's names of parameterised tests end in "  # GetParam() = ...".)
heavy='SmokeGrid\.RunsWithEveryRowAResultOrAnExpectedFailure/stress( |$)'
heavy+='|^SoNJets\.EqualTheGenericTaylor2JetsToOneInATrillion$'
heavy+='|^RiemannianCubic\.YardstickBiasIsBelowOneEMinus4AtThirtyTwoPointsPerSegment$'
(cd "$asan" && ctest --output-on-failure -j "$jobs" -LE slurm -E "$heavy")
