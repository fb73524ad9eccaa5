#!/usr/bin/env bash
# Installs the Debian dependencies (if missing) and builds sixpack in build/ (Release):
# everything, or only the CMake targets named as arguments (e.g. `build.sh sixpack`).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
bash "$root/scripts/install_deps.sh"
jobs=$(nproc)
cmake -S "$root" -B "$root/build" -G Ninja -DCMAKE_BUILD_TYPE=Release ${SIXPACK_CMAKE_ARGS:-} >/dev/null
targets=()
for t in "$@"; do targets+=(--target "$t"); done
cmake --build "$root/build" -j "$jobs" "${targets[@]}"
