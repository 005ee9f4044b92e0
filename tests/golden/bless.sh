#!/bin/bash
# Re-bless the golden hash libraries (tests/golden/*.hashes) with the cardan of a build folder:
#   tests/golden/bless.sh [--add] BUILD_DIR [NAME...]      (default: every golden scene)
# Run it when a change is meant to move pixels, look at the renders first (cardan render with the
# same --set, see golden.sh), then commit the .hashes files; `git diff` shows which outputs moved.
# --add keeps the existing baselines and adds this machine's pixels as alternates (another CPU or
# Mesa whose llvmpipe rounds differently), instead of replacing them.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
mode=bless
if [ "${1:-}" = --add ]; then mode=add; shift; fi
build=${1:?usage: tests/golden/bless.sh BUILD_DIR [NAME...]}
cardan=$(cd "$build" && pwd)/cardan
[ -x "$cardan" ] || { echo "bless.sh: no cardan executable in $build" >&2; exit 2; }
shift
names=("$@")
[ ${#names[@]} -gt 0 ] || read -r -a names <<< "$("$here/golden.sh" "$cardan" list)"
for n in "${names[@]}"; do "$here/golden.sh" "$cardan" $mode "$n"; done
