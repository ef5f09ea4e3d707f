#!/usr/bin/env bash
# Tests of the Python package: a fresh virtual environment, the README's install command
# (`pip install ./python`), then tests/python/test_cagecast.py with unittest.
set -euo pipefail
cd "$(dirname "$0")/../.."
root_dir=$PWD
export CARGO_TARGET_DIR=${CARGO_TARGET_DIR:-$root_dir/target}
venv=$(mktemp -d)
trap 'rm -rf "$venv"' EXIT
python3 -m venv "$venv"
"$venv/bin/pip" install -q --disable-pip-version-check ./python
cargo build --release --bin cagecast
cd "$venv"  # import the installed package, not the source tree
CAGECAST_CLI="$CARGO_TARGET_DIR/release/cagecast" CAGECAST_DATA="$root_dir/data/makehuman" \
  "$venv/bin/python" "$root_dir/tests/python/test_cagecast.py" -v
