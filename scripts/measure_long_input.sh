#!/bin/sh
# The long-input measurement of BENCHMARKS.md: a PC2 point cache of 5,000 frames of a
# 100,000-vertex creature (6.1 GB of float32 positions), segmented under /usr/bin/time -v,
# RUNS times (default 3). Needs ~6.2 GB of disk in DIR (default /tmp/deformseg-long).
set -eu
DIR=${1:-/tmp/deformseg-long}
RUNS=${2:-3}
cargo build --release -p deformseg-cli
BIN=target/release/deformseg
if [ ! -f "$DIR/creature.pc2" ]; then
    rm -rf "$DIR"
    # The creature has 101,592 vertices and 196,866 triangles; the demo also segments it (lazily)
    # after writing.
    "$BIN" demo --frames 5000 --triangles 196866 --out "$DIR" --out-format pc2 > /dev/null
fi
ls -l "$DIR/creature.pc2"
for run in $(seq "$RUNS"); do
    /usr/bin/time -v "$BIN" segment "$DIR/creature.pc2" --topology "$DIR/topology.obj" \
        --theta1 0.6 --theta2 0.001 --json 2> "$DIR/time-$run.txt" > "$DIR/result-$run.json"
    grep -E "Elapsed|Maximum resident" "$DIR/time-$run.txt"
done
