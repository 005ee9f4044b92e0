#!/usr/bin/env bash
# `cardan scan --npz` end to end, on scenes/single.toml's link scanned over 16 x 12 cells of one
# drive period each (cheap: the archive's format is under test, not the indicator):
#   - numpy.load reads the archive: the fields, the cell order, and every number equal bit for
#     bit to the CSV of the same scan as numpy's own CSV reader parses it;
#   - 3 shards as .npz merge to the bytes of the whole archive, CSV shards to the same archive,
#     .npz shards to the bytes of the whole CSV; np.savez of a shard's arrays merges too;
#   - `cardan info` prints an archive's record, the one numpy reads from it;
#   - merge refuses a cut archive, a compressed one (np.savez_compressed), a shard of another scan;
#   - a scanmap drawn `from` the archive has the pixels of one drawn from the CSV;
#   - --npz with an --out name not ending in .npz is a usage error.
# Usage: scan_npz_test.sh CARDAN SOURCE_DIR
set -uo pipefail
cardan=$1; src=$2
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
cd "$tmp"
fail() { echo "scan_npz_test: FAIL: $*" >&2; exit 1; }
expect() {
  local want=$1 pattern=$2; shift 2
  "$@" > out.txt 2> err.txt; local rc=$?
  [ "$rc" -eq "$want" ] || fail "exit $rc, not $want: $* : $(cat err.txt)"
  grep -Eq -- "$pattern" err.txt || fail "no /$pattern/ in the message of: $* : $(cat err.txt)"
  echo "  ok  exit $rc  $(grep -E -- "$pattern" err.txt | head -1 | cut -c1-160)"
}
py=/usr/bin/python3
# The scene with a [scan] and a scanmap of it, drawn from a file.
{ cat "$src/scenes/single.toml"; cat <<'EOF'

[scan]
periods = 1
x = {key = "model.link[0].stiffness", from = 33.0, to = 37.5, count = 16}
y = {key = "initial.phi[0]", from = -0.3, to = 0.3, count = 12}

[[output]]
name = "scanmap"
kind = "scanmap"
from = "whole.csv"
width = 480
height = 360
dpi = 100
EOF
} > scene.toml
q=(-q --set integrator.rtol=1e-6 --set integrator.atol=1e-6)

echo "archives numpy reads:"
"$cardan" scan scene.toml "${q[@]}" --out whole.csv || fail "scan to CSV"
"$cardan" scan scene.toml "${q[@]}" --npz --out whole.npz || fail "scan --npz"
for i in 1 2 3; do
  "$cardan" scan scene.toml "${q[@]}" --shard $i/3 --npz --out s$i.npz || fail "scan --shard $i/3 --npz"
  "$cardan" scan scene.toml "${q[@]}" --shard $i/3 --out s$i.csv || fail "scan --shard $i/3"
done
$py - <<'EOF' || fail "numpy does not read the archive as the CSV"
import numpy as np
z = np.load("whole.npz")
assert sorted(z.files) == ["cells", "provenance"], z.files
c = z["cells"]
assert c.dtype.names == ("ix", "iy", "x", "y", "indicator", "chaotic", "time", "evaluations"), c.dtype
assert c.shape == (192,), c.shape
d = np.genfromtxt("whole.csv", delimiter=",", names=True, comments="#", dtype=None, encoding="utf-8")
assert d.shape == (192,)
for f in ("x", "y", "indicator", "time"):
    a, b = c[f].astype(np.float64).view(np.uint64), d[f].astype(np.float64).view(np.uint64)
    assert (a == b).all(), (f, np.flatnonzero(a != b)[:5])
for f in ("ix", "iy", "evaluations"):
    assert (c[f] == d[f]).all(), f
