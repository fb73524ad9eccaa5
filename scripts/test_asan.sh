#!/usr/bin/env bash
# Builds sixpack with AddressSanitizer and UndefinedBehaviorSanitizer (CMakePresets.json, preset
# `asan`, in build-asan/) and runs the CTest suite under them: any report fails its test.
# Arguments go to ctest (e.g. `-L unit`, `-R Config`). SIXPACK_ASAN_TARGETS, when set, builds
# only those CMake targets (e.g. "core_tests data_tests"; pass `-E _NOT_BUILT` then, to skip the
# placeholders CTest lists for the test programs not built); SIXPACK_ASAN_JOBS sets the parallelism.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
bash "$root/scripts/install_deps.sh"
cd "$root"
jobs=${SIXPACK_ASAN_JOBS:-$(nproc)}
cmake --preset asan >/dev/null
targets=()
for t in ${SIXPACK_ASAN_TARGETS:-}; do targets+=(--target "$t"); done
cmake --build --preset asan -j "$jobs" "${targets[@]}"
ctest --preset asan -j "$jobs" "$@"
