#!/usr/bin/env bash
# Builds docker/Dockerfile and checks the image end to end on this machine:
# palletd runs as uid 10001, the HEALTHCHECK turns "healthy", and palletctl on
# the host gets a STABLE plan for examples/order.json through the published
# port, over TLS with a bearer token (test certificates made with openssl);
# then `docker stop` (SIGTERM) must end palletd with exit code 0.
# Prints the build time, the image size and the start-to-healthy time.
#
#   scripts/docker-check.sh                 build, then check
#   scripts/docker-check.sh --no-build      check the image already built
#
# Environment: DOCKER (default docker), IMAGE (default palletplan:latest),
# PORT (host port, default 50061, bound on 127.0.0.1 only), PALLETCTL (default
# build/clients/palletctl: build it first with scripts/build.sh --target
# palletctl), DOCKER_BUILD_ARGS (extra `docker build` arguments, word-split,
# e.g. "--network host" where the default bridge cannot reach the Debian
# mirror), HEALTHY_TIMEOUT (s, default 90).
#
# Needs a Docker engine and the debian:bookworm and debian:bookworm-slim base
# images (from Docker Hub, or imported locally). Exit 0 when every check
# passes; the container it started is removed on exit either way.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
DOCKER="${DOCKER:-docker}"
IMAGE="${IMAGE:-palletplan:latest}"
PORT="${PORT:-50061}"
PALLETCTL="${PALLETCTL:-$ROOT/build/clients/palletctl}"
HEALTHY_TIMEOUT="${HEALTHY_TIMEOUT:-90}"
NAME="palletplan-check-$$"

build=1
case "${1:-}" in
  "") ;;
  --no-build) build=0 ;;
  -h | --help) sed -n '2,20p' "$0"; exit 0 ;;
  *) echo "docker-check.sh: unknown option '$1' (see --help)" >&2; exit 2 ;;
esac
[[ -x $PALLETCTL ]] || {
  echo "docker-check.sh: no palletctl at $PALLETCTL (set PALLETCTL or build it)" >&2
  exit 2
}

now() { date +%s.%N; }
secs() { awk -v a="$1" -v b="$2" 'BEGIN { printf "%.1f", b - a }'; }
fail() { echo "docker-check.sh: FAIL: $*" >&2; exit 1; }

if ((build)); then
  t0=$(now)
  # shellcheck disable=SC2086
  "$DOCKER" build ${DOCKER_BUILD_ARGS:-} -f "$ROOT/docker/Dockerfile" -t "$IMAGE" "$ROOT"
  echo "build:            $(secs "$t0" "$(now)") s"
fi
size=$("$DOCKER" image inspect -f '{{.Size}}' "$IMAGE")
echo "image size:       $((size / 1000000)) MB ($size bytes)"

# The secured default: a CA, a server certificate for localhost, a token.
secrets=$(mktemp -d)
trap '"$DOCKER" rm -f "$NAME" >/dev/null 2>&1 || true; rm -rf "$secrets"' EXIT
(
  cd "$secrets"
  ec=(-newkey ec -pkeyopt ec_paramgen_curve:prime256v1 -nodes)
  openssl req -x509 "${ec[@]}" -keyout ca.key -out ca.pem -subj /CN=palletplan-check-ca -days 2
  openssl req "${ec[@]}" -keyout server.key -out server.csr -subj /CN=localhost
  printf 'subjectAltName=DNS:localhost,IP:127.0.0.1\n' >san.ext
  openssl x509 -req -in server.csr -CA ca.pem -CAkey ca.key -CAcreateserial -out server.pem \
    -days 2 -extfile san.ext
  token=$(openssl rand -hex 24)
  printf '%s\n' "$token" >check.token
  printf '{"clients": [{"client": "docker-check", "token": "%s"}]}\n' "$token" >clients.json
  chmod 0644 ./*  # the container's user (uid 10001) reads them through the mount
) >/dev/null 2>&1 || fail "openssl could not make the test certificates"
t0=$(now)
"$DOCKER" run -d --name "$NAME" -p "127.0.0.1:$PORT:50051" \
  -v "$secrets:/run/secrets/palletd:ro" "$IMAGE" >/dev/null
status=starting
deadline=$(awk -v a="$t0" -v t="$HEALTHY_TIMEOUT" 'BEGIN { printf "%d", a + t }')
while [[ $status == starting ]] && (($(date +%s) < deadline)); do
  sleep 0.5
  status=$("$DOCKER" inspect -f '{{.State.Health.Status}}' "$NAME")
done
[[ $status == healthy ]] || {
  "$DOCKER" logs "$NAME" >&2 || true
  fail "container is '$status' after $(secs "$t0" "$(now)") s, not healthy"
}
echo "start to healthy: $(secs "$t0" "$(now)") s"

uid=$("$DOCKER" exec "$NAME" id -u)
[[ $uid == 10001 ]] || fail "palletd runs as uid $uid, not 10001"
pid1=$("$DOCKER" exec "$NAME" cat /proc/1/comm)
[[ $pid1 == palletd ]] || fail "PID 1 is '$pid1', not palletd (SIGTERM would miss it)"
echo "user:             uid $uid, palletd is PID 1"

plan_out=$("$PALLETCTL" plan "$ROOT/examples/order.json" --server "127.0.0.1:$PORT" \
  --tls-ca "$secrets/ca.pem" --tls-server-name localhost --token-file "$secrets/check.token" \
  -o /dev/null) || fail "palletctl plan exited $? (not STABLE):"$'\n'"$plan_out"
grep -E '^(boxes stacked|verdict):' <<<"$plan_out"

t0=$(now)
"$DOCKER" stop "$NAME" >/dev/null
code=$("$DOCKER" inspect -f '{{.State.ExitCode}}' "$NAME")
[[ $code == 0 ]] || fail "palletd exited $code on docker stop"
echo "docker stop:      exit 0 after $(secs "$t0" "$(now)") s"
echo "docker-check.sh: all checks passed"
