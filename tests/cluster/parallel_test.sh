#!/usr/bin/env bash
# A sweep and a scan, each as three shards run by GNU parallel and joined by `cardan merge`: the
# bytes of a one-machine `cardan sweep` and `cardan scan`; and attractors as three shards joined
# by `cardan attractors --merge`: the bytes of one run. Skips (77) without parallel. Usage: parallel_test.sh CARDAN SRC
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

scan_scene=$src/scenes/kseries_scan.toml
scan_opts=(--set scan.periods=20 --set 'scan.x={key="model.link[*].stiffness", values=[33.0, 35.005, 37.5]}'
           --set 'scan.y={key="initial.phi[1]", values=[0.001, 0.1, 0.2, 0.3]}' -q)
"$cardan" scan "$scan_scene" "${scan_opts[@]}" --out "$tmp/one_scan.csv"
# -q: parallel quotes each argument (the axes' TOML has spaces and quotes of its own).
parallel --will-cite -q --halt now,fail=1 -j 3 \
  "$cardan" scan "$scan_scene" "${scan_opts[@]}" --threads 1 --shard {}/3 --out "$tmp/scan-{}.csv" ::: 1 2 3
"$cardan" merge "$tmp/merged_scan.csv" "$tmp"/scan-{1,2,3}.csv
cmp "$tmp/one_scan.csv" "$tmp/merged_scan.csv"
echo "parallel: 3 scan shards merged = one-machine scan ($(grep -vc '^#' "$tmp/one_scan.csv") lines)"

basin_scene=$src/scenes/basins.toml
basin_opts=(--set scan.x.count=8 --set scan.y.count=8 -q)
"$cardan" attractors "$basin_scene" "${basin_opts[@]}" --json "$tmp/one_attractors.json"
parallel --will-cite -q --halt now,fail=1 -j 3 \
  "$cardan" attractors "$basin_scene" "${basin_opts[@]}" --threads 1 --shard {}/3 --json "$tmp/attractors-{}.json" ::: 1 2 3
"$cardan" attractors "$basin_scene" "${basin_opts[@]}" --merge "$tmp"/attractors-{1,2,3}.json --json "$tmp/merged_attractors.json"
cmp "$tmp/one_attractors.json" "$tmp/merged_attractors.json"
echo "parallel: 3 attractors shards merged = one-machine attractors"
