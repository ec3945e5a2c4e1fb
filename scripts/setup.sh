#!/usr/bin/env bash
# Installs every Debian package that the build, tests, demo, benchmarks and Python bindings need.
# Idempotent: when everything is already installed it only checks and returns in about a second.
set -euo pipefail

PACKAGES=(
  # toolchain
  build-essential cmake ninja-build pkg-config git
  # the named components and their CMake/pkg-config files
  libopencv-dev libflann-dev liblz4-dev libopenmesh-dev libassimp-dev libceres-dev libosmesa6-dev mesa-common-dev
  libeigen3-dev libcli11-dev nlohmann-json3-dev
  # the studio's HTTP server (apps/ss_studio), and the browser its tests drive (tests/studio)
  libcpp-httplib-dev chromium chromium-driver python3-selenium
  # tests and benchmarks
  libgtest-dev libgmock-dev libbenchmark-dev
  # fuzzing and sanitizers
  clang libclang-rt-14-dev
  # ss_core reads and writes PNG and JPEG through them (and the hostile tests write a CMYK JPEG)
  libpng-dev libjpeg62-turbo-dev zlib1g-dev libdeflate-dev
  # Python bindings and experiments (Debian's /usr/bin/python3)
  python3 python3-dev pybind11-dev python3-numpy python3-pytest python3-matplotlib python3-distributed
  # the Blender add-on and its test (python/blender: Debian's Blender runs on the system Python)
  blender
  # man pages and the Debian packages (cpack -G DEB: dpkg-shlibdeps, and file to find the binaries)
  help2man dpkg-dev file
)

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#PACKAGES[@]} packages present"
  exit 0
fi

echo "setup: installing ${#missing[@]} packages: ${missing[*]}"
SUDO=""
[ "$(id -u)" -ne 0 ] && SUDO="sudo"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -q
$SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
