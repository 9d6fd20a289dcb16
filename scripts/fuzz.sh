#!/usr/bin/env bash
# Builds the libFuzzer targets (fuzz/: the order, plan and truss JSON
# readers, the proto -> domain conversion, the plan pre-checks) with Debian's
# clang-14 under ASan + UBSan into ./build-fuzz, seeds each from tests/data
# and runs each for SECONDS (default 30).
#
#   scripts/fuzz.sh [SECONDS] [TARGET...]     e.g. scripts/fuzz.sh 600 order_json
#
# Targets: order_json plan_json truss_json proto_convert plan_checks (default:
# all, one after the other). The corpus grows in build-fuzz/corpus/<target>;
# a crash leaves its input in build-fuzz/artifacts/<target>/ and makes the
# script exit 1 (make it a regression test, and keep the input in
# tests/data/fuzz/<target>/, which every run reads first). Prints
# one line per target: runs, time, corpus size, crashes.
# Environment: FUZZ_BUILD_DIR (default <repo>/build-fuzz), JOBS (default 2).
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
DIR="$(realpath -m "${FUZZ_BUILD_DIR:-$ROOT/build-fuzz}")"
SECONDS_EACH="${1:-30}"
shift || true
TARGETS=("$@")
((${#TARGETS[@]})) || TARGETS=(order_json plan_json truss_json proto_convert plan_checks)

CC=clang-14 CXX=clang++-14 cmake -S "$ROOT" -B "$DIR" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DPALLETPLAN_FUZZ=ON -DPALLETPLAN_BUILD_TESTS=OFF >/dev/null
cmake --build "$DIR" -j "${JOBS:-2}" --target make_seeds "${TARGETS[@]/%/_fuzz}"
rm -rf "$DIR/seeds"
"$DIR/fuzz/make_seeds" "$ROOT/tests/data" "$DIR/seeds"

failed=0
for t in "${TARGETS[@]}"; do
  corpus="$DIR/corpus/$t" artifacts="$DIR/artifacts/$t"
  mkdir -p "$corpus" "$artifacts"
  # Inputs that crashed a target once (each has a unit test too).
  regressions=()
  [[ -d $ROOT/tests/data/fuzz/$t ]] && regressions=("$ROOT/tests/data/fuzz/$t")
  log="$DIR/$t.log"
  # Leaks are not crashes of the reader (protobuf's and gRPC's globals).
  if ASAN_OPTIONS=detect_leaks=0:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1 \
    "$DIR/fuzz/${t}_fuzz" -max_total_time="$SECONDS_EACH" -timeout=10 -rss_limit_mb=2048 \
      -print_final_stats=1 -artifact_prefix="$artifacts/" "$corpus" "$DIR/seeds/$t" "${regressions[@]}" \
      >"$log" 2>&1; then
    status=ok
  else
    status=CRASH
    failed=1
  fi
  runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo ?)
  files=$(find "$corpus" -type f | wc -l)
  crashes=$(find "$artifacts" -type f | wc -l)
  echo "fuzz $t: $status, $runs runs in ${SECONDS_EACH} s, corpus $files files, $crashes crash inputs (log $log)"
  if [[ $status != ok ]]; then tail -40 "$log"; fi
done
exit $failed
