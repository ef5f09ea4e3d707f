#!/usr/bin/env bash
# Compares the C ABI of a fresh libcagecast.so with the checked-in baseline
# (abi/libcagecast.abi, libabigail XML) using abidiff; run by .ci/run.
#
#   tests/abi_check.sh [LIBRARY]          check (default: target/release/libcagecast.so,
#                                         built by cargo build --release with its type info)
#   tests/abi_check.sh --bless [LIBRARY]  write the baseline from LIBRARY (after a reviewed
#                                         change: an addition in a minor release, or a new
#                                         major version with a new SONAME)
#
# Fails when a function or variable was removed or changed (a struct field inserted, a
# parameter type changed, ...) while the SONAME stayed the same. Added functions pass (a minor
# release may add calls). A changed SONAME passes with a note to bless the new baseline.
# Needs abidw/abidiff (Debian: apt-get install abigail-tools).
set -euo pipefail
cd "$(dirname "$0")/.."
baseline=abi/libcagecast.abi
suppressions=abi/suppressions.abignore
bless=0
if [ "${1:-}" = "--bless" ]; then
  bless=1
  shift
fi
library=${1:-${CARGO_TARGET_DIR:-target}/release/libcagecast.so}
for tool in abidw abidiff; do
  command -v "$tool" >/dev/null || { echo "abi_check: $tool missing (Debian: apt-get install abigail-tools)" >&2; exit 2; }
done
[ -f "$library" ] || { echo "abi_check: no library at $library; run cargo build --release first" >&2; exit 2; }

# Every opaque handle of the header (`typedef struct X X;`, no body) must be suppressed: what
# it holds is Rust's, not ABI, and a forgotten one fails on its first internal change.
handles_regexp=$(sed -n 's/^ *name_regexp = //p' "$suppressions")
for handle in $(sed -nE 's/^typedef struct (cagecast_[a-z_]+) \1;$/\1/p' include/cagecast.h); do
  echo "$handle" | grep -qE "$handles_regexp" || {
    echo "abi_check: the opaque handle $handle is not suppressed in $suppressions" >&2
    exit 2
  }
done

fresh=$(mktemp --suffix=.abi)
trap 'rm -f "$fresh"' EXIT
abidw --no-corpus-path --no-comp-dir-path --suppressions "$suppressions" "$library" > "$fresh"
if ! grep -q "<class-decl name='cagecast_cage_stats'" "$fresh"; then
  echo "abi_check: $library has no type information (the release profile must keep debug = 2 for cagecast)" >&2
  exit 2
fi
if [ "$bless" = 1 ]; then
  cat "$fresh" > "$baseline"
  echo "abi_check: wrote $baseline from $library"
  exit 0
fi

soname_of() { grep -o "soname='[^']*'" "$1" | head -1; }
if [ "$(soname_of "$baseline")" != "$(soname_of "$fresh")" ]; then
  echo "abi_check: SONAME changed ($(soname_of "$baseline") -> $(soname_of "$fresh")): a new major ABI; bless the new baseline with tests/abi_check.sh --bless"
  exit 0
fi

set +e
report=$(abidiff --no-added-syms --suppressions "$suppressions" "$baseline" "$fresh")
status=$?
set -e
# abidiff's exit status: bit 0 error, bit 1 usage error, bit 2 ABI change, bit 3 incompatible.
if (( status & 3 )); then
  echo "$report"
  echo "abi_check: abidiff failed ($status)" >&2
  exit 2
fi
# "Functions changes summary: 0 Removed, 1 Changed (2 filtered out), 0 Added functions", and
# the same for variables and for symbols without debug info: any removal or change fails.
removed_or_changed=$(echo "$report" | grep -E "changes summary:" | grep -oE "[0-9]+ (Removed|Changed)" | grep -v "^0 " || true)
if (( status & 8 )) || [ -n "$removed_or_changed" ]; then
  echo "$report"
  echo "abi_check: FAILED: an incompatible ABI change under the same SONAME $(soname_of "$fresh"). Revert it, or make it compatible (add, do not change), or bump the major version (new SONAME) and bless." >&2
  exit 1
fi
echo "abi_check: the ABI of $library is compatible with $baseline ($(soname_of "$fresh"))"
[ -n "$report" ] && echo "$report"
exit 0
