#!/usr/bin/env bash
# `cardan slurm` without a cluster: the scripts it writes, run by hand as Slurm would run them
# (one shell per array task with SLURM_ARRAY_TASK_ID set, then the merge), give the bytes of a
# one-machine `cardan sweep`; --submit calls sbatch as documented (a stand-in sbatch records
# its arguments), and a missing or failing sbatch is a clear error.
# Usage: slurm_scripts_test.sh CARDAN SRC
set -euo pipefail
cardan=$(readlink -f "$1"); src=$(readlink -f "$2")
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
scene=$src/scenes/kseries.toml
opts=(--set poincare.periods=60 --set poincare.transient=10)
fail() { echo "FAIL: $*"; exit 1; }

"$cardan" sweep "$scene" "${opts[@]}" -q --out "$tmp/one.csv"

# The scripts: executable, an array of 3, absolute paths, the overrides passed on.
(cd "$tmp" && "$cardan" slurm "$scene" --tasks 3 "${opts[@]}" --time 5 --partition short --out run) > "$tmp/print"
a=$tmp/run/sweep.array.sbatch; m=$tmp/run/sweep.merge.sbatch
[ -x "$a" ] && [ -x "$m" ] || fail "scripts not executable"
grep -qx '#SBATCH --array=1-3' "$a" || fail "no --array=1-3"
grep -qx '#SBATCH --time=5' "$a" && grep -qx '#SBATCH --partition=short' "$m" || fail "no --time/--partition"
grep -qx "#SBATCH --output=$tmp/run/logs/sweep-%A_%a.out" "$a" || fail "array log not under DIR/logs"
grep -q "'$(readlink -f "$cardan")' sweep '$(readlink -f "$scene")' --set 'poincare.periods=60'" "$a" ||
  fail "array script does not run this cardan on the absolute scene with the overrides"
grep -q "sbatch --dependency=afterok:\$jid '$m'" "$tmp/print" || fail "the printed sbatch commands"
ls "$tmp"/run/*.tmp-* 2>/dev/null && fail "temporary files left"
if bash "$a" 2> "$tmp/err"; then fail "the array script ran outside a job array"; fi
grep -q "SLURM_ARRAY_TASK_ID" "$tmp/err" || fail "no message about SLURM_ARRAY_TASK_ID"

# The default folder; tasks the scene cannot fill.
(cd "$tmp" && "$cardan" slurm "$scene" --tasks 2 "${opts[@]}") > /dev/null
[ -x "$tmp/out/kseries/slurm/sweep.array.sbatch" ] || fail "no scripts in out/<scene>/slurm"
for n in 1 10; do
  if "$cardan" slurm "$scene" --tasks $n "${opts[@]}" --out "$tmp/bad" 2> "$tmp/err"; then fail "--tasks $n accepted"; fi
  [ ! -e "$tmp/bad" ] || fail "--tasks $n wrote files"
done
grep -q "only 9 values" "$tmp/err" || fail "--tasks 10: $(cat "$tmp/err")"

# Run as Slurm would, tasks in any order; then the merge.
for i in 3 1 2; do SLURM_ARRAY_TASK_ID=$i bash "$a" 2> /dev/null; done
bash "$m"
cmp "$tmp/one.csv" "$tmp/run/sweep.csv"
echo "scripts run by hand give the one-machine bytes"

# --submit with a stand-in sbatch: the merge depends on the array job by the id it printed.
mkdir "$tmp/bin" "$tmp/empty"
cat > "$tmp/bin/sbatch" <<'SB'
#!/bin/bash
echo "$*" >> "$SBATCH_LOG"
n=$(wc -l < "$SBATCH_LOG")
[ -n "${SBATCH_FAIL:-}" ] && [ "$n" -ge "$SBATCH_FAIL" ] && { echo "sbatch: error: Invalid partition name specified" >&2; exit 1; }
echo "$((4000 + n));cluster"
SB
chmod +x "$tmp/bin/sbatch"
PATH=$tmp/bin:$PATH SBATCH_LOG=$tmp/log "$cardan" slurm "$scene" --tasks 3 "${opts[@]}" --out "$tmp/run" --submit > "$tmp/stdout"
cat "$tmp/stdout"
[ "$(sed -n 1p "$tmp/log")" = "--parsable $a" ] || fail "array submitted as: $(sed -n 1p "$tmp/log")"
[ "$(sed -n 2p "$tmp/log")" = "--parsable --dependency=afterok:4001 $m" ] || fail "merge submitted as: $(sed -n 2p "$tmp/log")"
grep -q "array job 4001" "$tmp/stdout" && grep -q "merge job 4002" "$tmp/stdout" || fail "job ids not printed"
[ ! -e "$tmp/run/sweep.csv" ] && [ ! -e "$tmp/run/parts/sweep.shard-1-of-3.csv" ] || fail "--submit kept the old result"

# sbatch failing: its stderr is shown; the second failing names the queued array job.
rm "$tmp/log"
if PATH=$tmp/bin:$PATH SBATCH_LOG=$tmp/log SBATCH_FAIL=1 "$cardan" slurm "$scene" --tasks 3 "${opts[@]}" --out "$tmp/run" --submit 2> "$tmp/err" > /dev/null; then
  fail "a failing sbatch was not an error"
fi
cat "$tmp/err"
grep -q "Invalid partition name specified" "$tmp/err" || fail "sbatch's stderr not shown"
rm "$tmp/log"
if PATH=$tmp/bin:$PATH SBATCH_LOG=$tmp/log SBATCH_FAIL=2 "$cardan" slurm "$scene" --tasks 3 "${opts[@]}" --out "$tmp/run" --submit 2> "$tmp/err" > /dev/null; then
  fail "a failing merge submission was not an error"
fi
grep -q "array job 4001 is queued" "$tmp/err" || fail "the queued array job not named"

# No sbatch at all.
if PATH=$tmp/empty "$cardan" slurm "$scene" --tasks 3 "${opts[@]}" --out "$tmp/run" --submit 2> "$tmp/err" > /dev/null; then
  fail "a missing sbatch was not an error"
fi
cat "$tmp/err"
grep -q "sbatch not found" "$tmp/err" || fail "no message about the missing sbatch"
echo "slurm: scripts, submission and sbatch errors as documented"
