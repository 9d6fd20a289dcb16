#!/usr/bin/env bash
# Configures and builds palletplan into ./build (repo root).
#
# Environment: BUILD_DIR (default <repo>/build), BUILD_TYPE (default Release),
# JOBS (default 2), CMAKE_ARGS (extra configure arguments, word-split).
# Extra arguments are passed to `cmake --build` (e.g. `--target palletd`).
# Expects the packages of scripts/install-deps.sh; does not install them.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD_DIR="$(realpath -m "${BUILD_DIR:-$ROOT/build}")"
# shellcheck disable=SC2086
cmake -S "$ROOT" -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE="${BUILD_TYPE:-Release}" ${CMAKE_ARGS:-}
cmake --build "$BUILD_DIR" -j "${JOBS:-2}" "$@"
