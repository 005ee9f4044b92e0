#!/bin/bash
# `cardan check --baseline-dir` and `--report` end to end, across "machines": baseline images
# written with the library, a baseline of another machine made by moving 0.5% of the pixels by
# +-2 levels (the SHA-256 fails there, the pixel tolerance passes, with the numbers counted by
# perturb_baseline.py), a baseline shifted by 1 pixel (fails), a stale baseline folder (fails),
# and the HTML report (verdicts, embedded images that decode to the right size, nothing external).
#   check_pixels_test.sh CARDAN WORK_DIR
set -uo pipefail
cardan=$1
work=$2
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
python=/usr/bin/python3
[ -x "$python" ] || python=python3
rm -rf "$work"
mkdir -p "$work"
fail() { echo "check_pixels_test: $*" >&2; exit 1; }
scene=$root/scenes/double.toml
small=(--set simulation.t_end=2 --set 'output[0].width=160' --set 'output[0].height=120' --set 'output[0].fps=2'
       --set 'output[0].t_end=1')
check() { "$cardan" check "$scene" "${small[@]}" "$@" 2>"$work/stderr"; }

err=$("$cardan" render "$scene" "${small[@]}" --out "$work/x" --quiet --baseline-dir "$work/b" 2>&1) &&
  fail "--baseline-dir without a library was accepted"
echo "$err" | grep -q -- "--baseline-dir needs --write-hashes or --add-hashes" || fail "render message: $err"

"$cardan" render "$scene" "${small[@]}" --out "$work/render" --quiet --write-hashes "$work/lib.toml" \
  --baseline-dir "$work/base" || fail "render"
files=$(sed -n 's/^file = "\(.*\)"$/\1/p' "$work/lib.toml")
[ "$(echo "$files" | wc -l)" -eq 3 ] || fail "3 outputs expected: $files"
for f in $files; do cmp -s "$work/render/$f" "$work/base/$f" || fail "baseline image $f is not the render"; done

# Another machine: +-2 levels on 0.5% of the pixels, its library listing those pixels.
"$python" "$here/perturb_baseline.py" "$cardan" "$work/lib.toml" "$work/base" "$work/libA.toml" "$work/baseA" \
  noise 0.005 2 7 > "$work/noise.txt" || fail "perturb noise"
while read -r f n total max; do
  [ "$n" -eq 96 ] && [ "$total" -eq 19200 ] && [ "$max" -eq 2 ] || fail "perturbation of $f: $n $total $max"
done < "$work/noise.txt"

# Its SHA-256 fails here: no output passes without the images.
out=$(check --hashes "$work/libA.toml" --strict --quiet); rc=$?
[ $rc -eq 1 ] && echo "$out" | tail -1 | grep -q "^check: 0 passed, " || fail "SHA-256 only: rc $rc, $out"

# With its images: all pass within the pixel tolerance, with the numbers counted by the perturbation.
out=$(check --hashes "$work/libA.toml" --baseline-dir "$work/baseA" --report "$work/pass.html"); rc=$?
[ $rc -eq 0 ] || fail "pixel tolerance: rc $rc, $out $(cat "$work/stderr")"
[ "$(echo "$out" | tail -1)" = "check: 3 passed (3 within the pixel tolerance), 0 near, 0 failed" ] || fail "summary: $out"
while read -r f n total max; do
  echo "$out" | grep -qF "pass (pixels) $f: $n of $total pixels differ (0.5%, tolerance 1%), max channel difference $max (" ||
    fail "no pass line for $f with $n of $total and $max: $out"
done < "$work/noise.txt"
echo "$out" | head -1

# A channel tolerance below the perturbation fails it; the pixel options need --baseline-dir.
out=$(check --hashes "$work/libA.toml" --baseline-dir "$work/baseA" --pixel-tolerance 1 --quiet); rc=$?
[ $rc -eq 1 ] && [ "$(echo "$out" | grep -c "^FAIL .*: 96 of 19200 pixels differ (0.5%, tolerance 1%), max channel difference 2 (.*; tolerance 1)")" -eq 3 ] ||
  fail "--pixel-tolerance 1: rc $rc, $out"
check --hashes "$work/libA.toml" --pixel-fraction 0.1 --quiet > /dev/null && fail "--pixel-fraction without --baseline-dir"
grep -q "baseline-dir" "$work/stderr" || fail "--pixel-fraction message: $(cat "$work/stderr")"

# The baseline chain shifted by 1 pixel: every output fails, with the pixels counted by the shift.
"$python" "$here/perturb_baseline.py" "$cardan" "$work/lib.toml" "$work/base" "$work/libS.toml" "$work/baseS" \
  shift 1 > "$work/shift.txt" || fail "perturb shift"
out=$(check --hashes "$work/libS.toml" --baseline-dir "$work/baseS" --out "$work/new" --report "$work/fail.html"); rc=$?
[ $rc -eq 1 ] || fail "a 1-pixel shift must fail, rc $rc: $out"
[ "$(echo "$out" | tail -1)" = "check: 0 passed, 0 near, 3 failed" ] || fail "shift summary: $out"
while read -r f n total max; do
  echo "$out" | grep -qF "FAIL $f: $n of $total pixels differ (" || fail "no FAIL line for $f with $n of $total: $out"
  echo "$out" | grep -F "FAIL $f: " | grep -qF "max channel difference $max (" || fail "max $max of $f: $out"
  [ -s "$work/new/check-failures/${f%.png}.diff.png" ] || fail "no difference image for $f"
done < "$work/shift.txt"
echo "$out" | head -1

# A baseline folder the library does not list (left from another bless) cannot decide.
out=$(check --hashes "$work/libA.toml" --baseline-dir "$work/base" --quiet); rc=$?
[ $rc -eq 1 ] && [ "$(echo "$out" | grep -c "is none of the accepted baselines of")" -eq 3 ] || fail "stale: rc $rc, $out"

# The old --baseline is refused with the new name.
check --hashes "$work/lib.toml" --baseline "$work/base" > /dev/null && fail "--baseline accepted"
grep -q -- "--baseline is now --baseline-dir" "$work/stderr" || fail "--baseline message: $(cat "$work/stderr")"

# The reports: one file each, verdicts, images that decode to 160 x 120 PNGs, nothing external.
"$python" - "$work/pass.html" "$work/fail.html" <<'EOF' || fail "reports"
import base64, re, struct, sys
def check(path, verdict, rows, images):
    page = open(path).read()
    assert '<span class="%s">%s</span></h1>' % (verdict.lower(), verdict) in page, path
    assert page.count('<td>%s</td>' % rows[0]) == rows[1], (path, rows)
    uris = re.findall(r'src="data:image/png;base64,([A-Za-z0-9+/=]+)"', page)
    assert len(uris) == images, (path, len(uris))
    for u in uris:
        png = base64.b64decode(u, validate=True)
        assert png[:8] == b'\x89PNG\r\n\x1a\n' and png[12:16] == b'IHDR', path
        assert struct.unpack('>II', png[16:24]) == (160, 120), path
    for external in ('<script', 'http:', 'https:', '<link', 'url('):
        assert external not in page, (path, external)
check(sys.argv[1], 'PASS', ('pass (pixels)', 3), 9)
check(sys.argv[2], 'FAIL', ('FAIL', 3), 9)
EOF
ls -l "$work/fail.html"
echo "check_pixels_test: ok"
