#!/usr/bin/python3
"""Largest relative difference between two CSV tables of one layout (the
cases.csv of two sweeps): rows in order, columns matched by header name.

    bench/reldiff.py A.csv B.csv [FLOOR]

The relative difference of two numbers is |a - b| / max(|a|, |b|, FLOOR)
(FLOOR default 1e-12: two zeros agree, a value next to zero is judged on its
absolute difference over FLOOR). Text fields (scenario, road, ...) must be
equal. Prints one line of KEY=VALUE fields read by scripts/bench.sh's report:
max_rel, its column, row (1 = first data row) and values, max_abs, the numbers
compared, and the columns found in one file only. Exit 1 when the tables do
not line up (row counts or text fields differ).
"""
import csv
import sys


def main(argv):
    if len(argv) < 3:
        sys.stderr.write(__doc__)
        return 2
    floor = float(argv[3]) if len(argv) > 3 else 1e-12
    with open(argv[1], newline="") as f:
        a = list(csv.reader(f))
    with open(argv[2], newline="") as f:
        b = list(csv.reader(f))
    ha, hb = a[0], b[0]
    common = [c for c in ha if c in hb]
    only = [c for c in ha if c not in hb] + [c for c in hb if c not in ha]
    ia = {c: ha.index(c) for c in common}
    ib = {c: hb.index(c) for c in common}
    if len(a) != len(b):
        print("error=rows_differ rows_a=%d rows_b=%d" % (len(a) - 1, len(b) - 1))
        return 1
    worst, where, max_abs, n = 0.0, ("-", 0, "", ""), 0.0, 0
    for r, (ra, rb) in enumerate(zip(a[1:], b[1:]), start=1):
        for c in common:
            x, y = ra[ia[c]], rb[ib[c]]
            try:
                fx, fy = float(x), float(y)
            except ValueError:
                if x != y:
                    print("error=text_differs row=%d column=%s a=%s b=%s" % (r, c, x, y))
                    return 1
                continue
            n += 1
            d = abs(fx - fy)
            rel = d / max(abs(fx), abs(fy), floor)
            max_abs = max(max_abs, d)
            if rel > worst:
                worst, where = rel, (c, r, x, y)
    print("max_rel=%.3g column=%s row=%d a=%s b=%s max_abs=%.3g numbers=%d rows=%d only_in_one=%s"
          % (worst, where[0], where[1], where[2] or "-", where[3] or "-", max_abs, n, len(a) - 1,
             ",".join(only) or "-"))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
