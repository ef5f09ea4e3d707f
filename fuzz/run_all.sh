#!/usr/bin/env bash
# Runs every fuzz target for SECONDS (default 30) under AddressSanitizer on nightly, after
# replaying its seed corpus (fuzz/corpus/<target>, the sample data and the regression
# inputs). New inputs go to a scratch corpus, so the checked-in one stays small; a crash
# leaves its input in fuzz/artifacts/<target>/ and fails the script.
# Longer runs: fuzz/run_all.sh 3600, or one target: cargo +nightly fuzz run mvc_weights -- -max_total_time=3600
set -euo pipefail
cd "$(dirname "$0")"
seconds="${1:-30}"
command -v cargo-fuzz >/dev/null || cargo install cargo-fuzz --locked
rustup toolchain list | grep -q nightly || rustup toolchain install nightly --profile minimal
targets=(obj_reader skeleton_json mesh_cage mvc_weights c_abi)
cargo +nightly fuzz build -O
for target in "${targets[@]}"; do
    scratch="$(mktemp -d)"
    rm -rf "artifacts/$target"
    echo "== $target: replay corpus/$target"
    cargo +nightly fuzz run -O "$target" "corpus/$target" -- -runs=0
    echo "== $target: fuzz ${seconds}s"
    cargo +nightly fuzz run -O "$target" "$scratch" "corpus/$target" -- \
        -max_total_time="$seconds" -max_len=4096 -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 2>&1 |
        grep -E "^(#[0-9]+.*DONE|stat::|INFO: Running|==[0-9]+==ERROR|SUMMARY)" || true
    rm -rf "$scratch"
    if [ -n "$(find "artifacts/$target" -type f 2>/dev/null)" ]; then
        echo "$target: failing input kept in fuzz/artifacts/$target" >&2
        exit 1
    fi
done
