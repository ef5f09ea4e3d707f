#!/usr/bin/env bash
# Headless Blender tests of the add-on: builds the add-on zip from the release library and
# runs tests/blender/test_addon.py inside `blender -b`. Installs Debian's blender (and the
# numpy and cffi it needs) with apt-get when missing and run as root.
set -euo pipefail
cd "$(dirname "$0")/../.."
root_dir=$PWD
target_dir=${CARGO_TARGET_DIR:-$root_dir/target}

if ! command -v blender >/dev/null || ! python3 -c 'import sys; sys.path.insert(0, "/usr/lib/python3/dist-packages"); import numpy, cffi' 2>/dev/null; then
  if [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null; then
    apt-get update -qq
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends blender python3-numpy python3-cffi >/dev/null
  else
    echo "blender, python3-numpy or python3-cffi missing; install them (Debian: apt-get install blender python3-numpy python3-cffi)" >&2
    exit 1
  fi
fi

cargo build --release --lib --bin cagecast
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
python3 plugins/blender/build_addon.py --library "$target_dir/release/libcagecast.so" -o "$work/cagecast_blender.zip"
BLENDER_USER_SCRIPTS="$work/scripts" CAGECAST_ADDON_ZIP="$work/cagecast_blender.zip" \
  CAGECAST_CLI="$target_dir/release/cagecast" CAGECAST_DATA="$root_dir/data/makehuman" \
  CAGECAST_WORK="$work/run" \
  blender -b --factory-startup --python-exit-code 1 --python tests/blender/test_addon.py 2>&1 \
  | grep -v -E '^(Read prefs|Blender quit|Warning: Ignoring)'
