#!/bin/sh
# Long captures whose segments are long (issue 12): writes three PC2 inputs of
# 100,000 frames × 300 triangles (no hold, a hold of 50,000 frames, a hold of 99,900) into
# DIR (default /tmp/long-segments), then segments each with every deformseg binary given
# (default: this checkout's release build), alternating, under /usr/bin/time.
#   sh scripts/measure_long_segments.sh [DIR] [BINARY...]
set -eu
dir=${1:-/tmp/long-segments}
[ $# -gt 0 ] && shift
root=$(cd "$(dirname "$0")/.." && pwd)
[ $# -eq 0 ] && set -- "$root/target/release/deformseg"
cargo build --release -p deformseg-cli --manifest-path "$root/Cargo.toml" >/dev/null 2>&1
mkdir -p "$dir"
for hold in 0 50000 99900; do
  [ -f "$dir/hold-$hold/creature.pc2" ] && continue
  "$root/target/release/deformseg" demo --frames 100000 --triangles 300 --hold "$hold" \
    --out "$dir/hold-$hold" --out-format pc2 --theta2 0.00004 >/dev/null
done
for round in 1 2; do
  for hold in 0 50000 99900; do
    for binary in "$@"; do
      /usr/bin/time -f "hold $hold, $binary: %e s %M kB" "$binary" segment \
        "$dir/hold-$hold/creature.pc2" --topology "$dir/hold-$hold/topology.obj" \
        --theta1 0.6 --theta2 0.00004 >"$dir/out.txt" 2>"$dir/err.txt" || true
      echo "$(tail -1 "$dir/err.txt") | $(grep '^time' "$dir/out.txt") | $(grep 'segments (' "$dir/out.txt")"
    done
  done
done
