#!/bin/bash
# The AVX2 units (built with -mavx2) must give no other unit their code: every function they
# define has internal linkage but the factories named new_*_avx2. A weak (inline, template)
# function they emitted with external linkage could be the copy the linker keeps for every
# caller, and would then run AVX instructions on CPUs without them.
# Usage: lanes_symbols_test.sh OBJECT...
set -u
status=0
for object in "$@"; do
  # Symbol table rows: Num Value Size Type Bind Vis Ndx Name; functions not local to the unit.
  leaks=$(readelf -sW "$object" | awk '$4 == "FUNC" && $5 != "LOCAL" && $7 != "UND" {print $8}' |
          c++filt | grep -v -E '^cardan::detail::new_[a-z_]+_avx2\(' || true)
  if [ -n "$leaks" ]; then
    echo "FAIL $object defines functions other units can link to:"
    echo "$leaks" | sed 's/^/  /'
    status=1
  else
    echo "ok $object: $(readelf -sW "$object" | awk '$4 == "FUNC" && $5 != "LOCAL" && $7 != "UND"' | wc -l) exported function(s), all factories"
  fi
done
exit $status
