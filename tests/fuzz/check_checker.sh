#!/usr/bin/env bash
# The fuzz test must be able to fail: run prm_mutations.py on stand-ins for
# perideal that crash, hang, print two lines, or print a line that names
# nothing, and check that it reports each (and passes the real program on
# a few cases).
# The stand-ins run through fork_runner --exec, so that its reports of
# signals, time-outs and exit codes are checked too.
# Usage: check_checker.sh PRM_MUTATIONS_PY FORK_RUNNER PERIDEAL PRM_DIR
set -u
fuzz="$1"; runner="$2"; exe="$3"; prm_dir="$4"
work=$(mktemp -d); cd "$work"
status=0
fake() { # NAME BODY: a stand-in that asks the real program for the parameter list
  cat >"$1" <<SH
#!/usr/bin/env bash
[[ "\$1" == --print-parameters ]] && exec "$exe" --print-parameters
$2
SH
  chmod +x "$1"
}
fake segfault 'kill -SEGV $$'
fake hang 'sleep 30'
fake two_lines 'echo "perideal: error in x: parameter '"'"'Material/Density'"'"': bad" >&2; echo "more" >&2; exit 1'
fake nameless 'echo "perideal: error: something went wrong" >&2; exit 1'
fake exit_code_4 'exit 4'
for case in "segfault:killed by signal 11" "hang:no end within the time bound" \
            "two_lines:2 lines on stderr" "nameless:names no parameter" "exit_code_4:exit code 4"; do
  name=${case%%:*}; reason=${case#*:}
  /usr/bin/python3 "$fuzz" "$runner" ./$name "$prm_dir" --exec --cases 3 --timeout 2 >out 2>&1
  code=$?
  if [[ $code -ne 1 ]] || ! grep -q "$reason" out; then
    echo "FAILED: the fuzz test passed '$name' (exit code $code) or did not say '$reason':"
    cat out; status=1
  else
    echo "$name: caught ($reason)"
  fi
done
/usr/bin/python3 "$fuzz" "$runner" "$exe" "$prm_dir" --cases 4 >out 2>&1 || { echo "FAILED: the real program fails 4 cases:"; cat out; status=1; }
cd /; rm -rf "$work"
exit $status
