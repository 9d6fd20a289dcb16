#!/usr/bin/env bash
# Checks that `install-deps.sh --runtime` covers every shared library the
# given binaries link: each library's Debian package must be in the runtime
# list, a dependency of a package in it, or of priority "required" (present
# in every Debian image, debian:bookworm-slim included).
#
#   scripts/check-runtime-deps.sh build/server/palletd build/clients/palletctl
#
# Exit 0 when covered, 1 listing the missing packages. Keeps docker/'s
# runtime stage from drifting away from what the build links.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
(($# > 0)) || { echo "usage: $0 BINARY..." >&2; exit 2; }

mapfile -t runtime < <("$ROOT/scripts/install-deps.sh" --print-runtime)
# The runtime list and everything it depends on.
covered="$(apt-cache depends --recurse --no-recommends --no-suggests --no-conflicts \
  --no-breaks --no-replaces --no-enhances --installed "${runtime[@]}" 2>/dev/null |
  grep -v '^ ' | sed 's/:.*//' | sort -u)"

missing=()
for bin in "$@"; do
  [[ -x $bin ]] || { echo "check-runtime-deps: not an executable: $bin" >&2; exit 2; }
  while read -r lib; do
    [[ -n $lib ]] || continue
    pkg=""
    for candidate in "$lib" "$(realpath "$lib")" "${lib#/usr}" "/usr${lib}"; do
      pkg="$(dpkg-query -S "$candidate" 2>/dev/null | head -n1 | cut -d: -f1 || true)"
      [[ -n $pkg ]] && break
    done
    if [[ -z $pkg ]]; then
      echo "check-runtime-deps: $bin links $lib, which no Debian package owns" >&2
      missing+=("$lib")
      continue
    fi
    if grep -qx "$pkg" <<<"$covered"; then continue; fi
    priority="$(dpkg-query -W -f='${Priority}' "$pkg" 2>/dev/null || true)"
    [[ $priority == required ]] && continue
    echo "check-runtime-deps: $bin links $lib from $pkg, not in install-deps.sh --runtime" >&2
    missing+=("$pkg")
  done < <(ldd "$bin" | awk '/=> \// {print $3}')
done
if ((${#missing[@]} > 0)); then
  echo "check-runtime-deps: add to RUNTIME_PACKAGES: $(printf '%s\n' "${missing[@]}" | sort -u | tr '\n' ' ')" >&2
  exit 1
fi
echo "check-runtime-deps: runtime packages cover $*"
