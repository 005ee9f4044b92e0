#!/bin/bash
# `cardan sweep` writes the same bytes whatever CARDAN_LANES (1, 2, 4) and --threads: a single
# hooke link with damping, the double gimbal link, a 3-link hooke chain. Width 4 needs AVX2: on a
# CPU without it, widths 1 and 2 are compared and the test is skipped (exit 77) with a message.
# Usage: ensemble_cli_test.sh CARDAN
set -u
cardan=$1
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT

scene() {  # scene NAME KINEMATICS LINKS DAMPING
  local name=$1 kin=$2 links=$3 damping=$4 phi="" theta="" i
  {
    printf '[scene]\nname = "%s"\n[model]\nkinematics = "%s"\nomega = 0.8\n' "$name" "$kin"
    for ((i = 0; i < links; ++i)); do
      printf '[[model.link]]\nmass = 1.0\nlength = 1.0\ncom = 0.5\ninertia = [0.02, 0.03, 0.01]\n'
      printf 'stiffness = 1.5\ndamping = %s\n' "$damping"
      phi+="${phi:+, }0.3"; theta+="${theta:+, }0.$((i + 1))"
    done
    printf '[initial]\nphi = [%s]\ntheta = [%s]\n' "$phi" "$theta"
    printf '[integrator]\nrtol = 1e-9\natol = 1e-9\n[poincare]\nperiods = 40\ntransient = 5\n'
    printf '[sweep]\nkey = "model.link[*].stiffness"\nvalues = [0.7, 1.0, 1.4, 1.9, 2.5, 3.2, 4.0]\n'
  } > "$dir/$name.toml"
}
scene single_hooke hooke 1 0.05
scene double gimbal 2 0.0
scene triple_hooke hooke 3 0.02

widths="1 2 4"
if ! CARDAN_LANES=4 "$cardan" sweep "$dir/double.toml" --out "$dir/probe.csv" -q 2> "$dir/probe.err"; then
  if grep -q "AVX2" "$dir/probe.err"; then
    widths="1 2"
  else
    cat "$dir/probe.err"
    exit 1
  fi
fi

status=0
for name in single_hooke double triple_hooke; do
  CARDAN_LANES=1 "$cardan" sweep "$dir/$name.toml" --threads 1 --out "$dir/$name.ref.csv" -q || { echo "FAIL $name: width 1"; exit 1; }
  for w in $widths; do
    for threads in 1 2 3; do
      out="$dir/$name.w$w.t$threads.csv"
      CARDAN_LANES=$w "$cardan" sweep "$dir/$name.toml" --threads $threads --out "$out" -q || { echo "FAIL $name: width $w"; status=1; continue; }
      if cmp -s "$dir/$name.ref.csv" "$out"; then
        echo "ok $name: $w lanes, $threads threads: $(wc -l < "$out") lines, the bytes of width 1"
      else
        echo "FAIL $name: $w lanes, $threads threads differ from width 1"
        cmp "$dir/$name.ref.csv" "$out" | head -3
        status=1
      fi
    done
  done
done
if ! CARDAN_LANES=3 "$cardan" sweep "$dir/double.toml" --out "$dir/bad.csv" -q 2> "$dir/bad.err" && grep -q "CARDAN_LANES=3" "$dir/bad.err"; then
  echo "ok CARDAN_LANES=3 refused: $(head -1 "$dir/bad.err")"
else
  echo "FAIL CARDAN_LANES=3 was not refused with its name"
  status=1
fi
[ $status -ne 0 ] && exit $status
if [ "$widths" = "1 2" ]; then
  echo "SKIP width 4: this CPU has no AVX2 (widths 1 and 2 agree)"
  exit 77
fi
exit 0
