#!/usr/bin/env python3
"""compare_batch_csv.py REF.csv OUT.csv: OUT is REF row for row.

Every row of OUT has the header's column count (no torn row), no id twice (no
duplicated row), and the same rows in the same order as REF, every column equal
but wall_time_s and real_time_factor (wall-clock figures). Exit 1 naming the
first difference."""
import csv
import sys

WALL = {"wall_time_s", "real_time_factor"}


def read(path):
    with open(path, newline="") as f:
        lines = f.read().splitlines()
    rows = list(csv.reader(lines))
    header, body = rows[0], rows[1:]
    for i, r in enumerate(body):
        if len(r) != len(header):
            sys.exit(f"{path}: row {i + 2} has {len(r)} columns, the header {len(header)} (torn row)")
    ids = [r[header.index("id")] for r in body]
    dup = {x for x in ids if ids.count(x) > 1}
    if dup:
        sys.exit(f"{path}: duplicated run(s) {sorted(dup)}")
    return header, body


ref_h, ref = read(sys.argv[1])
out_h, out = read(sys.argv[2])
if ref_h != out_h:
    sys.exit(f"headers differ: {ref_h} vs {out_h}")
if len(ref) != len(out):
    sys.exit(f"{sys.argv[2]} has {len(out)} rows, {sys.argv[1]} {len(ref)}")
keep = [i for i, h in enumerate(ref_h) if h not in WALL]
for n, (a, b) in enumerate(zip(ref, out)):
    for i in keep:
        if a[i] != b[i]:
            sys.exit(f"row {n + 2} ({a[0]}): {ref_h[i]} is {b[i]}, the reference's {a[i]}")
print(f"{sys.argv[2]}: {len(out)} rows identical to {sys.argv[1]} (but {', '.join(sorted(WALL))})")
