#!/usr/bin/env bash
# A real one-node Slurm cluster on this machine (Debian's slurm-wlm and munge), brought up in a
# fresh temporary folder and torn down by PID at the end: `cardan slurm --submit` runs a sweep
# as a job array of 3 plus a merge job, and the merged file has the bytes of a one-machine
# `cardan sweep`. Then with shard 2 cancelled the merge job never runs (afterok) and a merge by
# hand of the parts there are fails; rerunning only task 2 and the merge gives the bytes again.
# Then a scan (`--command scan`: its cells as a job array of 3 and a merge job) gives the bytes
# of a one-machine `cardan scan`, and attractors (`--command attractors`: the starts of a plane as
# a job array of 3, merged by `cardan attractors --merge`) those of a one-machine run.
# Skips (77) unless root with the Slurm and munge daemons installed, or when the cluster does
# not come up (the daemons' logs say why). Usage: slurm_cluster_test.sh CARDAN SRC
set -euo pipefail
cardan=$(readlink -f "$1"); src=$(readlink -f "$2")
skip() { echo "SKIP: $*"; exit 77; }
[ "$(id -u)" -eq 0 ] || skip "needs root to run slurmctld, slurmd and munged"
for c in munged slurmctld slurmd sbatch scontrol scancel sinfo squeue; do
  command -v "$c" > /dev/null || skip "$c not found (Debian: apt-get install slurm-wlm munge)"
done
# Only this test's cluster: no Slurm settings inherited from a surrounding job or shell.
while read -r v; do unset "$v"; done < <(compgen -e | grep -E '^(SLURM|SBATCH|SALLOC|SRUN|SQUEUE|SINFO|SCONTROL)_' || true)

