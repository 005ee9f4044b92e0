#!/usr/bin/env bash
# The sweep as three shards run by GNU parallel, joined by `cardan merge`: the bytes of a
# one-machine `cardan sweep`. Skips (77) without parallel. Usage: parallel_test.sh CARDAN SRC
set -euo pipefail
cardan=$(readlink -f "$1"); src=$(readlink -f "$2")
command -v parallel > /dev/null || { echo "SKIP: GNU parallel not found (Debian: apt-get install parallel)"; exit 77; }
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
scene=$src/scenes/kseries.toml
opts=(--set poincare.periods=60 --set poincare.transient=10 -q)
"$cardan" sweep "$scene" "${opts[@]}" --out "$tmp/one.csv"
parallel --will-cite --halt now,fail=1 -j 3 \
  "$cardan" sweep "$scene" "${opts[@]}" --threads 1 --shard {}/3 --out "$tmp/part-{}.csv" ::: 1 2 3
"$cardan" merge "$tmp/merged.csv" "$tmp"/part-{1,2,3}.csv
cmp "$tmp/one.csv" "$tmp/merged.csv"
echo "parallel: 3 shards merged = one-machine sweep ($(wc -l < "$tmp/one.csv") lines)"
