#!/usr/bin/env bash
# The install and the Debian packages, checked from outside the build (tests/install/CMakeLists.txt
# registers one CTest test per mode; the environment names the build and a fresh work folder).
#   prefix      cmake --install into a prefix: the layout; a consumer project (consumer/) built
#               with find_package and again with pkg-config, whose images equal the installed
#               analogy_render's byte for byte; the Python module imported from the prefix.
#   package     cpack -G DEB: contents (dpkg-deb -c), Depends (dpkg-deb -I) covering every shared
#               library each packaged binary needs, and the extracted package run with no build
#               or source tree in sight: apps on their bundled data, the module for /usr/bin/python3.
#   build-tree  analogy_render in the build tree takes a bundled style by name.
# Environment: SS_SOURCE_DIR, SS_BUILD_DIR, SS_WORK_DIR, SS_APPS (names), SS_ANALOGY_RENDER (the
# build's app), SS_PYTHON (empty without the module), SS_CXX, SS_CXX_LAUNCHER, SS_PYTHON_SITE.
set -euo pipefail
mode=$1
src=$SS_SOURCE_DIR build=$SS_BUILD_DIR work=$SS_WORK_DIR
size=120  # px: small, the test compares bytes, not looks
rm -rf "$work"
mkdir -p "$work"
cd "$work"  # never the source tree: installed programs must not find data by the working folder

fail() { echo "FAIL: $*" >&2; exit 1; }
same() { cmp -s "$1" "$2" || fail "$1 and $2 differ"; echo "same bytes: $(basename "$1") $(basename "$2")"; }

# The build's analogy_render on the source's files: the reference every other run must equal.
reference() {  # reference <out> [flags]
  local out=$1; shift
  "$SS_ANALOGY_RENDER" --style "$src/data/styles/pencil_hatching.json" --mesh "$src/data/meshes/bunny.obj" \
    --width $size --height $size --out "$out" "$@"
}

# Every entry of a file list ($1) must be present.
expect_files() {
  local list=$1; shift
  for f in "$@"; do grep -qxF "$f" "$list" || fail "missing: $f"; done
}

case $mode in
build-tree)
  reference ref.png
  env -u SS_DATA_DIR "$SS_ANALOGY_RENDER" --style pencil_hatching --mesh "$src/data/meshes/bunny.obj" \
    --width $size --height $size --out by_name.png
  same ref.png by_name.png
  set +e
  msg=$(env -u SS_DATA_DIR "$SS_ANALOGY_RENDER" --style pencil_hatchin --mesh "$src/data/meshes/bunny.obj" --out x.png 2>&1)
  rc=$?
  set -e
  [ $rc -eq 3 ] || fail "an unknown style name exited $rc, expected 3 (bad input)"
  [[ $msg == *"style 'pencil_hatchin': no such file, and no bundled style of that name"*"pencil_hatching"* ]] \
    || fail "unexpected message: $msg"
  [ ! -e x.png ] || fail "an output was written for an unknown style"
  echo "unknown name refused: $msg"
  ;;

