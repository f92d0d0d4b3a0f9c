#!/usr/bin/env bash
# Builds the paper's Figure 6 strategy (figure6) to a wasm component and runs it in the host
# on a bundled scenario, printing each action and the plans the engine selects.
# Usage: scripts/demo.sh [SCENARIO.json]   (default: c0 the only white ear near the start)
source "$(dirname "$0")/toolchain.sh"

scenario=${1:-strategies/figure6/scenarios/c0-only-white.json}
target=$(cargo metadata --format-version 1 --no-deps | sed -n 's/.*"target_directory":"\([^"]*\)".*/\1/p')

echo "== building strategies/figure6 for wasm32-wasip2" >&2
cargo build --quiet --release -p figure6 --target wasm32-wasip2
echo "== building the host and running $scenario" >&2
cargo run --quiet -p profeta-host --bin profeta -- \
    run "$target/wasm32-wasip2/release/figure6.wasm" --scenario "$scenario" --trace