t_start=$(date +%s%N)
tmp=$(mktemp -d); chmod 755 "$tmp"   # munged wants its socket's folders searchable by all
pids=()        # munged, slurmctld, slurmd: stopped in the reverse order
names=()
# True while PID runs (a child that exited stays a zombie until waited for).
alive() {
  local st=
  kill -0 "$1" 2> /dev/null && read -r _ _ st _ < "/proc/$1/stat" 2> /dev/null && [ "$st" != Z ]
}
# SIGTERM, then SIGKILL after 5 s: slurmd ignores TERM while it retries a controller that is gone.
stop() {
  kill "$1" 2> /dev/null
  for _ in $(seq 50); do alive "$1" || break; sleep 0.1; done
  alive "$1" && { echo "cleanup: $2 (pid $1) ignored SIGTERM: SIGKILL"; kill -9 "$1"; }
  wait "$1" 2> /dev/null
}
cleanup() {
  set +e
  if [ ${#pids[@]} -eq 3 ] && alive "${pids[1]}"; then
    jobs=$(timeout 10 squeue -h -o %A 2> /dev/null | sort -u)
    [ -n "$jobs" ] && timeout 10 scancel $jobs
    for _ in $(seq 50); do [ -z "$(timeout 5 squeue -h 2> /dev/null)" ] && break; sleep 0.2; done
  fi
  for ((k = ${#pids[@]} - 1; k >= 0; --k)); do stop "${pids[k]}" "${names[k]}"; done
  # A job step the daemons left (slurmstepd and the jobs work in $tmp, where the daemons and
  # sbatch were started): stopped by PID. Builtins only: a fork per process is slow here.
  for c in /proc/[0-9]*/cwd; do
    p=${c#/proc/}; p=${p%/cwd}
    [ "$c" -ef "$tmp" ] && [ "$p" != $$ ] && [ "$p" != "$BASHPID" ] || continue
    read -r _ _ st _ < "/proc/$p/stat" 2> /dev/null; [ "$st" = Z ] && continue
    read -r comm < "/proc/$p/comm" 2> /dev/null
    echo "cleanup: stopping left-over $comm (pid $p)"
    kill -9 "$p" 2> /dev/null
  done
  cd / && rm -rf "$tmp"
}
trap cleanup EXIT
trap 'exit 130' INT TERM
fail() { echo "FAIL: $*" >&2; exit 1; }
logs() { for f in "$tmp"/munge/log "$tmp"/slurmctld.log "$tmp"/slurmd.log; do [ -e "$f" ] && { echo "--- $f"; tail -n 8 "$f"; }; done; }
elapsed() { local ms=$(( ($(date +%s%N) - t_start) / 1000000 )); echo "$((ms / 1000)).$((ms % 1000 / 100)) s"; }
# A TCP port nothing listens on, other than $1.
free_port() {
  local p
  while :; do
    p=$((20000 + RANDOM % 40000))
    [ "$p" != "${1:-}" ] && ! (exec 3<> "/dev/tcp/127.0.0.1/$p") 2> /dev/null && { echo "$p"; return; }
  done
}

# munge: a fresh key, a daemon of our own on its own socket.
mkdir -m 755 "$tmp/munge"
dd if=/dev/urandom bs=1 count=1024 of="$tmp/munge/munge.key" status=none
chmod 400 "$tmp/munge/munge.key"
munged -F --socket="$tmp/munge/socket" --key-file="$tmp/munge/munge.key" --pid-file="$tmp/munge/pid" \
  --log-file="$tmp/munge/log" --seed-file="$tmp/munge/seed" 2> "$tmp/munge/stderr" &
pids+=($!); names+=(munged)
for _ in $(seq 50); do [ -S "$tmp/munge/socket" ] && break; sleep 0.1; done
[ -S "$tmp/munge/socket" ] || { logs; cat "$tmp/munge/stderr"; skip "munged did not start"; }

# slurm.conf: this machine as the only node, with the CPUs and memory slurmd finds.
host=$(hostname -s)
node=$(slurmd -C | head -n 1)
case $node in NodeName=*) ;; *) skip "slurmd -C printed no node line: $node" ;; esac
mkdir "$tmp/state" "$tmp/spool"
ctld_port=$(free_port); slurmd_port=$(free_port "$ctld_port")
cat > "$tmp/slurm.conf" <<CONF
ClusterName=cardantest
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$tmp/munge/socket
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool
SlurmctldPidFile=$tmp/slurmctld.pid
SlurmdPidFile=$tmp/slurmd.pid
SlurmctldLogFile=$tmp/slurmctld.log
SlurmdLogFile=$tmp/slurmd.log
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MpiDefault=none
ReturnToService=2
# Start jobs at once, and look at pending ones every second: by default a node back from DRAIN
# may wait up to a minute for the next pass.
SchedulerType=sched/builtin
SchedulerParameters=batch_sched_delay=0,sched_min_interval=0,sched_interval=1
$node NodeAddr=127.0.0.1 State=UNKNOWN
PartitionName=test Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF=$tmp/slurm.conf
cd "$tmp"
slurmctld -D -f "$SLURM_CONF" > "$tmp/slurmctld.stderr" 2>&1 &
pids+=($!); names+=(slurmctld)
slurmd -D -f "$SLURM_CONF" > "$tmp/slurmd.stderr" 2>&1 &
pids+=($!); names+=(slurmd)
state= why=
end=$((SECONDS + 20))
while [ "$state" != idle ]; do
  for k in 1 2; do alive "${pids[k]}" || why="${names[k]} exited: $(tail -n 3 "$tmp/${names[k]}.stderr")"; done
  [ -z "$why" ] && [ $SECONDS -ge $end ] && why="the node did not come up idle in 20 s (state '${state:-no answer}')"
  [ -n "$why" ] && { logs; skip "$why"; }
  state=$(timeout 3 sinfo -h -n "$host" -o %t 2> /dev/null || true)
  [ "$state" = idle ] || sleep 0.2
done
echo "cluster: $node, idle after $(elapsed)"

# The states of job ID (all its array tasks), e.g. "COMPLETED" or "CANCELLED COMPLETED".
states() { timeout 10 scontrol show job -o "$1" | grep -o 'JobState=[A-Z_]*' | cut -d= -f2 | sort -u | tr '\n' ' ' | sed 's/ $//'; }
# Waits until every task of job ID has ended; sets s to their states.
wait_done() {
  local end=$((SECONDS + 40))
  while [ $SECONDS -lt $end ]; do
    s=$(states "$1")
    [ -n "$s" ] || fail "no job $1"
    grep -qE 'PENDING|RUNNING|CONFIGURING|COMPLETING|SUSPENDED|REQUEUED' <<< "$s" || return 0
    sleep 0.2
  done
  logs; fail "job $1 still '$s' after 40 s"
}

# Sets array and merge to the job ids `cardan slurm --submit` printed into file $1.
job_ids() {
  array=$(sed -n 's/^cardan: slurm: array job \([0-9]*\) .*/\1/p' "$1")
  merge=$(sed -n 's/^cardan: slurm: merge job \([0-9]*\) .*/\1/p' "$1")
  [ -n "$array" ] && [ -n "$merge" ] || fail "no job ids in: $(cat "$1")"
}

scene=$src/scenes/kseries.toml
opts=(--set poincare.periods=60 --set poincare.transient=10)
"$cardan" sweep "$scene" "${opts[@]}" -q --out "$tmp/one.csv"

# 1. The sweep as 3 array tasks and a merge job.
timeout 60 "$cardan" slurm "$scene" --tasks 3 "${opts[@]}" --time 5 --out "$tmp/ok" --submit | tee "$tmp/submit"
job_ids "$tmp/submit"
wait_done "$merge"; [ "$s" = COMPLETED ] || { cat "$tmp"/ok/logs/*; fail "merge job $merge: $s"; }
[ "$(states "$array")" = COMPLETED ] || fail "array job $array: $(states "$array")"
timeout 10 scontrol show job -o "$array" | grep -o 'ArrayTaskId=[0-9]*' | sort | tr '\n' ' '; echo "of array job $array COMPLETED"
cmp "$tmp/one.csv" "$tmp/ok/sweep.csv"
echo "cluster: merge job $merge COMPLETED; ok/sweep.csv = one-machine sweep ($(wc -l < "$tmp/one.csv") lines), $(elapsed)"

# 2. Shard 2 cancelled before it runs (the node drained while we do it): no merge.
timeout 10 scontrol update NodeName="$host" State=DRAIN Reason=cardan-test
timeout 60 "$cardan" slurm "$scene" --tasks 3 "${opts[@]}" --time 5 --out "$tmp/cut" --submit > "$tmp/submit"
job_ids "$tmp/submit"
timeout 10 scancel "${array}_2"
timeout 10 scontrol update NodeName="$host" State=RESUME
wait_done "$array"
# A pending task cancelled leaves the array (or stays as CANCELLED): 1 and 3 alone complete.
ran=$(timeout 10 scontrol show job -o "$array" | grep 'JobState=COMPLETED' | grep -o 'ArrayTaskId=[0-9]*' | cut -d= -f2 | sort -n | tr '\n' ' ')
echo "cluster: array job $array with task 2 cancelled: tasks ${ran}COMPLETED, $(elapsed)"
[ "$ran" = "1 3 " ] || fail "expected tasks 1 and 3 alone to complete: $(scontrol show job -o "$array")"
reason=
for _ in $(seq 50); do
  reason=$(timeout 10 scontrol show job -o "$merge" | grep -o 'Reason=[A-Za-z_]*' | cut -d= -f2)
  [ "$reason" = DependencyNeverSatisfied ] && break
  sleep 0.2
done
echo "cluster: merge job $merge: $(states "$merge") ($reason)"
[ "$(states "$merge")" = PENDING ] && [ "$reason" = DependencyNeverSatisfied ] || fail "merge job $merge ran or left"
[ ! -e "$tmp/cut/sweep.csv" ] || fail "a merged file without shard 2"
[ ! -e "$tmp/cut/parts/sweep.shard-2-of-3.csv" ] || fail "the cancelled task wrote its part"
if "$cardan" merge "$tmp/cut/by-hand.csv" "$tmp"/cut/parts/*.csv 2> "$tmp/err"; then fail "merge accepted parts 1 and 3 alone"; fi
echo "cluster: merge by hand of parts 1 and 3 fails: $(cat "$tmp/err")"
[ ! -e "$tmp/cut/by-hand.csv" ] || fail "the failed merge wrote its output"

# 3. Only task 2 again, then the merge after it.
timeout 10 scancel "$merge"
again=$(timeout 10 sbatch --parsable --array=2 "$tmp/cut/sweep.array.sbatch")
merge=$(timeout 10 sbatch --parsable --dependency=afterok:"$again" "$tmp/cut/sweep.merge.sbatch")
wait_done "$merge"; [ "$s" = COMPLETED ] || { cat "$tmp"/cut/logs/*; fail "merge job $merge: $s"; }
echo "cluster: task 2 rerun as job $again: $(states "$again"); merge job $merge: $s, $(elapsed)"
cmp "$tmp/one.csv" "$tmp/cut/sweep.csv"
echo "cluster: cut/sweep.csv = one-machine sweep after rerunning shard 2, $(elapsed)"

# 4. A scan of the k-series plane (12 cells, 20 periods each) as 3 array tasks and a merge job.
scan_scene=$src/scenes/kseries_scan.toml
scan_opts=(--set scan.periods=20 --set 'scan.x={key="model.link[*].stiffness", values=[33.0, 35.005, 37.5]}'
           --set 'scan.y={key="initial.phi[1]", values=[0.001, 0.1, 0.2, 0.3]}')
"$cardan" scan "$scan_scene" "${scan_opts[@]}" -q --out "$tmp/one_scan.csv"
timeout 60 "$cardan" slurm "$scan_scene" --command scan --tasks 3 "${scan_opts[@]}" --time 5 --out "$tmp/scan" --submit \
  | tee "$tmp/submit"
job_ids "$tmp/submit"
wait_done "$merge"; [ "$s" = COMPLETED ] || { cat "$tmp"/scan/logs/*; fail "scan merge job $merge: $s"; }
[ "$(states "$array")" = COMPLETED ] || fail "scan array job $array: $(states "$array")"
cmp "$tmp/one_scan.csv" "$tmp/scan/scan.csv"
echo "cluster: scan merge job $merge COMPLETED; scan/scan.csv = one-machine scan ($(grep -vc '^#' "$tmp/one_scan.csv") lines of cells and header), $(elapsed)"

# 5. The attractors of scenes/basins.toml's plane (8 x 8 starts) as 3 array tasks and a merge job
# (`cardan attractors --merge`, which identifies every shard's starts together).
basin_scene=$src/scenes/basins.toml
basin_opts=(--set scan.x.count=8 --set scan.y.count=8)
"$cardan" attractors "$basin_scene" "${basin_opts[@]}" -q --json "$tmp/one_attractors.json"
timeout 60 "$cardan" slurm "$basin_scene" --command attractors --tasks 3 "${basin_opts[@]}" --time 5 --out "$tmp/basins" \
  --submit | tee "$tmp/submit"
job_ids "$tmp/submit"
wait_done "$merge"; [ "$s" = COMPLETED ] || { cat "$tmp"/basins/logs/*; fail "attractors merge job $merge: $s"; }
[ "$(states "$array")" = COMPLETED ] || fail "attractors array job $array: $(states "$array")"
cmp "$tmp/one_attractors.json" "$tmp/basins/attractors.json"
echo "cluster: attractors merge job $merge COMPLETED; basins/attractors.json = one-machine attractors ($(grep -c '"kind"' "$tmp/one_attractors.json") attractors), $(elapsed)"
