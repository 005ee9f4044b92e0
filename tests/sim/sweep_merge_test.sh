#!/usr/bin/env bash
# `cardan sweep` gives the same bytes with 1 and 2 threads, with the default (balanced: 9 values
# on 2 cores as 3 workers), and as two shards joined by
# `cardan merge`; merge refuses an incomplete set of parts. Usage: sweep_merge_test.sh CARDAN SRC
set -euo pipefail
cardan=$1; src=$2
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
opts=(--set poincare.periods=60 --set poincare.transient=10 -q)
"$cardan" sweep "$src/scenes/kseries.toml" "${opts[@]}" --threads 1 --out "$tmp/t1.csv"
"$cardan" sweep "$src/scenes/kseries.toml" "${opts[@]}" --threads 2 --out "$tmp/t2.csv"
"$cardan" sweep "$src/scenes/kseries.toml" "${opts[@]}" --out "$tmp/t0.csv"
"$cardan" sweep "$src/scenes/kseries.toml" "${opts[@]}" --shard 1/2 --out "$tmp/s1.csv"
"$cardan" sweep "$src/scenes/kseries.toml" "${opts[@]}" --shard 2/2 --out "$tmp/s2.csv"
"$cardan" merge "$tmp/merged.csv" "$tmp/s2.csv" "$tmp/s1.csv"
cmp "$tmp/t1.csv" "$tmp/t2.csv"
cmp "$tmp/t1.csv" "$tmp/t0.csv"
cmp "$tmp/t1.csv" "$tmp/merged.csv"
[ "$(grep -vc '^#' "$tmp/t1.csv")" -eq $((1 + 9 * 50)) ] || { echo "expected a header and 450 points"; exit 1; }
if "$cardan" merge "$tmp/bad.csv" "$tmp/s1.csv" 2> "$tmp/err"; then echo "merge accepted a missing shard"; exit 1; fi
grep -q "values missing" "$tmp/err"
[ ! -e "$tmp/bad.csv" ]
echo "sweep: threads and shards give identical bytes"
