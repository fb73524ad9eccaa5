#!/usr/bin/env bash
# Installs the Debian dependencies (if missing) and builds sixpack in build/ (Release).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
bash "$root/scripts/install_deps.sh"
jobs=$(nproc)
cmake -S "$root" -B "$root/build" -G Ninja -DCMAKE_BUILD_TYPE=Release ${SIXPACK_CMAKE_ARGS:-} >/dev/null
cmake --build "$root/build" -j "$jobs"