prefix)
  p=$work/prefix
  cmake --install "$build" --prefix "$p" > install.log
  (cd "$p" && find . -type f | sed 's|^\./||' | sort) > files.txt
  for app in $SS_APPS; do expect_files files.txt "bin/$app" "share/man/man1/$app.1.gz"; done
  expect_files files.txt include/ss/core/core.hpp include/ss/core/data_paths.hpp include/ss/synth/synth.hpp \
    include/ss/calib/calibrate.hpp lib/libss_core.a lib/libss_synth.a lib/libss_calib.a \
    lib/cmake/stylespheres/stylespheresConfig.cmake lib/cmake/stylespheres/stylespheresConfigVersion.cmake \
    lib/cmake/stylespheres/stylespheresTargets.cmake lib/cmake/stylespheres/StyleSpheresLibraryDependencies.cmake \
    lib/pkgconfig/stylespheres.pc share/stylespheres/styles/pencil_hatching.json \
    share/stylespheres/styles/pencil_hatching.png share/stylespheres/meshes/bunny.obj share/stylespheres/README.md \
    share/doc/stylespheres/README.md share/doc/stylespheres/copyright
  ! grep -E '^include/.*/src/|_test|internal\.hpp|simd\.hpp' files.txt || fail "a private file was installed"
  echo "installed $(wc -l < files.txt) files"

  # The installed apps, on the installed data.
  d=$p/share/stylespheres
  run=(env -u SS_DATA_DIR -u LD_LIBRARY_PATH "$p/bin/analogy_render" --mesh "$d/meshes/bunny.obj" --width $size --height $size)
  "${run[@]}" --style pencil_hatching --out app_coherent.png
  "${run[@]}" --style pencil_hatching --search full-flann --quiet --out app_full_flann.png
  "${run[@]}" --style "$d/styles/pencil_hatching.png" --out app_calibrated.png
  reference ref.png
  same ref.png app_coherent.png

  # A project outside the tree, through find_package.
  launcher=()
  [ -n "${SS_CXX_LAUNCHER:-}" ] && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER="$SS_CXX_LAUNCHER")
  cmake -S "$src/tests/install/consumer" -B consumer -G Ninja -DCMAKE_BUILD_TYPE=Release \
    -DCMAKE_CXX_COMPILER="$SS_CXX" "${launcher[@]}" -DCMAKE_PREFIX_PATH="$p" > consumer.configure.log \
    || { cat consumer.configure.log; fail "the consumer project does not configure"; }
  cmake --build consumer > consumer.build.log || { cat consumer.build.log; fail "the consumer project does not build"; }
  mkdir -p cmake_out
  env -u SS_DATA_DIR -u LD_LIBRARY_PATH ./consumer/consumer cmake_out $size
  for n in coherent full_flann calibrated; do same app_$n.png cmake_out/$n.png; done

  # The same program through pkg-config.
  export PKG_CONFIG_PATH=$p/lib/pkgconfig
  datadir=$(pkg-config --variable=datadir stylespheres)
  [ "$(cd "$datadir" && pwd -P)" = "$(cd "$d" && pwd -P)" ] || fail "pkg-config's datadir $datadir is not $d"
  # shellcheck disable=SC2046  # the flags are words
  "$SS_CXX" -std=c++20 -O2 -w "$src/tests/install/consumer/main.cpp" -DSTYLESPHERES_DATA="\"$datadir\"" \
    $(pkg-config --cflags --libs stylespheres) -o consumer_pc
  mkdir -p pc_out
  ./consumer_pc pc_out $size
  for n in coherent full_flann calibrated; do same app_$n.png pc_out/$n.png; done

  if [ -n "$SS_PYTHON" ]; then
    PYTHONPATH=$p/$SS_PYTHON_SITE "$SS_PYTHON" -c "
import sys, stylespheres as ss, stylespheres_segments as seg
assert ss.__file__.startswith('$p/'), ss.__file__
assert seg.__file__.startswith('$p/'), seg.__file__
a = ss.Atlas.load('$d/styles/pencil_hatching.json')
assert a.rgb.shape == (256, 256, 3), a.rgb.shape
print('import stylespheres:', ss.__file__)"
  fi
  ;;

