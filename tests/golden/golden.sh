#!/bin/bash
# Golden image tests: each scene of scenes/ (and scenes/hard/) rendered small and compared with
# tests/golden/<name>.hashes (a `cardan check` hash library).
#
#   tests/golden/golden.sh CARDAN check NAME [WORK_DIR]   one scene (what ctest runs)
#   tests/golden/golden.sh CARDAN bless NAME              rewrite that scene's library
#   tests/golden/golden.sh CARDAN add NAME                add this machine's pixels as alternates
#   tests/golden/golden.sh CARDAN list                    the names
#
# Sizes, frame counts and periods are cut down with --set so that all of them take well under a
# minute; scenes without [[output]] get a small animation and a figure. kseries_scan's (and
# kseries_point_mass_scan's) scanmap is replaced by one that computes its (cut-down) scan instead
# of reading its scan.csv; basins_movie's movie is two frames of 4 x 4 starts. Excluded:
# scenes/hard/zero_inertia_link2.toml, whose runs must stop (singular mass matrix) by design.
set -euo pipefail

cardan=$1
mode=$2
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)

# A 96x72 animation of 3 frames (t = 0, 0.5, 1 s) and a 240x160 figure of `kind`.
added_outputs() {
  local kind=$1
  echo "output=[{name=\"golden\", kind=\"animation\", width=96, height=72, fps=2, t_end=1.0}, {name=\"fig\", kind=\"$kind\", width=240, height=160, dpi=72}]"
}

# Scene file and --set overrides of NAME, one per line after the file.
scene_args() {
  case $1 in
    double) printf '%s\n' scenes/double.toml simulation.t_end=2 \
      'output[0].width=96' 'output[0].height=72' 'output[0].fps=2' 'output[0].t_end=1.0' ;;
    swing) printf '%s\n' scenes/swing.toml simulation.t_end=2 \
      'output[0].width=96' 'output[0].height=72' 'output[0].fps=2' 'output[0].t_end=1.0' \
      'output[1].width=64' 'output[1].height=64' 'output[1].fps=2' 'output[1].t_end=1.0' ;;
    double_overlay) printf '%s\n' scenes/double_overlay.toml simulation.t_end=10 \
      'output[0].width=240' 'output[0].height=136' 'output[0].fps=2' 'output[0].t_start=9.0' 'output[0].t_end=10.0' ;;
    single) printf '%s\n' scenes/single.toml simulation.t_end=4 "$(added_outputs timeseries)" ;;
    kseries) printf '%s\n' scenes/kseries.toml simulation.t_end=4 poincare.periods=40 poincare.transient=5 \
      'sweep.values=[33.0, 36.0]' 'output[0].width=300' 'output[0].height=200' 'output[0].dpi=30' \
      'output[0].indicator_periods=40' ;;
    kseries_point_mass) printf '%s\n' scenes/kseries_point_mass.toml simulation.t_end=4 poincare.periods=40 poincare.transient=5 \
      'sweep.values=[33.0, 36.0]' 'output[0].width=300' 'output[0].height=200' 'output[0].dpi=30' \
      'output[0].indicator_periods=40' ;;
    paper_fig2) printf '%s\n' scenes/paper_fig2.toml simulation.t_end=20 poincare.periods=40 poincare.transient=5 \
      'output[0].width=330' 'output[0].height=100' 'output[0].dpi=30' ;;
    paper_fig4) printf '%s\n' scenes/paper_fig4.toml simulation.t_end=20 poincare.periods=40 poincare.transient=5 \
      'output[0].width=300' 'output[0].height=220' 'output[0].dpi=30' ;;
    kseries_scan) printf '%s\n' scenes/kseries_scan.toml scan.periods=60 \
      'scan.x={key="model.link[*].stiffness", values=[33.0, 35.0, 37.0]}' \
      'scan.y={key="initial.phi[1]", values=[0.001, 0.1, 0.2, 0.3]}' \
      'output=[{name="scanmap", kind="scanmap", width=300, height=200, dpi=60, markers=[[35.0, 0.1]]}]' ;;
    kseries_point_mass_scan) printf '%s\n' scenes/kseries_point_mass_scan.toml scan.periods=60 \
      'scan.x={key="model.link[*].stiffness", values=[33.0, 35.0, 37.0]}' \
      'scan.y={key="initial.phi[1]", values=[0.001, 0.1, 0.2, 0.3]}' \
      'output=[{name="scanmap", kind="scanmap", width=300, height=200, dpi=60, markers=[[35.0, 0.1]]}]' ;;
    basins_movie) printf '%s\n' scenes/basins_movie.toml 'scan.x.count=4' 'scan.y.count=4' \
      'output=[{name="omega", kind="basins", movie={key="model.omega", values=[1.16, 1.24]}, width=240, height=200, dpi=60}]' ;;
    chaotic_double) printf '%s\n' scenes/hard/chaotic_double.toml simulation.t_end=4 "$(added_outputs timeseries)" ;;
    fast_drive) printf '%s\n' scenes/hard/fast_drive.toml simulation.t_end=1 "$(added_outputs timeseries)" ;;
    long_single) printf '%s\n' scenes/hard/long_single.toml simulation.t_end=125.66370614359172 \
      poincare.periods=10 "$(added_outputs poincare)" ;;
    near_gimbal_lock) printf '%s\n' scenes/hard/near_gimbal_lock.toml simulation.t_end=2 "$(added_outputs timeseries)" ;;
    past_pi) printf '%s\n' scenes/hard/past_pi.toml simulation.t_end=2 "$(added_outputs timeseries)" ;;
    stiff_joint) printf '%s\n' scenes/hard/stiff_joint.toml simulation.t_end=1 "$(added_outputs timeseries)" ;;
    *) echo "golden.sh: unknown golden scene '$1' (see: golden.sh CARDAN list)" >&2; exit 2 ;;
  esac
}

names="double swing double_overlay single kseries kseries_scan kseries_point_mass kseries_point_mass_scan basins_movie paper_fig2 paper_fig4 chaotic_double fast_drive long_single near_gimbal_lock past_pi stiff_joint"

if [ "$mode" = list ]; then
  echo $names
  exit 0
fi

name=$3
mapfile -t lines < <(scene_args "$name")
scene=$root/${lines[0]}
sets=()
for s in "${lines[@]:1}"; do sets+=(--set "$s"); done
library=$here/$name.hashes

case $mode in
  check)
    work=${4:-$(mktemp -d)}
    rm -rf "$work/out"
    mkdir -p "$work"
    # Strict by default: any pixel change of the project's own renders is a failure. On a machine whose
    # llvmpipe rounds differently, CARDAN_GOLDEN_TOLERANCE=N accepts phash distances <= N as near,
    # or bless.sh --add adds that machine's pixels as alternate baselines.
    if [ -n "${CARDAN_GOLDEN_TOLERANCE:-}" ]; then mode_args=(--tolerance "$CARDAN_GOLDEN_TOLERANCE"); else mode_args=(--strict); fi
    exec "$cardan" check "$scene" "${sets[@]}" --hashes "$library" --out "$work/out" --threads 2 --quiet "${mode_args[@]}" ;;
  bless | add)
    work=$(mktemp -d)
    flag=--write-hashes
    [ "$mode" = add ] && flag=--add-hashes
    "$cardan" render "$scene" "${sets[@]}" --out "$work" --threads 2 --quiet $flag "$library"
    rm -rf "$work"
    echo "golden: blessed $library" ;;
  *) echo "golden.sh: mode must be check, bless, add or list" >&2; exit 2 ;;
esac
