#!/usr/bin/env bash
# Installs every Debian package sixpack needs. Idempotent and quiet: packages already present are skipped.
set -euo pipefail
packages=(
  build-essential cmake pkg-config ninja-build
  libeigen3-dev libopencv-dev libassimp-dev libsuitesparse-dev libosmesa6-dev
  libyaml-cpp-dev nlohmann-json3-dev libcli11-dev libspdlog-dev libfmt-dev
  libgtest-dev libgmock-dev libbenchmark-dev libopen3d-dev
  clang libclang-rt-dev llvm  # scripts/fuzz.sh: libFuzzer, and llvm-symbolizer for its reports
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi
sudo_cmd=""
[ "$(id -u)" -ne 0 ] && sudo_cmd="sudo"
echo "sixpack: installing ${#missing[@]} Debian packages: ${missing[*]}" >&2
export DEBIAN_FRONTEND=noninteractive
$sudo_cmd apt-get update -qq
$sudo_cmd apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
