#!/usr/bin/env bash
# `cardan scan` end to end, on scenes/kseries_scan.toml cut to 4 x 3 cells of 60 periods:
#   - the same bytes with 1 and 2 threads, the default, and as 3 shards joined by `cardan merge`,
#     with the cells in lanes of 1, 2 and 4 (CARDAN_LANES; 4 where the CPU has AVX2);
#   - merge refuses a missing shard, a truncated row and a shard of another scene, writing nothing;
#   - a cell in numerical trouble stops the scan, naming the cell, and leaves no file;
#   - a scanmap computed by `cardan figure` and one drawn from the scan file have the same pixels,
#     and in the PNG (decoded here) a cell known to be regular is blue and one known to be chaotic
#     is red; "known" from two trajectories 1e-9 rad apart, integrated by `cardan simulate`;
#   - a scanmap refuses a scan file of another scan, naming what differs;
#   - a sheet's {verdict} labels agree with `cardan scan` on the same points.
# Usage: scan_cli_test.sh CARDAN SOURCE_DIR
set -uo pipefail
cardan=$1; src=$2
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
cd "$tmp"
fail() { echo "scan_cli_test: FAIL: $*" >&2; exit 1; }
# expect STATUS PATTERN CMD...: runs CMD, checks its exit status and that stderr matches PATTERN.
expect() {
  local want=$1 pattern=$2; shift 2
  "$@" > out.txt 2> err.txt; local rc=$?
  [ "$rc" -eq "$want" ] || fail "exit $rc, not $want: $* : $(cat err.txt)"
  grep -Eq -- "$pattern" err.txt || fail "no /$pattern/ in the message of: $* : $(cat err.txt)"
  echo "  ok  exit $rc  $(grep -E -- "$pattern" err.txt | head -1 | cut -c1-160)"
}
scene=$src/scenes/kseries_scan.toml
small=(--set 'scan.x={key="model.link[*].stiffness", values=[33.0, 34.5, 36.0, 37.5]}'
       --set 'scan.y={key="initial.phi[1]", values=[0.001, 0.1, 0.3]}' --set scan.periods=60 -q)

echo "threads and shards:"
"$cardan" scan "$scene" "${small[@]}" --threads 1 --out t1.csv || fail "scan --threads 1"
"$cardan" scan "$scene" "${small[@]}" --threads 2 --out t2.csv || fail "scan --threads 2"
"$cardan" scan "$scene" "${small[@]}" --out t0.csv || fail "scan"
for i in 1 2 3; do "$cardan" scan "$scene" "${small[@]}" --shard $i/3 --out s$i.csv || fail "scan --shard $i/3"; done
"$cardan" merge merged.csv s3.csv s1.csv s2.csv || fail "merge of the three shards"
cmp t1.csv t2.csv || fail "1 and 2 threads differ"
cmp t1.csv t0.csv || fail "1 thread and the default differ"
cmp t1.csv merged.csv || fail "the merged shards differ from the whole scan"
for w in 1 2 4; do
  if [ $w = 4 ] && ! grep -qw avx2 /proc/cpuinfo; then echo "  skip  4 lanes: this CPU has no AVX2"; continue; fi
  CARDAN_LANES=$w "$cardan" scan "$scene" "${small[@]}" --threads 2 --out w$w.csv || fail "scan in $w lanes"
  cmp t1.csv w$w.csv || fail "$w lanes differ from the default"
  CARDAN_LANES=$w "$cardan" scan "$scene" "${small[@]}" --threads 1 --shard 2/3 --out w${w}s2.csv || fail "shard 2/3 in $w lanes"
  cmp s2.csv w${w}s2.csv || fail "shard 2/3 in $w lanes differs"
done
[ "$(grep -vc '^#' t1.csv)" -eq 13 ] || fail "expected a header and 12 cells: $(cat t1.csv)"
[ "$(grep -vc '^#' s2.csv)" -eq 5 ] || fail "shard 2/3 should hold the cells 1 4 7 10"
echo "  ok  1 thread, 2 threads, the default, 3 merged shards, 1, 2 and 4 lanes: the same bytes, 12 cells"

