#!/usr/bin/env bash
# Refused up front, end to end: what could not finish stops cardan at load with exit 1 and a
# message naming the file, the key and why, before any output exists. Small limits are set with
# ulimit -v, so nothing here allocates much.
#   limits_test.sh CARDAN SOURCE_DIR
set -uo pipefail
cardan=$1; src=$2
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
cd "$tmp"
fail() { echo "limits_test: FAIL: $*" >&2; exit 1; }
# expect STATUS PATTERN CMD...: runs CMD, checks its exit status and that stderr matches PATTERN.
expect() {
  local want=$1 pattern=$2; shift 2
  "$@" > out.txt 2> err.txt; local rc=$?
  [ "$rc" -eq "$want" ] || fail "exit $rc, not $want: $* : $(cat err.txt)"
  grep -Eq -- "$pattern" err.txt || fail "no /$pattern/ in the message of: $* : $(cat err.txt)"
  echo "  ok  exit $rc  $(grep -E -- "$pattern" err.txt | head -1 | cut -c1-150)"
}
# limited KIB CMD...: CMD with its address space limited to KIB KiB (ulimit -v).
limited() { local kib=$1; shift; ( ulimit -v "$kib"; "$@" ); }

echo "memory: half of the least of free memory, ulimit -v and the cgroup's limit"
# 1e8 samples of the double link are 6.9 GB: more than half of what 4 GB of address space leaves.
expect 1 "simulation.sample_dt: asks for 100000001 samples .* more than half of the [0-9]+ MiB of address space this process has left under its limit of 3907 MiB \(ulimit -v\)" \
  limited 4000000 "$cardan" simulate "$src/scenes/double.toml" -q --set simulation.sample_dt=2e-6 --csv x.csv
[ -e x.csv ] && fail "a refused run wrote its output"
echo "limits_test: ok"
