#!/usr/bin/env bash
# Wall time of a coupled scene against its all-PD counterpart, same machine,
# same threads, output as in the shipped files, and the coupled step broken
# into PD, FE, coupling transfer and output (from perideal's timing table).
# Each scene runs RUNS times in turn (coupled, all-PD, coupled, ...); the
# medians are printed. Not a test.
# Usage: benchmarks/coupled_vs_all_pd.sh [short|long] [RUNS]
#   short: prm/coupled_notched_bar.prm      vs prm/notched_bar_low_rate.prm
#   long:  prm/coupled_long_notched_bar.prm vs prm/long_notched_bar.prm
set -euo pipefail
top=$(cd "$(dirname "$0")/.." && pwd)
exe="$top/build/perideal"
case "${1:-short}" in
  short) coupled=coupled_notched_bar; all_pd=notched_bar_low_rate ;;
  long) coupled=coupled_long_notched_bar; all_pd=long_notched_bar ;;
  *) echo "usage: $0 [short|long] [RUNS]"; exit 1 ;;
esac
runs="${2:-3}"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
for ((r = 1; r <= runs; ++r)); do
  for scene in "$coupled" "$all_pd"; do
    start=$EPOCHREALTIME
    "$exe" "$top/prm/$scene.prm" >"$scene.$r.log"
    echo "$scene $start $EPOCHREALTIME" >>times
  done
done
python3 - "$coupled" "$all_pd" "$runs" <<'PY'
import re, statistics, sys
coupled, all_pd, runs = sys.argv[1], sys.argv[2], int(sys.argv[3])
t = {}
for line in open("times"):
    name, a, b = line.split()
    t.setdefault(name, []).append(round(float(b) - float(a), 2))
mc, mp = statistics.median(t[coupled]), statistics.median(t[all_pd])
print(f"{coupled}: median wall {mc:.2f} s of {runs} runs {t[coupled]}")
print(f"{all_pd}: median wall {mp:.2f} s of {runs} runs {t[all_pd]}")
print(f"coupled / all-PD wall time: {mc / mp:.3f}")
# Breakdown of the coupled run (the last one): sections summed by part.
parts = {}
for line in open(f"{coupled}.{runs}.log"):
    m = re.match(r"\| (\S[^|]*?)\s+\|\s+\d+ \|\s+([\d.]+)s", line)
    if m:
        name, s = m.group(1), float(m.group(2))
        part = ("PD" if name.startswith("pd:") else "FE" if name.startswith("fe:")
                else "coupling transfer" if name.startswith("coupling:")
                else name)
        parts[part] = parts.get(part, 0) + s
total = sum(parts.values())
print("coupled breakdown (timed sections, last run):")
for k, s in sorted(parts.items(), key=lambda x: -x[1]):
    print(f"  {k:20s} {s:8.2f} s  {100 * s / total:5.1f}%")
step = sum(s for k, s in parts.items() if k in ("PD", "FE", "coupling transfer"))
print(f"  coupling transfer / step (PD + FE + transfer): "
      f"{100 * parts.get('coupling transfer', 0) / step:.1f}%")
PY
