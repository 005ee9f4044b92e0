#!/usr/bin/env bash
# Nothing lost, nothing mixed, end to end. Each bad input below must stop cardan with the exit
# status and the message given; good ones must leave what they promise.
#   integrity_test.sh CARDAN SOURCE_DIR
set -uo pipefail
cardan=$1; src=$2
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
cd "$tmp"
fail() { echo "integrity_test: FAIL: $*" >&2; exit 1; }
# expect STATUS PATTERN CMD...: runs CMD, checks its exit status and that stderr matches PATTERN.
expect() {
  local want=$1 pattern=$2; shift 2
  "$@" > out.txt 2> err.txt; local rc=$?
  [ "$rc" -eq "$want" ] || fail "exit $rc, not $want: $* : $(cat err.txt)"
  grep -Eq -- "$pattern" err.txt || fail "no /$pattern/ in the message of: $* : $(cat err.txt)"
  echo "  ok  exit $rc  $(grep -E -- "$pattern" err.txt | head -1 | cut -c1-150)"
}
k=(--set poincare.periods=30 --set poincare.transient=5 -q)
scene=$src/scenes/kseries.toml

echo "merge refuses what does not belong:"
"$cardan" sweep "$scene" "${k[@]}" --shard 1/2 --out s1.csv
"$cardan" sweep "$scene" "${k[@]}" --shard 2/2 --out s2.csv
"$cardan" sweep "$scene" "${k[@]}" --out whole.csv
"$cardan" merge merged.csv s1.csv s2.csv && cmp merged.csv whole.csv || fail "a good merge"
# A truncated shard: its last row loses a field.
{ head -c -40 s2.csv; echo; } > cut.csv  # with a line end, so the field count is what is wrong
expect 1 "cut.csv:[0-9]+: the row has [0-9]+ fields, the header 12" "$cardan" merge m.csv s1.csv cut.csv
# A cut inside the last number: the row keeps its fields, but its last line has no line end.
head -c -8 s2.csv > cut8.csv
expect 1 "cut8.csv:[0-9]+: the last row does not end its line \(a cut file\)" "$cardan" merge m.csv s1.csv cut8.csv
# A value that keeps 2 of its 25 points.
awk -F, '!/^1,/ || ++n <= 2' s2.csv > short.csv
expect 1 "short.csv: value 1 has 2 points, the scene asks for 25" "$cardan" merge m.csv s1.csv short.csv
# A field that is not a number.
sed '0,/^1,/s/^\(1,[^,]*,[^,]*,\)[^,]*/\1x/' s2.csv > nan.csv
expect 1 "nan.csv:[0-9]+: field 4 .x. is not a number" "$cardan" merge m.csv s1.csv nan.csv
# Shards of another scene (other stiffness values) and of another omega and period count.
"$cardan" sweep "$scene" "${k[@]}" --set 'sweep.values=[30,31,32,33,34,35,36,37,38]' --shard 2/2 --out other_k.csv
expect 1 "other_k.csv: comes from another run than s1.csv: its .fingerprint." "$cardan" merge m.csv s1.csv other_k.csv
grep -q "sweep.values = \[33, 33.5, .*\] -> \[30, 31, " err.txt || fail "merge does not name the scene key that differs: $(cat err.txt)"
"$cardan" sweep "$scene" -q --set poincare.periods=40 --set poincare.transient=5 --set model.omega=0.6 --shard 2/2 --out other_w.csv
expect 1 "other_w.csv: comes from another run" "$cardan" merge m.csv s1.csv other_w.csv
# Shards made by another cardan build.
CARDAN_TEST_FAKE_VERSION=0.0.1+other "$cardan" sweep "$scene" "${k[@]}" --shard 2/2 --out other_build.csv
expect 1 "other_build.csv: comes from another run than s1.csv: its .cardan. is 0.0.1\+other.*another cardan build" \
  "$cardan" merge m.csv s1.csv other_build.csv
# A missing shard, a shard given twice.
expect 1 "values missing from the parts: 1 3 5 7 \(run shard 2/2\)" "$cardan" merge m.csv s1.csv
expect 1 "s1.csv: given twice" "$cardan" merge m.csv s1.csv s1.csv s2.csv
# A sweep whose values stop early keeps their points under .partial, marked incomplete; merge
# refuses it by that mark.
expect 1 "sweep values 0,1 stopped early .above.; every value's points up to its stop are in stopped.csv.partial, marked incomplete" \
  "$cardan" sweep "$scene" -q --set 'sweep.values=[33,34]' --set poincare.periods=300 --set poincare.transient=0 \
  --set integrator.max_steps=5000 --out stopped.csv
[ -e stopped.csv ] && fail "a sweep that stopped early wrote its output under the final name"
[ "$(grep -vc '^#' stopped.csv.partial)" -gt 10 ] || fail "the .partial sweep lost the points before the stop"
expect 1 "stopped.csv.partial: is incomplete: values 0,1 stopped early" "$cardan" merge m.csv stopped.csv.partial
[ -e m.csv ] && fail "a refused merge wrote its output"
ls | grep -q 'tmp-' && fail "a refused merge left a temporary: $(ls)"

