#!/usr/bin/env bash
# Builds (scripts/build.sh) and makes the Debian packages with CPack in out/packages/:
# stylespheres (apps, Python module, bundled data) and stylespheres-dev (headers, static libraries,
# CMake and pkg-config files). Install with: sudo apt-get install ./out/packages/stylespheres_*.deb
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
BUILD_DIR=${BUILD_DIR:-build}
mkdir -p out/packages
cpack --config "$BUILD_DIR/CPackConfig.cmake" -G DEB -B "$(pwd)/out/packages" > out/packages/cpack.log \
  || { cat out/packages/cpack.log; exit 1; }
rm -rf out/packages/_CPack_Packages
for deb in out/packages/*.deb; do
  echo "package: $(pwd)/$deb"
  dpkg-deb -f "$deb" Package Version Depends | sed 's/^/  /'
done
