#!/usr/bin/env bash
# Runs perideal on a bad input file and checks that it stops before any
# simulation with exit code 1 and one message containing the text given on
# the file's first line ("# expect: TEXT"), and that no output directory
# was created.
set -u
exe="$1"; prm="$2"
expect="${3:-$(sed -n '1s/^# expect: //p' "$prm" 2>/dev/null)}"
[[ -n "$expect" ]] || { echo "$prm: first line must be '# expect: TEXT'"; exit 2; }
work=$(mktemp -d)
cd "$work"
"$exe" "$prm" >stdout 2>stderr
code=$?
status=0
if [[ $code -ne 1 ]]; then
  echo "expected exit code 1, got $code"; status=1
fi
if ! grep -qF -- "$expect" stderr; then
  echo "expected the message to contain: $expect"; status=1
fi
if [[ $(grep -c . stderr) -ne 1 ]]; then
  echo "expected exactly one line on stderr"; status=1
fi
if [[ -e bad_output ]]; then
  echo "an output directory was created for a rejected input"; status=1
fi
echo "--- stderr:"; cat stderr
cd / && rm -rf "$work"
exit $status
