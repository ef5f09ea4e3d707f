#!/usr/bin/env bash
# Runs every test of cagecast: the Rust tests (unit, integration, C programs compiled through
# the `cc` crate), the CMake/ctest suite (C/C++ harness, OpenMesh, plugin, downstream package,
# sanitizers), the Python package in a fresh virtual environment and the Blender add-on in
# headless Blender. Installs missing system packages (cmake, libopenmesh-dev, valgrind,
# blender, python3-numpy, python3-cffi) with apt-get when run as root on Debian.
set -euo pipefail
cd "$(dirname "$0")/.."

cargo test --release

tests/run_ctest.sh
tests/python/run.sh
tests/blender/run.sh
