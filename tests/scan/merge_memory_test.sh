#!/usr/bin/env bash
# `cardan merge` streams: its peak memory does not grow with the cells. Real scans by
# `cardan scan` (scenes/single.toml's link, one drive period a cell): 4 shards of 32 x 32 cells
# and 4 shards of 256 x 256 (64 times the cells), each set merged to CSV and to .npz, the peak RSS
# of each merge taken by getrusage (RUSAGE_CHILDREN, in a python process of its own; the least of
# three runs). The large merges may use at most a quarter of their output's size more than the
# small ones: a merge that held the rows needs several times its output (the merge before
# streaming took 7 times).
# Usage: merge_memory_test.sh CARDAN SOURCE_DIR
set -uo pipefail
cardan=$1; src=$2
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
cd "$tmp"
fail() { echo "merge_memory_test: FAIL: $*" >&2; exit 1; }
# peak_kib CMD...: runs CMD, prints its peak resident set in KiB.
peak_kib() {
  /usr/bin/python3 -c '
import resource, subprocess, sys
if subprocess.run(sys.argv[1:]).returncode: sys.exit(1)
print(resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss)' "$@"
}
for n in 32 256; do
  for i in 1 2 3 4; do
    "$cardan" scan "$src/scenes/single.toml" -q --set integrator.rtol=1e-6 --set integrator.atol=1e-6 \
      --set "scan={periods=1, x={key=\"model.link[0].stiffness\", from=33.0, to=37.5, count=$n}, y={key=\"initial.phi[0]\", from=-0.3, to=0.3, count=$n}}" \
      --shard $i/4 --out s$n-$i.csv || fail "scan of $n x $n, shard $i/4"
  done
done
# least_kib CMD...: the least of three peaks. A merge's peak varies by some hundreds of KiB from
# run to run (230 to 320 KiB between the two sizes usually, 900 KiB once on a loaded machine);
# what the merge itself holds is in every run.
least_kib() {
  local least="" k
  for _ in 1 2 3; do
    k=$(peak_kib "$@") || return 1
    if [ -z "$least" ] || [ "$k" -lt "$least" ]; then least=$k; fi
  done
  echo "$least"
}
for ext in csv npz; do
  small=$(least_kib "$cardan" merge m32.$ext s32-*.csv) || fail "merge of the 32 x 32 shards to $ext"
  large=$(least_kib "$cardan" merge m256.$ext s256-*.csv) || fail "merge of the 256 x 256 shards to $ext"
  size=$(( $(stat -c %s m256.$ext) / 1024 ))
  echo "  merge to $ext: peak RSS $small KiB for 1024 cells, $large KiB for 65536 cells ($size KiB written)"
  [ $((large - small)) -le $((size / 4)) ] || fail "merging 64 times the cells took $((large - small)) KiB more, for an output of $size KiB"
done
[ "$(grep -vc '^#' m256.csv)" -eq 65537 ] || fail "the large merge does not hold a header and 65536 cells"
echo "merge_memory_test: ok"
