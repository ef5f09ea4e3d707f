#!/usr/bin/env bash
# Configures, builds and runs the CMake/ctest suite twice:
#   build/       Release
#   build-asan/  Release with CAGECAST_SANITIZE=ON (C/C++ tests and plugins under ASan + UBSan)
# Both trees share one cargo target directory ($CARGO_TARGET_DIR, else ./target), so the
# Rust library is built once. On a fresh Debian machine run as root it first installs what it
# needs: cmake, libopenmesh-dev (OpenMesh harness) and valgrind (plugin leak test).
set -euo pipefail
cd "$(dirname "$0")/.."
root_dir=$PWD

missing=()
command -v cmake >/dev/null || missing+=(cmake)
[ -f /usr/include/OpenMesh/Core/Mesh/PolyMesh_ArrayKernelT.hh ] || missing+=(libopenmesh-dev)
command -v valgrind >/dev/null || missing+=(valgrind)
if [ ${#missing[@]} -gt 0 ]; then
  if [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null; then
    echo "installing ${missing[*]}"
    apt-get update -qq
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${missing[@]}"
  elif [[ " ${missing[*]} " == *" cmake "* ]]; then
    echo "cmake is missing; install it (Debian: apt-get install -y cmake libopenmesh-dev valgrind)" >&2
    exit 1
  else
    echo "warning: ${missing[*]} missing; the tests that need them are skipped" >&2
  fi
fi

jobs=$(nproc 2>/dev/null || echo 2)
cargo_target_dir=${CARGO_TARGET_DIR:-$root_dir/target}

run_tree() {
  local tree=$1
  shift
  echo "== $tree: configure, build, test"
  cmake -S . -B "$tree" -DCMAKE_BUILD_TYPE=Release "-DCAGECAST_CARGO_TARGET_DIR=$cargo_target_dir" "$@"
  cmake --build "$tree" --parallel "$jobs"
  ctest --test-dir "$tree" --output-on-failure --parallel "$jobs"
}

started=$SECONDS
run_tree build
run_tree build-asan -DCAGECAST_SANITIZE=ON
echo "ctest suites passed in $((SECONDS - started)) s"
