#!/usr/bin/env bash
# Builds corn2010 and tomato2010 to wasm components and plays a 90 s match between them on the
# simulated table, writing the replay and its viewer page under the target directory.
# Usage: scripts/match.sh [SIDE:CENTRE] [SEED]   (default: 4:2, seed 0)
source "$(dirname "$0")/toolchain.sh"

config=${1:-4:2}
seed=${2:-0}
target=$(cargo metadata --format-version 1 --no-deps | sed -n 's/.*"target_directory":"\([^"]*\)".*/\1/p')
wasm="$target/wasm32-wasip2/release"

echo "== building strategies/corn2010 and strategies/tomato2010 for wasm32-wasip2" >&2
cargo build --quiet --release -p corn2010 -p tomato2010 --target wasm32-wasip2
echo "== playing corn2010 (blue) against tomato2010 (yellow) on $config" >&2
cargo run --quiet --release -p profeta-host --bin profeta -- \
    match --blue "$wasm/corn2010.wasm" --yellow "$wasm/tomato2010.wasm" \
    --config "$config" --seed "$seed" \
    --replay "$target/match.json" --html "$target/match.html"
echo "== replay in $target/match.json; open $target/match.html in a browser to watch it" >&2
