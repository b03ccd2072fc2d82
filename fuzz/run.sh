#!/bin/sh
# Runs every fuzz target for SECONDS (default 600), two at a time, from the seeds in
# fuzz/seeds/ into fuzz/corpus/, with findings in fuzz/artifacts/. Needs cargo-fuzz; on a
# stable toolchain RUSTC_BOOTSTRAP=1 lets it use the sanitizer flags.
set -eu
cd "$(dirname "$0")"
SECONDS_EACH=${1:-600}
export RUSTC_BOOTSTRAP=1
cargo fuzz build -O
mkdir -p logs
for target in obj ply off stl pc2 mdd npy npz hdf5 anime alembic usda gltf; do
    echo "$target"
done | xargs -P 2 -I{} sh -c "mkdir -p corpus/{} && cargo fuzz run -O {} corpus/{} seeds/{} -- -max_total_time=$SECONDS_EACH -rss_limit_mb=2048 -timeout=10 -print_final_stats=1 > logs/{}.log 2>&1 || echo '{} found something: see logs/{}.log'"
grep -H "stat::number_of_executed_units" logs/*.log
