#!/usr/bin/env bash
# The README's test command and what CI runs: installs what is missing
# (apt, as root or through sudo), builds into ./build, runs every test, then
# runs each of the 5 fuzz targets for 6 s, 30 s in all (scripts/fuzz.sh;
# FUZZ_SECONDS=0 skips it; the long runs are in docs/SECURITY.md).
# Exits non-zero when anything fails; ctest's summary line is printed.
#
#   scripts/test.sh              the suite (Release) + 6 s per fuzz target
#   scripts/test.sh --sanitize   the whole suite under ASan + UBSan, in ./build-asan
#   scripts/test.sh --tsan       the server and jobs tests under TSan, in ./build-tsan
#
# Environment: as scripts/build.sh, plus CTEST_JOBS (default 1: some service
# tests measure how fast a deadline is honoured, so they run alone),
# CTEST_ARGS (extra ctest arguments, word-split, e.g. "-R Clients") and
# FUZZ_SECONDS (seconds per fuzz target, default 6).
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
mode="${1:-}"
case "$mode" in
  "") default_dir="$ROOT/build" ;;
  --sanitize)
    default_dir="$ROOT/build-asan"
    export CMAKE_ARGS="${CMAKE_ARGS:-} -DPALLETPLAN_SANITIZE=address,undefined"
    # Leaks of gRPC's and protobuf's process-wide state at exit are not ours.
    export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=0:abort_on_error=1}"
    export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
    ;;
  --tsan)
    default_dir="$ROOT/build-tsan"
    export CMAKE_ARGS="${CMAKE_ARGS:-} -DPALLETPLAN_SANITIZE=thread"
    # scripts/tsan.supp: Debian's libraries are not built with TSan.
    export TSAN_OPTIONS="${TSAN_OPTIONS:-halt_on_error=1:second_deadlock_stack=1:suppressions=$ROOT/scripts/tsan.supp}"
    ;;
  *) echo "test.sh: unknown option '$mode' (none, --sanitize or --tsan)" >&2; exit 2 ;;
esac
BUILD_DIR="$(realpath -m "${BUILD_DIR:-$default_dir}")"
export BUILD_DIR

"$ROOT/scripts/install-deps.sh"
if [[ $mode == --tsan ]]; then
  # The server and jobs tests only (the planner and physics are single
  # threaded per call, and TSan slows them 5-15 x).
  "$ROOT/scripts/build.sh" --target jobs_test jobs_rpc_test jobs_crash_test server_runtime_test \
    palletd_test security_test palletd
  # shellcheck disable=SC2086
  ctest --test-dir "$BUILD_DIR" --output-on-failure --timeout 1200 --parallel "${CTEST_JOBS:-1}" \
    -R '^(jobs\.|WorkerPool|StopSource|Palletd|Security|MalformedOrder)' ${CTEST_ARGS:-}
  exit 0
fi
"$ROOT/scripts/build.sh"
# shellcheck disable=SC2086
ctest --test-dir "$BUILD_DIR" --output-on-failure --timeout 1200 \
  --parallel "${CTEST_JOBS:-1}" ${CTEST_ARGS:-}
if [[ -z $mode && ${FUZZ_SECONDS:-6} != 0 ]]; then
  "$ROOT/scripts/fuzz.sh" "${FUZZ_SECONDS:-6}"
fi
