#!/usr/bin/env bash
# The README's test command and what CI runs: installs what is missing
# (apt, as root or through sudo), builds into ./build and runs every test.
# Exits non-zero when anything fails; ctest's summary line is printed.
#
# Environment: as scripts/build.sh, plus CTEST_JOBS (default 1: some service
# tests measure how fast a deadline is honoured, so they run alone) and
# CTEST_ARGS (extra ctest arguments, word-split, e.g. "-R Clients").
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD_DIR="$(realpath -m "${BUILD_DIR:-$ROOT/build}")"
export BUILD_DIR

"$ROOT/scripts/install-deps.sh"
"$ROOT/scripts/build.sh"
# shellcheck disable=SC2086
ctest --test-dir "$BUILD_DIR" --output-on-failure --timeout 1200 \
  --parallel "${CTEST_JOBS:-1}" ${CTEST_ARGS:-}
