#!/usr/bin/env bash
# The build itself refuses a forbidden include: each module is compiled
# against build/module_includes/MODULE, which holds only the modules it may
# use. Preprocess a file in that tree: an allowed include must resolve, a
# forbidden one must not.
# Usage: forbidden_include.sh CXX MODULE_INCLUDES -I... (deal.II, Eigen)
set -u
cxx="$1"; views="$2"; shift 2
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
status=0
check() { # module header expect
  printf '#include <perideal/%s>\n' "$2" > "$work/t.cc"
  if "$cxx" -std=c++17 -E -I "$views/$1" "${flags[@]}" "$work/t.cc" -o /dev/null 2>"$work/err"; then got=ok; else got=fail; fi
  if [[ $got != "$3" ]]; then
    echo "FAILED: module $1 including $2: expected $3, got $got"; head -3 "$work/err"; status=1
  elif [[ $got == fail ]] && ! grep -q "No such file" "$work/err"; then
    echo "FAILED: module $1 including $2 failed for another reason:"; head -3 "$work/err"; status=1
  fi
}
flags=("$@")
check pd pd/pd_region.h ok
check pd fem/fe_region.h fail
check fem fem/fe_region.h ok
check fem pd/pd_region.h fail
check materials materials/material_parameters.h ok
check materials pd/node_set.h fail
check damage damage/bond_failure.h ok
check damage pd/correspondence_model.h fail
check damage fem/internal_force.h fail
check pd io/result_tables.h fail
check fem io/field_writer.h fail
check time_integration io/csv_file.h fail
check io io/field_writer.h ok
check io pd/pd_region.h fail
[[ $status -eq 0 ]] && echo "forbidden includes fail to build: OK (14 cases)"
exit $status
