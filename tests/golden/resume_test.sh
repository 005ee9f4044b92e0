#!/bin/bash
# `cardan render --resume` after an interruption ends with the same bytes as one uninterrupted run.
#   resume_test.sh CARDAN WORK_DIR
# 1. Made-up interruption: frames deleted, one truncated, a stale temporary left; --resume keeps the
#    complete frames (and says how many), renders the rest, removes the temporary.
# 2. A real one: the render is killed (SIGINT, then SIGKILL) once frame 5 exists, then resumed.
set -euo pipefail
cardan=$1
work=$2
root=$(cd "$(dirname "$0")/../.." && pwd)
rm -rf "$work"
mkdir -p "$work"
fail() { echo "resume_test: $*" >&2; exit 1; }
small=(--set simulation.t_end=3 --set 'output[0].width=96' --set 'output[0].height=72' --set 'output[0].fps=10'
       --set 'output[0].t_end=2')
"$cardan" render "$root/scenes/double.toml" "${small[@]}" --out "$work/a" --threads 2 --quiet
"$cardan" render "$root/scenes/double.toml" "${small[@]}" --out "$work/b" --threads 2 --quiet
d=$work/b/double/swing
n=$(ls "$work/a/double/swing" | wc -l)
[ "$n" -eq 21 ] || fail "expected 21 frames, got $n"
for i in $(seq 5 20); do [ "$i" -eq 12 ] || rm "$d/$(printf 'frame_%06d.png' "$i")"; done
head -c 300 "$work/a/double/swing/frame_000004.png" > "$d/frame_000004.png"
echo junk > "$d/frame_000007.png.tmp-999-0"
"$cardan" render "$root/scenes/double.toml" "${small[@]}" --out "$work/b" --threads 2 --resume 2> "$work/b.log"
grep -q "5 complete frame(s) kept" "$work/b.log" || fail "frames 0-3 and 12 not reported kept: $(cat "$work/b.log")"
ls "$d" | grep -q 'tmp-' && fail "a stale temporary is left: $(ls "$d")"
diff -r "$work/a" "$work/b" > /dev/null || fail "resumed frames differ from the uninterrupted run"

# With overlay panels (drawn per frame by the plot layer): frames 2-5 missing.
ov=(--set simulation.t_end=10 --set 'output[0].width=240' --set 'output[0].height=136' --set 'output[0].fps=4'
    --set 'output[0].t_start=8.0' --set 'output[0].t_end=10.0')
"$cardan" render "$root/scenes/double_overlay.toml" "${ov[@]}" --out "$work/oa" --threads 2 --quiet
"$cardan" render "$root/scenes/double_overlay.toml" "${ov[@]}" --out "$work/ob" --threads 2 --quiet
rm "$work"/ob/double_overlay/overlay/frame_00000[2-5].png
"$cardan" render "$root/scenes/double_overlay.toml" "${ov[@]}" --out "$work/ob" --threads 2 --quiet --resume
diff -r "$work/oa" "$work/ob" > /dev/null || fail "resumed overlay frames differ from the uninterrupted run"

# Real interruption of a longer render.
long=(--set simulation.t_end=12 --set 'output[0].width=160' --set 'output[0].height=120' --set 'output[0].fps=20'
      --set 'output[0].t_end=10')
"$cardan" render "$root/scenes/double.toml" "${long[@]}" --out "$work/c" --threads 2 --quiet
for sig in INT KILL; do
  rm -rf "$work/d"
  # Background jobs of a script ignore SIGINT; --default-signal gives it back its default action.
  env --default-signal=INT "$cardan" render "$root/scenes/double.toml" "${long[@]}" --out "$work/d" --threads 2 --quiet &
  pid=$!
  for _ in $(seq 600); do [ -e "$work/d/double/swing/frame_000005.png" ] && break; sleep 0.05; done
  kill -$sig $pid 2>/dev/null || true
  wait $pid 2>/dev/null && echo "resume_test: note: the render finished before SIG$sig" >&2 || true
  have=$(ls "$work/d/double/swing" 2>/dev/null | grep -c '^frame_.*png$' || true)
  echo "resume_test: SIG$sig left $have of 201 frames"
  "$cardan" render "$root/scenes/double.toml" "${long[@]}" --out "$work/d" --threads 2 --resume 2> "$work/d.log"
  diff -r "$work/c" "$work/d" > /dev/null || fail "after SIG$sig and --resume the frames differ"
done
# Every frame is opaque: RGB, what the renderer showed (no alpha left by GL blending).
/usr/bin/python3 - "$work/c/double/swing" <<'PY' || fail "a frame is not opaque"
import os, sys
from PIL import Image
d = sys.argv[1]
for f in sorted(os.listdir(d)):
    im = Image.open(os.path.join(d, f))
    assert im.mode == "RGB", f"{f}: mode {im.mode}"
print(f"resume_test: {len(os.listdir(d))} frames, all RGB")
PY

# Resume after a changed scene (another stiffness): refused, naming the key, nothing touched;
# --force renders every frame again, the same bytes as a fresh render of the new scene.
rm "$work"/b/double/swing/frame_00001[0-5].png
before=$(cat "$work"/b/double/swing/frame_*.png | sha256sum)
if "$cardan" render "$root/scenes/double.toml" "${small[@]}" --set 'model.link[*].stiffness=36' --out "$work/b" \
     --threads 2 --resume 2> "$work/changed.log"; then fail "resume accepted frames of another scene"; fi
grep -q "model.link\[0\].stiffness = 35.005 -> 36" "$work/changed.log" || fail "which key differs is not said: $(cat "$work/changed.log")"
grep -q -- "--force" "$work/changed.log" || fail "no hint at --force: $(cat "$work/changed.log")"
[ "$(cat "$work"/b/double/swing/frame_*.png | sha256sum)" = "$before" ] || fail "a refused resume changed frames"
"$cardan" render "$root/scenes/double.toml" "${small[@]}" --set 'model.link[*].stiffness=36' --out "$work/b" \
  --threads 2 --resume --force --quiet
"$cardan" render "$root/scenes/double.toml" "${small[@]}" --set 'model.link[*].stiffness=36' --out "$work/k36" \
  --threads 2 --quiet
diff -r "$work/k36/double" "$work/b/double" > /dev/null || fail "--resume --force did not render the new scene"
# Frames of another cardan build are not kept either.
if CARDAN_TEST_FAKE_VERSION=0.0.1+other "$cardan" render "$root/scenes/double.toml" "${small[@]}" \
     --set 'model.link[*].stiffness=36' --out "$work/b" --threads 2 --resume 2> "$work/build.log"; then
  fail "resume accepted frames of another build"; fi
grep -q "cardan: .* -> 0.0.1+other" "$work/build.log" || fail "the build difference is not said: $(cat "$work/build.log")"
echo "resume_test: ok"
