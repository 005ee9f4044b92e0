#!/bin/bash
# An output folder that cannot be written, or a file size limit (RLIMIT_FSIZE, as a full disk
# shows itself), stops `cardan render` with a clear error and leaves no half-written file.
#   full_disk_test.sh CARDAN WORK_DIR
set -uo pipefail
cardan=$1
work=$2
root=$(cd "$(dirname "$0")/../.." && pwd)
rm -rf "$work"
mkdir -p "$work"
fail() { echo "full_disk_test: $*" >&2; exit 1; }
small=(--set simulation.t_end=2 --set 'output[0].width=320' --set 'output[0].height=240' --set 'output[0].fps=4'
       --set 'output[0].t_end=1' --set 'output[0].compression=0')

# Not writable: the output root is a regular file / under read-only /proc (root ignores mode bits).
echo "a file" > "$work/file"
for out in "$work/file/out" /proc/cardan_no_such_dir; do
  "$cardan" render "$root/scenes/double.toml" "${small[@]}" --out "$out" --quiet 2> "$work/err.txt"
  rc=$?
  [ $rc -ne 0 ] || fail "exit 0 for --out $out"
  grep -q "cardan: error: .*$(basename "$(dirname "$out")")" "$work/err.txt" || fail "no clear error for $out: $(cat "$work/err.txt")"
  echo "full_disk_test: --out $out: $(head -1 "$work/err.txt")"
done

# File size limit of 100 KiB: an uncompressed 320x240 frame (about 300 KiB) cannot be written.
(ulimit -f 100; exec "$cardan" render "$root/scenes/double.toml" "${small[@]}" --out "$work/full" --threads 2 --quiet) 2> "$work/err.txt"
rc=$?
[ $rc -eq 1 ] || fail "expected exit 1 under a file size limit, got $rc: $(cat "$work/err.txt")"
grep -q "frame_0000.*\.png" "$work/err.txt" || fail "the error does not name the frame: $(cat "$work/err.txt")"
echo "full_disk_test: under ulimit -f 100: $(head -1 "$work/err.txt")"
left=$(find "$work/full" -type f | wc -l)
[ "$left" -eq 0 ] || fail "files left behind: $(find "$work/full" -type f)"
echo "full_disk_test: ok"
