# Sourced by the shell tests: prm_overrides 'Section/Entry=value' ... prints
# one subsection block per override, to follow an "include BASE" line (a
# later 'set' wins).
prm_overrides() {
  local kv path value parts n k
  for kv in "$@"; do
    path="${kv%%=*}" value="${kv#*=}"
    IFS=/ read -ra parts <<<"$path"
    n=${#parts[@]}
    for ((k = 0; k < n - 1; ++k)); do echo "subsection ${parts[k]}"; done
    echo "  set ${parts[n-1]} = $value"
    for ((k = 0; k < n - 1; ++k)); do echo "end"; done
  done
}
