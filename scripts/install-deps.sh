#!/usr/bin/env bash
# Installs the Debian bookworm packages capfit builds and tests with, and only those missing.
# Does nothing (no apt-get call at all) when everything is present. Needs root or sudo to install.
# `install-deps.sh fuzz` adds what scripts/fuzz.sh needs: clang, libFuzzer with the clang
# sanitizer runtimes (libclang-rt-14-dev, only recommended by clang-14) and llvm-symbolizer
# (llvm-14) for readable reports. The gcc sanitizer runtimes come with build-essential.
# `install-deps.sh browser` adds headless Chromium (chromium, chromium-driver) for the report's
# browser check, capfit_report_browser (docs/testing.md), which is skipped without it.
set -euo pipefail

packages=(
  build-essential cmake pkg-config python3
  libeigen3-dev libgsl-dev libnlopt-cxx-dev libceres-dev libhdf5-dev
  libcli11-dev libtomlplusplus-dev nlohmann-json3-dev libgtest-dev libgmock-dev libbenchmark-dev
  # OpenCV's four modules capfit uses (images and videos; optional at build time, CAPFIT_WITH_OPENCV)
  libopencv-core-dev libopencv-imgproc-dev libopencv-imgcodecs-dev libopencv-videoio-dev
)
for extra in "$@"; do
  case $extra in
    fuzz) packages+=(clang-14 libclang-rt-14-dev llvm-14) ;;
    browser) packages+=(chromium chromium-driver) ;;
    *) echo "install-deps.sh: unknown package set '$extra' (expected: fuzz, browser)" >&2; exit 2 ;;
  esac
done

missing=()
for p in "${packages[@]}"; do
  status=$(dpkg-query -W -f='${db:Status-Status}' "$p" 2>/dev/null || true)
  [ "$status" = "installed" ] || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0

echo "capfit: installing missing packages: ${missing[*]}" >&2
sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then
  command -v sudo >/dev/null 2>&1 || { echo "capfit: need root or sudo to install ${missing[*]}" >&2; exit 1; }
  sudo_cmd=(sudo)
fi
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
