#!/usr/bin/env bash
# Builds the libFuzzer targets of fuzz/ (clang, -fsanitize=fuzzer,address,undefined) in build-fuzz/
# and runs each for SECONDS (default 60) over a scratch copy of its seed corpus fuzz/corpus/<name>/,
# so the seeds in the repository stay as they are. Any crash, leak or sanitizer report fails the
# script; the reproducer is left in build-fuzz/findings/<name>/.
# Usage: scripts/fuzz.sh [SECONDS]    (SIXPACK_FUZZ_JOBS sets the build's parallelism)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
seconds=${1:-60}
build="$root/build-fuzz"
bash "$root/scripts/install_deps.sh"
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_CXX_COMPILER=clang++ \
  -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSIXPACK_FUZZ=ON -DSIXPACK_BUILD_TESTS=OFF \
  -DSIXPACK_BUILD_BENCH=OFF >/dev/null
targets=()
for source in "$root"/fuzz/*_fuzz.cpp; do targets+=("$(basename "$source" .cpp)"); done
build_args=()
for t in "${targets[@]}"; do build_args+=(--target "$t"); done
cmake --build "$build" -j "${SIXPACK_FUZZ_JOBS:-$(nproc)}" "${build_args[@]}"

# Targets whose entry point reads a file write it here (fuzz/fuzz_support.h: write_temp_file).
export TMPDIR="$build/tmp"
mkdir -p "$TMPDIR"
failed=()
for t in "${targets[@]}"; do
  name=${t%_fuzz}
  corpus="$build/corpus/$name"
  findings="$build/findings/$name"
  rm -rf "$corpus" && mkdir -p "$corpus" "$findings"
  cp "$root/fuzz/corpus/$name"/* "$corpus"/
  echo "fuzz: $t for ${seconds}s" >&2
  # -rss_limit_mb: the readers must refuse what a header declares, not allocate it.
  if ! "$build/fuzz/$t" -max_total_time="$seconds" -rss_limit_mb=2048 -timeout=10 \
    -print_final_stats=1 -artifact_prefix="$findings/" "$corpus" >"$build/findings/$name.log" 2>&1; then
    echo "fuzz: $t FAILED, see $build/findings/$name.log and $findings/" >&2
    failed+=("$t")
  fi
done
if [ ${#failed[@]} -gt 0 ]; then
  echo "fuzz: ${#failed[@]} target(s) failed: ${failed[*]}" >&2
  exit 1
fi
echo "fuzz: all ${#targets[@]} targets ran ${seconds}s without a finding" >&2
