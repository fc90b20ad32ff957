#!/usr/bin/env bash
# The module graph, read from the include lines of include/ and source/:
# every #include <perideal/M/...> in module X must name X itself or one of
# the modules X may use. The same table is in CMakeLists.txt (where it
# makes a forbidden include fail to build) and in README ("Modules").
# Usage: check_includes.sh SOURCE_DIR
set -u
top="$1"
declare -A allowed=(
  [base]=""
  [geometry]="base"
  [materials]="base"
  [damage]="base"
  [time_integration]="base"
  [pd]="base geometry materials damage time_integration"
  [fem]="base geometry materials time_integration"
  [coupling]="base geometry materials damage time_integration pd fem"
  [io]="base time_integration"
  [app]="base geometry materials damage time_integration pd fem coupling io"
)
status=0
n_lines=0
for dir in "$top"/include/perideal/* "$top"/source/*; do
  [[ -d $dir ]] || continue
  module=$(basename "$dir")
  if [[ -z ${allowed[$module]+set} ]]; then
    echo "FAILED: folder $dir is not a module of the graph"; status=1; continue
  fi
  while IFS=: read -r file line text; do
    n_lines=$((n_lines + 1))
    target=$(sed -E 's@.*#include <perideal/([a-z_]+)/.*@\1@' <<<"$text")
    [[ $target == "$module" ]] && continue
    ok=0
    for m in ${allowed[$module]}; do [[ $m == "$target" ]] && ok=1; done
    if [[ $ok -eq 0 ]]; then
      echo "FAILED: $file:$line: module '$module' includes '$target' ($text)"
      status=1
    fi
  done < <(grep -rnH -E '^[[:space:]]*#[[:space:]]*include[[:space:]]*<perideal/[a-z_]+/' "$dir")
done
# The rules of the issue, stated as such, in case the table above drifts.
for rule in "materials pd" "materials fem" "damage pd" "damage fem" "pd fem" "fem pd" \
            "base io" "geometry io" "materials io" "damage io" "time_integration io" "pd io" "fem io" \
            "pd coupling" "fem coupling" "coupling io"; do
  set -- $rule
  for m in ${allowed[$1]}; do
    [[ $m == "$2" ]] && { echo "FAILED: the table lets $1 include $2"; status=1; }
  done
done
if [[ $n_lines -lt 50 ]]; then
  echo "FAILED: only $n_lines include lines found under $top"; status=1
fi
[[ $status -eq 0 ]] && echo "module includes: OK ($n_lines include lines checked)"
exit $status
