#!/usr/bin/python3
"""Largest relative difference between two CSV tables of one layout (the
cases.csv of two sweeps): rows in order, columns matched by header name.

    bench/reldiff.py A.csv B.csv [FLOOR [TOL]]

The relative difference of two numbers is |a - b| / max(|a|, |b|, FLOOR)
(FLOOR default 1e-12: two zeros agree, a value next to zero is judged on its
absolute difference over FLOOR). Text fields (scenario, road, ...) must be
equal. Prints one line of KEY=VALUE fields read by scripts/bench.sh's report:
max_rel, its column, row (1 = first data row), the row's key fields and values,
max_abs, the numbers compared, how many differ by more than TOL (default 1e-6)
and in how many rows, the columns found in one file only, and max_rel_on_road:
the same over the rows where neither table has overturning >= 1 (a side of a
vehicle off the road: since physics version 2, unilateral tyre contact, such
rows differ from the linear model's by design), and by_wind_road: the largest
relative difference per wind speed and road. Exit 1 when the tables do not
line up (row counts or text fields differ).
"""
import csv
import sys


def main(argv):
    if len(argv) < 3:
        sys.stderr.write(__doc__)
        return 2
    floor = float(argv[3]) if len(argv) > 3 else 1e-12
    tol = float(argv[4]) if len(argv) > 4 else 1e-6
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
    over, over_rows, on_road, off_rows = 0, set(), 0.0, 0
    keys = [c for c in ("wind_speed_ms", "road", "correlation", "wheel_radius_m", "speed_kmh", "record") if c in common]
    key_of, groups = {}, {}
    for r, (ra, rb) in enumerate(zip(a[1:], b[1:]), start=1):
        key_of[r] = "/".join("%s=%s" % (c, ra[ia[c]]) for c in keys) or "-"
        off = False
        if "overturning" in common:
            try:
                off = float(ra[ia["overturning"]]) >= 1 or float(rb[ib["overturning"]]) >= 1
            except ValueError:
                pass
        off_rows += off
        g = "U%s/%s" % (ra[ia["wind_speed_ms"]] if "wind_speed_ms" in ia else "-", ra[ia["road"]] if "road" in ia else "-")
        groups.setdefault(g, 0.0)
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
            if rel > tol:
                over += 1
                over_rows.add(r)
            if not off:
                on_road = max(on_road, rel)
            groups[g] = max(groups[g], rel)
            if rel > worst:
                worst, where = rel, (c, r, x, y)
    print("max_rel=%.3g column=%s row=%d key=%s a=%s b=%s max_abs=%.3g numbers=%d rows=%d tol=%g over_tol=%d "
          "over_tol_rows=%d off_road_rows=%d max_rel_on_road=%.3g only_in_one=%s by_wind_road=%s"
          % (worst, where[0], where[1], key_of.get(where[1], "-"), where[2] or "-", where[3] or "-", max_abs, n,
             len(a) - 1, tol, over, len(over_rows), off_rows, on_road, ",".join(only) or "-",
             ",".join("%s:%.2g" % kv for kv in groups.items()) or "-"))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
