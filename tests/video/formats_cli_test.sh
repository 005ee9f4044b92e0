#!/bin/bash
# Videos and vector figures through the command line:
#   formats_cli_test.sh CARDAN WORK_DIR
# 1. swing to mp4 and PNG frames in one render: ffprobe's view of the mp4, and `cardan info` on
#    the mp4 prints the fingerprint the PNG frames record (and the resolved video key);
# 2. frames = false with --write-hashes: the video is noted as not hashed, the library holds the
#    other output's PNGs only, and `check` passes, noting the output it cannot check;
# 3. a bad quality stops the load with file, line and key;
# 4. SIGINT in the middle of a video leaves no temporary and no partial video;
# 5. `cardan figure` writes PDF and SVG, and `cardan info` reads the same run from both.
set -euo pipefail
cardan=$1
work=$2
root=$(cd "$(dirname "$0")/../.." && pwd)
rm -rf "$work"
mkdir -p "$work"
fail() { echo "formats_cli_test: $*" >&2; exit 1; }
small=(--set simulation.t_end=1 --set 'output[0].width=320' --set 'output[0].height=180' --set 'output[0].t_end=1'
       --set 'output[1].width=96' --set 'output[1].height=96' --set 'output[1].t_end=0.5')

# 1.
"$cardan" render "$root/scenes/swing.toml" "${small[@]}" --set 'output[0].video="mp4"' --set 'output[0].frames=true' \
  --out "$work/a" --only swing 2> "$work/a.log"
mp4=$work/a/swing/swing.mp4
[ -f "$mp4" ] || fail "no $mp4: $(cat "$work/a.log")"
grep -q "swing.mp4 (" "$work/a.log" || fail "the log does not name the video: $(cat "$work/a.log")"
probe=$(ffprobe -v error -select_streams v:0 -count_frames -show_entries \
  stream=codec_name,width,height,r_frame_rate,nb_read_frames,pix_fmt -of csv=p=0 "$mp4")
echo "formats_cli_test: ffprobe: $probe"
[ "$probe" = "h264,320,180,yuv420p,30/1,31" ] || fail "ffprobe says $probe"
png_fp=$("$cardan" info "$work/a/swing/swing/frame_000000.png" | sed -n 's/^  fingerprint: //p')
mp4_fp=$("$cardan" info "$mp4" | sed -n 's/^  fingerprint: //p')
[ ${#png_fp} -eq 64 ] || fail "no fingerprint in the PNG frame"
[ "$png_fp" = "$mp4_fp" ] || fail "the mp4 records $mp4_fp, the frames $png_fp"
"$cardan" info "$mp4" --resolved | grep -qF 'resolved: output[0].video = ["mp4"]' || fail "the mp4 lacks the resolved video key"

# 2.
"$cardan" render "$root/scenes/swing.toml" "${small[@]}" --set 'output[0].video="mp4"' --out "$work/b" \
  --write-hashes "$work/b.hashes" 2> "$work/b.log"
grep -q "not hashed" "$work/b.log" || fail "no note on the video: $(cat "$work/b.log")"
[ ! -e "$work/b/swing/swing" ] || fail "frames = false wrote PNG frames"
grep -q 'swing/top/frame_000000.png' "$work/b.hashes" || fail "the library lacks the other output's frames"
grep -q 'swing/swing/' "$work/b.hashes" && fail "the library holds frames of a video-only output"
out=$("$cardan" check "$root/scenes/swing.toml" "${small[@]}" --set 'output[0].video="mp4"' --hashes "$work/b.hashes") ||
  fail "check failed: $out"
echo "$out" | grep -q "note: not checked, it writes no PNG: swing: " || fail "check does not note the video-only output: $out"
echo "$out" | grep -q "check: 16 passed, 0 near, 0 failed" || fail "check: $out"

# 3.
if err=$("$cardan" render "$root/scenes/swing.toml" "${small[@]}" --set 'output[0].video="mp4"' \
         --set 'output[0].quality=60' --out "$work/c" 2>&1); then fail "quality 60 accepted for mp4"; fi
echo "$err" | grep -q "output\[0\].quality: is 60: mp4 (H.264) takes a CRF of 0..51" || fail "quality message: $err"

# 4. Background jobs of a script ignore SIGINT; --default-signal gives it back its default action.
long=(--set simulation.t_end=20 --set 'output[0].width=320' --set 'output[0].height=180' --set 'output[0].t_end=20')
env --default-signal=INT "$cardan" render "$root/scenes/swing.toml" "${long[@]}" --set 'output[0].video="webm"' \
  --only swing --out "$work/d" --quiet &
pid=$!
for _ in $(seq 600); do ls "$work/d/swing" 2>/dev/null | grep -q 'tmp-' && break; sleep 0.05; done
sleep 0.5
kill -INT $pid 2>/dev/null || true
if wait $pid; then echo "formats_cli_test: note: the render finished before SIGINT" >&2; else
  left=$(ls -a "$work/d/swing" 2>/dev/null || true)
  echo "$left" | grep -q 'tmp-' && fail "SIGINT left a temporary: $left"
  [ ! -e "$work/d/swing/swing.webm" ] || fail "SIGINT left a partial video"
fi

# 5.
fig=(--set poincare.periods=300 --set poincare.transient=50 --set 'output[0].format=["pdf", "svg"]')
"$cardan" figure "$root/scenes/paper_fig2.toml" "${fig[@]}" --out "$work/e" > "$work/e.out" 2> "$work/e.log"
printf '%s\n%s\n' "$work/e/paper_fig2/fig2.pdf" "$work/e/paper_fig2/fig2.svg" | diff - "$work/e.out" > /dev/null ||
  fail "cardan figure printed $(cat "$work/e.out")"
[ ! -e "$work/e/paper_fig2/fig2.png" ] || fail "a PNG without \"png\" in format"
pdf_fp=$("$cardan" info "$work/e/paper_fig2/fig2.pdf" | sed -n 's/^  fingerprint: //p')
svg_fp=$("$cardan" info "$work/e/paper_fig2/fig2.svg" | sed -n 's/^  fingerprint: //p')
[ ${#pdf_fp} -eq 64 ] && [ "$pdf_fp" = "$svg_fp" ] || fail "PDF records '$pdf_fp', SVG '$svg_fp'"
pdftotext "$work/e/paper_fig2/fig2.pdf" - | grep -q "time history" || fail "no panel title in the PDF's text"
echo "formats_cli_test: ok"