package)
  cpack --config "$build/CPackConfig.cmake" -G DEB -B "$work" > cpack.log || { cat cpack.log; fail "cpack"; }
  arch=$(dpkg --print-architecture)
  runtime=$(ls "$work"/stylespheres_*_"$arch".deb) dev=$(ls "$work"/stylespheres-dev_*_"$arch".deb)
  dpkg-deb -I "$runtime"
  dpkg-deb -I "$dev"
  dpkg-deb -c "$runtime" | awk '{print $6}' | sed 's|^\./||' | sort > runtime.txt
  dpkg-deb -c "$dev" | awk '{print $6}' | sed 's|^\./||' | sort > dev.txt
  for app in $SS_APPS; do expect_files runtime.txt "usr/bin/$app" "usr/share/man/man1/$app.1.gz"; done
  expect_files runtime.txt usr/share/stylespheres/styles/pencil_hatching.json usr/share/stylespheres/meshes/bunny.obj \
    usr/share/doc/stylespheres/copyright
  expect_files dev.txt usr/include/ss/synth/synth.hpp usr/lib/libss_synth.a usr/lib/pkgconfig/stylespheres.pc \
    usr/lib/cmake/stylespheres/stylespheresConfig.cmake usr/share/doc/stylespheres-dev/copyright
  ! grep -E '^usr/(include|lib/libss|lib/cmake)' runtime.txt || fail "development files in the runtime package"
  ! grep -E '^usr/bin/' dev.txt || fail "apps in the development package"
  [[ $(dpkg-deb -f "$dev" Depends) == *"stylespheres (= $(dpkg-deb -f "$runtime" Version))"* ]] \
    || fail "stylespheres-dev does not depend on this stylespheres"

  # Depends: the package that owns each shared library a packaged binary needs (ldd's resolution).
  depends=$(dpkg-deb -f "$runtime" Depends)
  names=" $(echo "$depends" | tr ',|' '\n\n' | sed 's/(.*)//; s/ //g' | tr '\n' ' ') "
  root=$work/root
  dpkg-deb -x "$runtime" "$root"
  # Each binary's NEEDED entries, resolved by ldd, then one dpkg-query for all the files.
  : > needed.txt
  while IFS= read -r elf; do
    resolved=$(env -u LD_LIBRARY_PATH ldd "$elf")
    while IFS= read -r lib; do
      path=$(awk -v l="$lib" '$1 == l && $3 ~ /^\// {print $3}' <<< "$resolved")
      [ -n "$path" ] || fail "${elf#$root/}: $lib does not resolve"
      echo "${elf#$root/} $lib $(readlink -f "$path")" >> needed.txt
    done < <(readelf -d "$elf" | sed -n 's/.*(NEEDED).*\[\(.*\)\]/\1/p' | grep -v '^ld-linux')
  done < <(find "$root" -type f \( -perm -u+x -o -name '*.so' \) -exec sh -c 'head -c 4 "$1" | grep -q ELF' _ {} \; -print)
  # dpkg's database names some files under /lib, /usr/lib being the same folder (merged /usr).
  awk '{print $3; sub("^/usr", "", $3); print $3}' needed.txt | sort -u | xargs dpkg-query -S 2>/dev/null \
    | sed 's/^\([^:,]*\)[^ ]* \(.*\)$/\2 \1/' > owners.txt || true
  checked=0
  while read -r elf lib path; do
    owner=$(awk -v p="$path" -v q="${path#/usr}" '$1 == p || $1 == q {print $2; exit}' owners.txt)
    [ -n "$owner" ] || fail "$elf needs $lib ($path), which is in no Debian package"
    [[ $names == *" $owner "* ]] || fail "$elf needs $lib ($path, package $owner), not in Depends"
    checked=$((checked + 1))
  done < needed.txt
  echo "Depends covers the $checked shared libraries the packaged binaries need"

  # The extracted package alone: apps find their data beside them, the module imports.
  for app in $SS_APPS; do env -u LD_LIBRARY_PATH "$root/usr/bin/$app" --help > /dev/null; done
  env -u SS_DATA_DIR -u LD_LIBRARY_PATH "$root/usr/bin/analogy_render" --style pencil_hatching \
    --mesh "$root/usr/share/stylespheres/meshes/bunny.obj" --width $size --height $size --out packaged.png
  reference ref.png
  same ref.png packaged.png
  if [ -n "$SS_PYTHON" ]; then
    [[ $depends == *python3-numpy* ]] || fail "the Python module's numpy is not in Depends"
    env -u PYTHONPATH -u LD_LIBRARY_PATH PYTHONPATH="$root/usr/lib/python3/dist-packages" /usr/bin/python3 -c "
import stylespheres as ss, stylespheres_segments as seg
assert ss.__file__.startswith('$root/'), ss.__file__
assert seg.__file__.startswith('$root/'), seg.__file__
print('import stylespheres:', ss.__file__, len(ss.Atlas.load('$root/usr/share/stylespheres/styles/pencil_hatching.json').rgb))"
  fi
  ;;
*)
  fail "unknown mode $mode"
  ;;
esac
echo "install_test $mode: ok"
