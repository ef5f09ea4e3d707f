#!/usr/bin/env bash
# Runs every test of cagecast: the Rust tests (unit, integration, C programs compiled through
# the `cc` crate) and, when tests/run_ctest.sh exists, the CMake/ctest suite (C/C++ harness,
# OpenMesh, plugin, downstream package, sanitizers). Installs missing system packages
# (cmake, libopenmesh-dev, valgrind) with apt-get when run as root on Debian.
set -euo pipefail
cd "$(dirname "$0")/.."

cargo test --release

if [ -x tests/run_ctest.sh ]; then
  tests/run_ctest.sh
fi