echo "merge refuses what does not belong:"
expect 1 "merge: cells missing from the parts: 1 4 7 10 \(run shard 2/3\)" "$cardan" merge m.csv s1.csv s3.csv
head -c -30 s2.csv > cut.csv
expect 1 "merge: cut.csv:[0-9]+: the row has [0-9]+ fields, the header 8 \(a truncated or damaged file\)" \
  "$cardan" merge m.csv s1.csv cut.csv s3.csv
"$cardan" scan "$scene" "${small[@]}" --set scan.periods=61 --shard 2/3 --out other.csv || fail "scan of another scene"
expect 1 "merge: other.csv: comes from another run than s1.csv: its .fingerprint." "$cardan" merge m.csv s1.csv other.csv s3.csv
[ -e m.csv ] && fail "a refused merge wrote its output"
ls | grep -q 'tmp-' && fail "a refused merge left a temporary: $(ls)"
expect 2 "cardan: scan: --shard 13/16: the scan has only 12 cells" "$cardan" scan "$scene" "${small[@]}" --shard 13/16

echo "numerical trouble stops the scan:"
expect 1 "scan: cell 0 \(ix 0, iy 0: model.link\[\*\].stiffness = 35.005, initial.dphi\[1\] = 1\): numerical trouble at t = [0-9.e-]+ s, link 2: singular mass matrix" \
  "$cardan" scan "$src/scenes/hard/zero_inertia_link2.toml" -q --out trouble.csv \
  --set 'scan={periods=2, x={key="model.link[*].stiffness", values=[35.005, 36.0]}, y={key="initial.dphi[1]", values=[1.0]}}'
[ -e trouble.csv ] && fail "a scan that stopped wrote its file"
ls | grep -q 'tmp-' && fail "a scan that stopped left a temporary: $(ls)"

echo "scanmaps:"
# The scene's scanmap draws out/kseries_scan/scan.csv; a copy without `from` computes the scan.
sed '/^from = /d' "$scene" > computed.toml
fig=(--set 'output[0].width=480' --set 'output[0].height=360' --set 'output[0].dpi=100')
"$cardan" figure computed.toml "${small[@]}" "${fig[@]}" --out computed || fail "figure computing its scan"
mkdir -p out/kseries_scan && cp t1.csv out/kseries_scan/scan.csv
"$cardan" figure "$scene" "${small[@]}" "${fig[@]}" --out from_file || fail "figure from the scan file"
a=$("$cardan" hash computed/kseries_scan/scanmap.png | awk '{print $1}')
b=$("$cardan" hash from_file/kseries_scan/scanmap.png | awk '{print $1}')
[ -n "$a" ] && [ "$a" = "$b" ] || fail "the computed scanmap and the one from the file differ: $a / $b"
echo "  ok  computed and from the scan file: the same pixels ($a)"

# Which cells are chaotic, by two starts 1e-9 rad apart integrated for the scan's 60 periods
# (753.98 s): their phi_2 end apart by far more than 1e-9 on a chaotic orbit.
apart() {
  "$cardan" simulate "$scene" -q --set model.link[*].stiffness=34.5 --set simulation.t_end=753.98223686155 \
    --set simulation.sample_dt=753.98223686155 --set "initial.phi=[0.0, $1]" --csv a.csv || fail "simulate"
  "$cardan" simulate "$scene" -q --set model.link[*].stiffness=34.5 --set simulation.t_end=753.98223686155 \
    --set simulation.sample_dt=753.98223686155 --set "initial.phi=[0.0, $2]" --csv b.csv || fail "simulate"
  paste -d, <(grep -v '^#' a.csv | tail -1) <(grep -v '^#' b.csv | tail -1) | awk -F, '{d = $4 - $(4 + NF / 2); print (d < 0 ? -d : d)}'
}
small_apart=$(apart 0.001 0.001000001); large_apart=$(apart 0.3 0.300000001)
awk -v s="$small_apart" -v l="$large_apart" 'BEGIN { exit !(s < 1e-6 && l > 1e-4) }' ||
  fail "expected phi_2(0) = 0.001 regular and 0.3 chaotic at k = 34.5: they end $small_apart and $large_apart apart"