assert (c["chaotic"] == (d["verdict"] == "chaotic")).all()
assert (c["iy"] * 16 + c["ix"] == np.arange(192)).all(), "not in cell order"
grid = c["indicator"].reshape(12, 16)
assert grid[3, 5] == c["indicator"][3 * 16 + 5]
record = z["provenance"].item().decode()
csv_record = [l[2:] for l in open("whole.csv").read().splitlines() if l.startswith("# ")]
assert record.splitlines() == csv_record, "the archive's record is not the CSV's"
print("  ok  np.load: 192 cells in cell order, x y indicator time bit for bit the CSV's, the CSV's record")
EOF

echo "merges:"
"$cardan" merge m.npz s2.npz s3.npz s1.npz || fail "merge of .npz shards"
cmp m.npz whole.npz || fail "the merged archive differs from the whole scan's"
"$cardan" merge m2.npz s1.csv s2.csv s3.csv || fail "merge of CSV shards to .npz"
cmp m2.npz whole.npz || fail "CSV shards merged to .npz differ from the whole archive"
"$cardan" merge m.csv s1.npz s2.npz s3.npz || fail "merge of .npz shards to CSV"
cmp m.csv whole.csv || fail ".npz shards merged to CSV differ from the whole CSV"
$py -c "
import numpy as np
z = np.load('s2.npz'); np.savez('resaved.npz', cells=z['cells'], provenance=z['provenance'])
np.savez_compressed('compressed.npz', cells=z['cells'], provenance=z['provenance'])" || fail "numpy re-saving a shard"
"$cardan" merge m3.npz s1.npz resaved.npz s3.npz || fail "merge with a shard np.savez wrote"
cmp m3.npz whole.npz || fail "a shard re-saved by numpy merges to other bytes"
echo "  ok  .npz shards, CSV shards and a shard numpy re-saved: the whole scan's bytes, as .npz and as CSV"
"$cardan" info s2.npz > info.txt || fail "cardan info of an archive"
grep -q "^  shard: 2/3$" info.txt && grep -q "^  scan.fingerprint: [0-9a-f]\{64\}$" info.txt || fail "info: $(cat info.txt)"
echo "  ok  cardan info: $(grep -c . info.txt) lines, shard 2/3 and the scan's fingerprint"

echo "merge refuses:"
head -c -40 s2.npz > cut.npz
expect 1 "merge: cut.npz: not a whole .npz: no end record of a zip directory \(a cut file\)" "$cardan" merge x.npz s1.npz cut.npz s3.npz
expect 1 "merge: compressed.npz: member .* is compressed \(as np.savez_compressed writes\)" "$cardan" merge x.npz s1.npz compressed.npz s3.npz
"$cardan" scan scene.toml "${q[@]}" --set scan.periods=2 --shard 2/3 --npz --out other.npz || fail "scan of another scan"
expect 1 "merge: other.npz: comes from another run than s1.npz: its .fingerprint." "$cardan" merge x.npz s1.npz other.npz s3.npz
expect 1 "merge: cells missing from the parts: 1 4 7 .* \(run shard 2/3\)" "$cardan" merge x.csv s1.npz s3.npz
[ -e x.npz ] || [ -e x.csv ] && fail "a refused merge wrote its output"
ls | grep -q 'tmp-' && fail "a refused merge left a temporary: $(ls)"
expect 2 "cardan: scan: --npz writes a NumPy archive: name it --out y.npz" "$cardan" scan scene.toml "${q[@]}" --npz --out y.csv

echo "scanmaps:"
"$cardan" figure scene.toml "${q[@]}" --out from_csv || fail "scanmap from the CSV"
"$cardan" figure scene.toml "${q[@]}" --set 'output[0].from="whole.npz"' --out from_npz || fail "scanmap from the archive"
a=$("$cardan" hash from_csv/single/scanmap.png | awk '{print $1}')
b=$("$cardan" hash from_npz/single/scanmap.png | awk '{print $1}')
[ -n "$a" ] && [ "$a" = "$b" ] || fail "the scanmaps from the CSV and from the archive differ: $a / $b"
echo "  ok  from the CSV and from the archive: the same pixels ($a)"
echo "scan_npz_test: ok"
