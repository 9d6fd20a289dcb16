#!/usr/bin/env bash
# The README's main command: installs what is missing, builds, starts palletd
# on a free loopback port, plans examples/order.json with palletctl (plan in
# out/plan.json), prints palletctl's summary and stops palletd again.
#
# Usage: scripts/run-example.sh [ORDER.json [palletctl plan flags...]]
# Environment: as scripts/build.sh. Exit code: palletctl's (0 = stable plan).
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD_DIR="$(realpath -m "${BUILD_DIR:-$ROOT/build}")"
export BUILD_DIR
ORDER="${1:-$ROOT/examples/order.json}"
shift || true

"$ROOT/scripts/install-deps.sh"
"$ROOT/scripts/build.sh" --target palletd palletctl

PALLETD="$BUILD_DIR/server/palletd"
PALLETCTL="$BUILD_DIR/clients/palletctl"
mkdir -p "$ROOT/out"
LOG="$(mktemp -t palletd.XXXXXX.log)"
PID=""
stop_palletd() {
  if [[ -n $PID ]] && kill -0 "$PID" 2>/dev/null; then
    kill -TERM "$PID" 2>/dev/null || true
    for _ in $(seq 1 100); do kill -0 "$PID" 2>/dev/null || break; sleep 0.1; done
    kill -KILL "$PID" 2>/dev/null || true
    wait "$PID" 2>/dev/null || true
  fi
  rm -f "$LOG"
}
trap stop_palletd EXIT
trap 'exit 130' INT TERM

# Port 0: palletd binds a free port and prints the address it bound on stdout.
# Its embedded defaults are used otherwise (job store in a temporary folder).
STORE_DIR="$(mktemp -d -t palletd-store.XXXXXX)"
trap 'stop_palletd; rm -rf "$STORE_DIR"' EXIT
(cd "$STORE_DIR" && exec "$PALLETD" --listen 127.0.0.1:0) >"$LOG" 2>&1 &
PID=$!

PORT=""
for _ in $(seq 1 300); do
  PORT="$(grep -oE '127\.0\.0\.1:[0-9]+' "$LOG" | grep -v ':0$' | head -n1 | cut -d: -f2 || true)"
  [[ -n $PORT ]] && break
  if ! kill -0 "$PID" 2>/dev/null; then
    echo "run-example.sh: palletd exited before it listened:" >&2
    cat "$LOG" >&2
    exit 1
  fi
  sleep 0.1
done
if [[ -z $PORT ]]; then
  echo "run-example.sh: palletd printed no port within 30 s:" >&2
  cat "$LOG" >&2
  exit 1
fi
echo "palletd listening on 127.0.0.1:$PORT (pid $PID)"

set +e
"$PALLETCTL" plan "$ORDER" -o "$ROOT/out/plan.json" --server "127.0.0.1:$PORT" "$@"
rc=$?
set -e
echo "plan written to out/plan.json (palletctl exit code $rc)"
exit "$rc"