echo "  ok  at k = 34.5, starts 1e-9 apart end $small_apart apart from phi_2(0) = 0.001, $large_apart from 0.3"
grep -q '^1,0,34.5,0.001,[^,]*,regular,' t1.csv || fail "cell (34.5, 0.001) is not regular in the scan: $(grep '^1,0,' t1.csv)"
grep -q '^1,2,34.5,0.29999999999999999,[^,]*,chaotic,' t1.csv || fail "cell (34.5, 0.3) is not chaotic in the scan: $(grep '^1,2,' t1.csv)"
/usr/bin/python3 - computed/kseries_scan/scanmap.png <<'EOF' || fail "the scanmap's pixels"
import sys
from PIL import Image
im = Image.open(sys.argv[1]).convert("RGB")
w, h = im.size
px = im.load()
coloured = lambda p: abs(p[0] - p[2]) > 40
# The heat map is the widest run of coloured pixels on the middle row (the colour bar is narrow).
y = h // 2
runs, x = [], 0
while x < w:
    if coloured(px[x, y]):
        x0 = x
        while x < w and coloured(px[x, y]): x += 1
        runs.append((x - x0, x0, x))
    x += 1
_, x0, x1 = max(runs)
col = (x0 + x1) // 2
rows = [yy for yy in range(h) if coloured(px[col, yy])]
y0, y1 = rows[0], rows[-1] + 1
# Cells: k edges 32.25 .. 38.25 (4 cells of 1.5), phi_2(0) edges -0.0485, 0.0505, 0.2, 0.4 rad.
def at(k, phi):
    fx = (k - 32.25) / 6.0
    fy = (phi + 0.0485) / 0.4485
    return px[int(x0 + fx * (x1 - x0)), int(y1 - fy * (y1 - y0))]
regular, chaotic = at(34.5, 0.001), at(34.5, 0.3)
assert regular[2] > regular[0] + 40, ("the regular cell is not blue", regular)
assert chaotic[0] > chaotic[2] + 40, ("the chaotic cell is not red", chaotic)
print("  ok  in the PNG the regular cell is", regular, "and the chaotic one", chaotic)
EOF

cp s1.csv out/kseries_scan/scan.csv
expect 1 "is shard 1/3 of a run, not the whole file" "$cardan" figure "$scene" "${small[@]}" "${fig[@]}" --out refused
"$cardan" scan "$scene" "${small[@]}" --set scan.periods=61 --out out/kseries_scan/scan.csv || fail "scan of 61 periods"
expect 1 "scan.csv: the scan in it is not this scene's \[scan\]: its scan.fingerprint is [0-9a-f]+, the scene's [0-9a-f]+; the file -> the scene:" \
  "$cardan" figure "$scene" "${small[@]}" "${fig[@]}" --out refused
grep -q "scan.periods = 61 -> 60" err.txt || fail "the refusal does not name scan.periods: $(cat err.txt)"
[ -e refused/kseries_scan/scanmap.png ] && fail "a refused scanmap was written"

echo "sheet labels:"
# The k-series sheet at two k, its labels with the verdict of each panel's run (MEGNO over 60
# periods from the scene's start), as PDF text; and the same points through `cardan scan`.
"$cardan" figure "$src/scenes/kseries.toml" -q --set poincare.periods=30 --set poincare.transient=5 \
  --set 'sweep.values=[33.0, 36.0]' --set 'output[0].label="k = {value}: {verdict}, <Y> = {indicator}"' \
  --set 'output[0].indicator="megno"' --set 'output[0].indicator_periods=60' --set 'output[0].format="pdf"' \
  --set 'output[0].width=600' --set 'output[0].height=300' --set 'output[0].dpi=100' --out sheet || fail "the sheet"
pdftotext sheet/kseries/sheet.pdf sheet.txt || fail "pdftotext"
"$cardan" scan "$src/scenes/kseries.toml" -q --out points.csv \
  --set 'scan={periods=60, x={key="model.link[*].stiffness", values=[33.0, 36.0]}, y={key="initial.phi[1]", values=[-0.1]}}' ||
  fail "scan of the sheet's points"
for k in 33 36; do
  verdict=$(awk -F, -v k=$k '!/^#/ && $3 == k {print $6}' points.csv)
  [ -n "$verdict" ] || fail "no cell of k = $k in points.csv"
  grep -q "k = $k: $verdict, <Y> = " sheet.txt || fail "the sheet's label of k = $k is not $verdict: $(cat sheet.txt)"
  echo "  ok  k = $k: the label says $verdict, as cardan scan does"
done
echo "scan_cli_test: ok"
