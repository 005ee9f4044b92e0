#!/bin/bash
# `cardan render --write-hashes` and `cardan check` end to end: pass, near (and --strict), fail with
# the new / baseline / difference images, alternate baselines, exit status and summary line.
#   check_cli_test.sh CARDAN WORK_DIR
set -uo pipefail
cardan=$1
work=$2
root=$(cd "$(dirname "$0")/../.." && pwd)
rm -rf "$work"
mkdir -p "$work"
fail() { echo "check_cli_test: $*" >&2; exit 1; }
scene=$root/scenes/double.toml
small=(--set simulation.t_end=2 --set 'output[0].width=96' --set 'output[0].height=72' --set 'output[0].fps=2'
       --set 'output[0].t_end=1')
"$cardan" render "$scene" "${small[@]}" --out "$work/base" --quiet --write-hashes "$work/lib.toml" || fail "render"
[ "$(grep -c '^file = ' "$work/lib.toml")" -eq 3 ] || fail "3 outputs expected in: $(cat "$work/lib.toml")"
grep -q '^renderer = "' "$work/lib.toml" || fail "no renderer in the library"
# cardan info reads the library's [provenance] table whatever the file is called.
fp=$("$cardan" info "$work/lib.toml" | grep -o 'fingerprint: [0-9a-f]*') || fail "info finds no provenance in the library"
frame_fp=$("$cardan" info "$(find "$work/base" -name 'frame_000000.png' | head -1)" | grep -o 'fingerprint: [0-9a-f]*')
[ "$fp" = "$frame_fp" ] || fail "the library's fingerprint ($fp) is not its frames' ($frame_fp)"

out=$("$cardan" check "$scene" "${small[@]}" --hashes "$work/lib.toml" --quiet); rc=$?
[ $rc -eq 0 ] && [ "$out" = "check: 3 passed, 0 near, 0 failed" ] || fail "same render: rc $rc, $out"

# A changed sha256 with the phash kept: near (distance 0), a failure only under --strict.
sed '0,/sha256 = "[0-9a-f]*"/s//sha256 = "'"$(printf '0%.0s' $(seq 64))"'"/' "$work/lib.toml" > "$work/near.toml"
out=$("$cardan" check "$scene" "${small[@]}" --hashes "$work/near.toml" --quiet); rc=$?
[ $rc -eq 0 ] && echo "$out" | grep -q "check: 2 passed, 1 near, 0 failed" || fail "near: rc $rc, $out"
echo "$out" | grep -q "^near .*frame_000000.png: phash 0 bit" || fail "near line: $out"
"$cardan" check "$scene" "${small[@]}" --hashes "$work/near.toml" --strict --quiet > /dev/null && fail "--strict passed a near"

# Another initial state moves the pixels: failures with the distance and the images.
moved=(--set 'initial.phi=[0.35, -0.1]')
out=$("$cardan" check "$scene" "${small[@]}" "${moved[@]}" --hashes "$work/lib.toml" --quiet); rc=$?
[ $rc -eq 1 ] || fail "a moved scene must exit 1, got $rc: $out"
echo "$out" | grep -q "^FAIL double/swing/frame_000000.png: phash [0-9]* bits from the closest baseline" || fail "FAIL line: $out"
# With the baseline images (the first render's --out is laid out like the library) the pixels decide.
out=$("$cardan" check "$scene" "${small[@]}" "${moved[@]}" --hashes "$work/lib.toml" --baseline-dir "$work/base" \
      --out "$work/new" --quiet); rc=$?
[ $rc -eq 1 ] || fail "a moved scene must exit 1 with --baseline-dir, got $rc: $out"
echo "$out" | grep -q "^FAIL double/swing/frame_000000.png: [0-9]* of 6912 pixels differ" || fail "pixel FAIL line: $out"
echo "$out" | tail -1 | grep -q "^check: [0-9] passed, [0-9] near, [1-9] failed$" || fail "summary: $out"
for s in new baseline diff; do
  [ -s "$work/new/check-failures/double/swing/frame_000000.$s.png" ] || fail "no .$s.png: $(find "$work/new")"
done
"$cardan" hash "$work/new/check-failures/double/swing/frame_000000.diff.png" | grep -q " 296x72 " || fail "diff image is not 3 x 96 + 8 wide"

# The moved render added as an alternate baseline passes, and the first still does.
"$cardan" render "$scene" "${small[@]}" "${moved[@]}" --out "$work/alt" --quiet --add-hashes "$work/lib.toml" || fail "add"
"$cardan" check "$scene" "${small[@]}" "${moved[@]}" --hashes "$work/lib.toml" --quiet > /dev/null || fail "alternate not accepted"
"$cardan" check "$scene" "${small[@]}" --hashes "$work/lib.toml" --quiet > /dev/null || fail "first baseline lost"

# A bad library fails before rendering, naming file and line.
printf '[[output]]\nfile = 3\n' > "$work/bad.toml"
err=$("$cardan" check "$scene" --hashes "$work/bad.toml" 2>&1 >/dev/null); rc=$?
[ $rc -ne 0 ] && echo "$err" | grep -q "bad.toml:2:8: output\[0\].file: expected a string, got an integer" || fail "bad library: $rc $err"
echo "check_cli_test: ok"
