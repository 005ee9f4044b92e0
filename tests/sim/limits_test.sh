#!/usr/bin/env bash
# Refused up front, end to end: what could not finish stops cardan at load with exit 1 and a
# message naming the file, the key and why, before any output exists. Small limits are set with
# ulimit -v, so nothing here allocates much.
#   limits_test.sh CARDAN SOURCE_DIR
set -uo pipefail
cardan=$1; src=$2
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
cd "$tmp"
fail() { echo "limits_test: FAIL: $*" >&2; exit 1; }
# expect STATUS PATTERN CMD...: runs CMD, checks its exit status and that stderr matches PATTERN.
expect() {
  local want=$1 pattern=$2; shift 2
  "$@" > out.txt 2> err.txt; local rc=$?
  [ "$rc" -eq "$want" ] || fail "exit $rc, not $want: $* : $(cat err.txt)"
  grep -Eq -- "$pattern" err.txt || fail "no /$pattern/ in the message of: $* : $(cat err.txt)"
  echo "  ok  exit $rc  $(grep -E -- "$pattern" err.txt | head -1 | cut -c1-150)"
}
# limited KIB CMD...: CMD with its address space limited to KIB KiB (ulimit -v).
limited() { local kib=$1; shift; ( ulimit -v "$kib"; "$@" ); }

echo "memory: half of the least of free memory, ulimit -v and the cgroup's limit"
# 1e8 samples of the double link are 6.9 GB: more than half of what 4 GB of address space leaves.
expect 1 "simulation.sample_dt: asks for 100000001 samples .* more than half of the [0-9]+ MiB of address space this process has left under its limit of 3907 MiB \(ulimit -v\)" \
  limited 4000000 "$cardan" simulate "$src/scenes/double.toml" -q --set simulation.sample_dt=2e-6 --csv x.csv
[ -e x.csv ] && fail "a refused run wrote its output"

echo "steps: a run the step budget cannot finish is refused at load, naming its keys"
k=(-q --set poincare.periods=30 --set poincare.transient=5)
# 30 periods at omega = 1e-6 are 3.5e7 swings of 5.45 s: it would run ~25 minutes before the budget.
expect 1 "^cardan: error: --set poincare.periods=30: poincare.periods: the map of 30 drive periods .*\(model.omega = 1e-06 rad/s, at --set model.omega=1e-6\).*more than integrator.max_steps = 100000000. Raise integrator.max_steps, or ask for fewer poincare.periods" \
  timeout 20 "$cardan" sweep "$src/scenes/kseries.toml" "${k[@]}" --set model.omega=1e-6 --out slow.csv
# One period beyond the budget: model.omega is the cause, the periods are named too.
expect 1 "^cardan: error: --set model.omega=1e-9: model.omega: one drive period .* of the map's 30 \(poincare.periods = 30, at --set poincare.periods=30\)" \
  timeout 20 "$cardan" sweep "$src/scenes/kseries.toml" "${k[@]}" --set model.omega=1e-9 --out slow.csv
expect 1 "simulation.t_end: the run lasts 1e\+09 s: at least .* steps .*Raise integrator.max_steps, or shorten simulation.t_end" \
  timeout 20 "$cardan" simulate "$src/scenes/double.toml" -q --set simulation.t_end=1e9 --set simulation.sample_dt=1e6 --csv long.csv
ls | grep -Eq 'slow.csv|long.csv' && fail "a refused run wrote its output: $(ls)"

echo "mass matrix: a chain double precision cannot factor is refused at its key"
for L in 1e6 1e20 1e150; do
  expect 1 "^cardan: error: --set model.link\[0\].length=$L: model.link\[0\].length: link 1 turns about its joint with at least .* kg m\^2 in any configuration, link 2 with at most 0.128 kg m\^2: .*singular mass matrix. The cause: link 1's length" \
    "$cardan" simulate "$src/scenes/swing.toml" -q --set "model.link[0].length=$L" --set simulation.t_end=0.1 --csv cyl.csv
done
[ -e cyl.csv ] && fail "a refused run wrote its output"
# 3e4 m is inside the bounds, but no state of it factors: the run stops at t = 0 with the cause.
expect 1 "^cardan: error: numerical trouble at t = 0 s, link 2: singular mass matrix: the pivot of phi_2 .* is below 1e-10 of the largest diagonal entry" \
  "$cardan" simulate "$src/scenes/swing.toml" -q --set "model.link[0].length=3e4" --set simulation.t_end=0.1 --csv cyl.csv
grep -q "hint: the chain's inertias span more than double precision resolves: link 1 (mass 1 kg, length 3e+04 m" err.txt ||
  fail "no hint naming link 1: $(cat err.txt)"

if "$cardan" help render > /dev/null 2>&1; then  # a build without GL has no render
  echo "frame buffers: an animation the memory budget cannot hold is refused before any folder exists"
  r=(render "$src/scenes/swing.toml" -q --only swing --out out --set 'output[0].t_end=0')
  # 16384 x 16384 with 4 samples: about 18 GiB of frame buffers, against 2 GB of address space.
  expect 1 "swing.toml:[0-9]+: output\[0\].width, height: 16384 x 16384 px with samples = 4 needs about [0-9]+ MiB of frame buffers .*more than half of the [0-9]+ MiB of address space .*\(ulimit -v\): lower width and height \(about [0-9]+ x [0-9]+ fits with samples = 1\)" \
    limited 2000000 "$cardan" "${r[@]}" --set 'output[0].width=16384' --set 'output[0].height=16384'
  [ -e out ] && fail "a refused render created $(find out)"
  # Where one sample would fit, samples is the key: 5600 x 5600 needs about 2.2 GiB with 4 samples,
  # 1.1 GiB with one, against half of what 4 GB of address space leaves beside the GL's own.
  expect 1 "output\[0\].samples: 5600 x 5600 px with samples = 4 .*lower samples \(samples = 1 needs about [0-9]+ MiB\)" \
    limited 4000000 "$cardan" "${r[@]}" --set 'output[0].width=5600' --set 'output[0].height=5600'
  [ -e out ] && fail "a refused render created $(find out)"
  # A frame that fits renders under the same limit.
  limited 2000000 "$cardan" "${r[@]}" --set 'output[0].width=320' --set 'output[0].height=240' ||
    fail "a 320 x 240 frame under ulimit -v 2000000"
  [ -s out/swing/swing/frame_000000.png ] || fail "no frame: $(find out)"
  echo "  ok  320 x 240 renders under the same limit"
fi
echo "limits_test: ok"
