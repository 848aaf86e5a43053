#!/usr/bin/env bash
# Configures and builds riembez in Release into build/ (or $RIEMBEZ_BUILD_DIR).
# Usage: scripts/build.sh [extra cmake args...]; RIEMBEZ_TARGETS limits targets.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${RIEMBEZ_BUILD_DIR:-$here/build}"
jobs="${RIEMBEZ_JOBS:-$(nproc)}"
cmake -S "$here" -B "$build" -DCMAKE_BUILD_TYPE=Release -DPython3_EXECUTABLE=/usr/bin/python3 "$@" >/dev/null
if [ -n "${RIEMBEZ_TARGETS:-}" ]; then
  # shellcheck disable=SC2086
  cmake --build "$build" -j "$jobs" --target $RIEMBEZ_TARGETS
else
  cmake --build "$build" -j "$jobs"
fi