echo "interrupted runs leave no temporary:"
for cmd in "simulate $src/scenes/double.toml --set simulation.t_end=200000 --set simulation.sample_dt=0.5 --csv long.csv" \
           "sweep $scene -q --set poincare.periods=100000 --out long_sweep.csv"; do
  for sig in INT TERM; do
    # Background jobs of a script ignore SIGINT; --default-signal gives it back its default action.
    env --default-signal=INT $cardan $cmd -q > /dev/null 2>&1 &
    pid=$!
    for _ in $(seq 600); do ls | grep -q "tmp-" && break; sleep 0.05; done  # up to 30 s on a loaded machine
    ls | grep -q 'tmp-' || fail "$cmd: no temporary appeared to interrupt"
    kill -$sig $pid
    wait $pid; rc=$?
    [ $rc -ne 0 ] || fail "$cmd: exit 0 after SIG$sig"
    ls | grep -q 'tmp-' && fail "$cmd: SIG$sig left a temporary: $(ls | grep tmp-)"
    [ -e long.csv ] || [ -e long_sweep.csv ] && fail "$cmd: SIG$sig left a partial output"
    echo "  ok  ${cmd%% *} after SIG$sig: exit $rc, no temporary, no output"
  done
done

echo "files:"
"$cardan" simulate "$src/scenes/double.toml" -q --csv kept.csv
chmod a-w kept.csv
cp kept.csv kept.before
expect 1 "kept.csv: the file exists and is read-only" "$cardan" simulate "$src/scenes/double.toml" -q --csv kept.csv
cmp kept.csv kept.before || fail "a read-only output was replaced"
mkdir adir
expect 1 "cannot write adir: it is a folder" "$cardan" simulate "$src/scenes/double.toml" -q --csv adir
"$cardan" simulate "$src/scenes/double.toml" -q --csv - > stdout.csv
cmp stdout.csv kept.before || fail "--csv - differs from the file"
/usr/bin/python3 -c "
import numpy, pandas
a = numpy.genfromtxt('stdout.csv', delimiter=',', names=True, comments='#')
b = pandas.read_csv('stdout.csv', comment='#')
assert a.dtype.names[:3] == ('t', 'phi1', 'theta1') and len(a) == 101 and b.shape == (101, 13), (a.dtype.names, len(a), b.shape)
" || fail "the CSV with provenance lines does not read with numpy and pandas"
echo "  ok  --csv - is the file; numpy.genfromtxt(names=True, comments='#') and pandas.read_csv(comment='#') read it"
"$cardan" info stdout.csv > out.txt || fail "cardan info failed"
grep -q "fingerprint: [0-9a-f]\{64\}" out.txt || fail "info prints no fingerprint: $(cat out.txt)"
echo "  ok  cardan info: $(grep fingerprint out.txt)"
printf '{"provenance": {"cardan": "x"}, "results": [1e400]}' > huge.json
expect 1 "huge.json: not JSON: .*number overflow" "$cardan" info huge.json

# A file size limit (a full disk, as a quota shows it): the write fails with its errno text, the
# process is not killed by SIGXFSZ, and no temporary stays.
for cmd in "simulate $src/scenes/double.toml -q --set simulation.sample_dt=0.1 --csv big.csv" \
           "sweep $scene ${k[*]} --out big_sweep.csv" "merge big_merge.csv s1.csv s2.csv"; do
  expect 1 "writing big[a-z_]*.csv failed: File too large" bash -c "ulimit -f 8; exec $cardan $cmd"
  ls | grep -q 'tmp-' && fail "$cmd under ulimit -f left a temporary: $(ls | grep tmp-)"
  ls | grep -q '^big' && fail "$cmd under ulimit -f left an output: $(ls | grep ^big)"
done

# A map that runs out of steps after the last sample: the trajectory is whole, the map partial.
expect 1 "the Poincare map's run stopped early: its [0-9]+ points before it are in map.csv.partial" \
  "$cardan" simulate "$src/scenes/paper_fig2.toml" -q --set model.omega=1e-3 --set integrator.max_steps=100000 \
  --set simulation.t_end=60 --set poincare.periods=12 --set poincare.transient=0 --csv traj.csv --poincare map.csv
grep -q "the trajectory is complete in traj.csv" err.txt || fail "the whole trajectory is not said to be whole: $(cat err.txt)"
[ "$(tail -1 traj.csv | cut -d, -f1)" = 60 ] || fail "the trajectory does not reach t_end: $(tail -1 traj.csv | cut -c1-40)"
[ -e map.csv ] && fail "a map that stopped early was written under its final name"

echo "command line:"
expect 2 "cardan: sweep: unknown option --thredas \(did you mean --threads\?\)" "$cardan" sweep "$scene" --thredas 2
expect 2 "cardan: sweep: --threads: .0. threads: give 1 to 256" "$cardan" sweep "$scene" --threads 0
expect 2 "cardan: sweep: --threads: .abc. is not a whole number of threads" "$cardan" sweep "$scene" --threads abc
expect 2 "cardan: no command .simulat. \(did you mean simulate\?\)" "$cardan" simulat "$scene"
expect 2 "cardan: unknown option --verison \(did you mean --version\?\)" "$cardan" --verison
expect 2 "cardan: simulate: scene is required" "$cardan" simulate
expect 2 "cardan: help: no command .simulte. \(did you mean simulate\?\)" "$cardan" help simulte
"$cardan" help sweep | grep -q -- "--shard" || fail "cardan help sweep shows no sweep help"
expect 2 "cardan: sweep: --shard 3/2: expected I/N" "$cardan" sweep "$scene" --shard 3/2
echo "integrity_test: ok"
