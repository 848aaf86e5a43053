#!/usr/bin/env bash
# Sets up, builds (Release) and runs every test: the GoogleTest suites via
# ctest and the Python tests of the scripts. With RIEMBEZ_SANITIZE_PASS=1 it
# then builds the same suite a second time with AddressSanitizer and
# UndefinedBehaviorSanitizer (RIEMBEZ_SANITIZE, in build-asan/ or
# $RIEMBEZ_ASAN_BUILD_DIR) and runs it again: a memory error, a leak or any
# undefined behaviour fails the run. Opt-in until a complete sanitizer run of
# the suite has been measured clean and within CI's budget (README).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$here/scripts/setup.sh"
export RIEMBEZ_REQUIRE_SCIPY=1  # scipy is installed by setup.sh: its comparison must run, not skip
jobs="${RIEMBEZ_JOBS:-$(nproc)}"

"$here/scripts/build.sh" -DRIEMBEZ_BUILD_TESTS=ON
build="${RIEMBEZ_BUILD_DIR:-$here/build}"
(cd "$build" && ctest --output-on-failure -j "$jobs")

if [ "${RIEMBEZ_SANITIZE_PASS:-0}" != "1" ]; then
  echo "test: sanitizer pass not run (RIEMBEZ_SANITIZE_PASS=1 runs it)" >&2
  exit 0
fi
asan="${RIEMBEZ_ASAN_BUILD_DIR:-$here/build-asan}"
RIEMBEZ_BUILD_DIR="$asan" "$here/scripts/build.sh" -DRIEMBEZ_BUILD_TESTS=ON -DRIEMBEZ_SANITIZE=ON
# Abort at the first finding, with a stack; leaks are findings too. The
# CLI that the tests start inherits these.
export ASAN_OPTIONS="halt_on_error=1:abort_on_error=1:detect_leaks=1:strict_string_checks=1:check_initialization_order=1"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1"
(cd "$asan" && ctest --output-on-failure -j "$jobs")
