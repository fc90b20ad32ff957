"""The notched bar at 0.35 L (prm/notched_bar_low_rate.prm), checked from
the files the run wrote (statistics.csv and the HDF5 fields):

- no broken bond at t = 0;
- at 15 us the crack (nodes with damage above 1/2, as on the faces of a
  through crack) lies within one horizon of the notch plane x = 0, and no
  node beyond a tenth of the bar length (25.4 mm) has lost a bond;
- at 25 us statistics.csv counts exactly two fragments, every node with
  damage above 1/2 is still within a horizon of the notch plane, and the
  field "fragment" puts the nodes of the two end faces in the two different
  fragments (1 and 2), every end-face node in the fragment of its end.

The horizon is 3.015 x 2.566 mm (the prm file); the field files give the
nodes at their reference positions.
"""
import csv
import re
import sys

import h5py
import numpy as np

HORIZON = 3.015 * 2.566e-3


def field(directory, time, quantity="damage"):
    # A frame's XDMF grid names the file of its nodes (that of the first
    # frame with this geometry) and the file of its fields.
    text = open(directory + "/pd_fields.xdmf").read()
    grids = []
    for grid in text.split('<Grid Name="mesh"')[1:]:
        t = re.search(r'<Time Value="([^"]+)"/>', grid).group(1)
        nodes = re.search(r'([\w.-]+\.h5):/nodes', grid).group(1)
        fields = re.search(r'([\w.-]+\.h5):/' + quantity + r'\b', grid).group(1)
        grids.append((t, nodes, fields))
    t, nodes, fields = min(grids, key=lambda g: abs(float(g[0]) - time))
    assert abs(float(t) - time) < 1e-9, "no field frame at t = %g" % time
    with h5py.File(directory + "/" + nodes, "r") as h5:
        x = np.asarray(h5["nodes"])
    with h5py.File(directory + "/" + fields, "r") as h5:
        return x, np.asarray(h5[quantity])[:, 0]


def main():
    directory = sys.argv[1]
    rows = list(csv.DictReader(open(directory + "/statistics.csv")))
    at = {round(float(r["time"]) * 1e8): r for r in rows}
    failures = []

    def check(condition, name, detail):
        print(("OK     " if condition else "FAILED ") + name + ": " + detail)
        if not condition:
            failures.append(name)

    check(int(at[0]["broken_bonds"]) == 0, "no broken bond at t = 0",
          at[0]["broken_bonds"] + " broken")
    first = next(r for r in rows if int(r["broken_bonds"]) > 0)
    print("first broken bonds in the table at t = %s s" % first["time"])

    x, damage = field(directory, 1.5e-5)
    crack = np.abs(x[damage > 0.5, 0]).max(initial=0)
    reach = np.abs(x[damage > 0, 0]).max(initial=0)
    check(0 < crack <= HORIZON, "15 us: crack within a horizon of the notch plane",
          "damage > 1/2 reaches |x| = %.4g m" % crack)
    check(reach <= 0.0254, "15 us: no damage beyond a tenth of the bar",
          "damage > 0 reaches |x| = %.4g m" % reach)

    last = at[2500]
    x, damage = field(directory, 2.5e-5)
    crack = np.abs(x[damage > 0.5, 0]).max(initial=0)
    check(int(last["fragments"]) == 2, "25 us: two fragments",
          last["fragments"] + " fragments")
    check(0 < crack <= HORIZON, "25 us: the cut is at the notch plane",
          "damage > 1/2 reaches |x| = %.4g m" % crack)
    x, fragment = field(directory, 2.5e-5, "fragment")
    left = fragment[x[:, 0] < x[:, 0].min() + 1e-6]
    right = fragment[x[:, 0] > x[:, 0].max() - 1e-6]
    check(len(set(left)) == 1 and len(set(right)) == 1 and
          {left[0], right[0]} == {1, 2},
          "25 us: each end in its own fragment",
          "end faces (%d + %d nodes) in fragments %s and %s" %
          (len(left), len(right), sorted(set(left)), sorted(set(right))))
    sys.exit(1 if failures else 0)


main()
