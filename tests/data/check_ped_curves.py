#!/usr/bin/python3
"""Recompute the pedestrian comfort tables in data/comfort/ from their stated
equations and fail if any value differs by more than 1e-6 (relative), or if a
table's fc_hz column is not the one of data/comfort/pedestrian.csv.

Sources and meaning of each equation: docs/pedestrian-limits.md and
data/comfort/README.md.  Standard library only.

  check_ped_curves.py [SRC_DIR]           check (default: the repo of this file)
  check_ped_curves.py [SRC_DIR] --write   rewrite the derived tables (not pedestrian.csv)
"""
import csv
import math
import os
import sys

TOL = 1e-6
SQRT2 = math.sqrt(2.0)


def iso_base_vertical(f):
    """ISO 2631-2:1989 / ISO 10137:2007 Annex C z-axis base curve, m/s^2 RMS.
    Defined 1-80 Hz; held at its 1 Hz value below 1 Hz (extension, not in the
    standards)."""
    if f <= 1.0:
        return 0.01
    if f <= 4.0:
        return 0.01 / math.sqrt(f)
    if f <= 8.0:
        return 0.005
    return 0.000625 * f


def iso_base_lateral(f):
    """ISO 2631-2:1989 / ISO 10137:2007 Annex C x-, y-axis base curve, m/s^2
    RMS: flat 1-2 Hz, proportional to f above 2 Hz (continuous at 2 Hz).
    Level 3.57e-3 = 5e-3/1.4; the ISO tables print 3.6e-3.  Held flat below 1 Hz."""
    return 0.00357 * max(1.0, f / 2.0)


def placeholder_lateral(f):
    """data/comfort/pedestrian.csv as written in commit 09f1a0d: 3.57e-3 up to
    2 Hz, 1.786e-3 f above (0.06 % above 3.57e-3 f/2)."""
    return 0.00357 if f <= 2.0 else 0.001786 * f


def flat(peak_v, peak_l):
    """Frequency-independent peak limits turned into a per-band RMS by the
    sinusoidal relation a_rms = a_peak / sqrt(2)."""
    return (lambda f: peak_v / SQRT2), (lambda f: peak_l / SQRT2)


# file -> (vertical(f), lateral(f), written by --write)
TABLES = {
    "pedestrian.csv": (iso_base_vertical, placeholder_lateral, False),
    "iso10137-base.csv": (iso_base_vertical, iso_base_lateral, True),
    "en1990-a2-footbridge.csv": flat(0.7, 0.2) + (True,),
    "setra-cl1.csv": flat(0.5, 0.15) + (True,),
    "setra-cl2.csv": flat(1.0, 0.3) + (True,),
    "setra-cl3.csv": flat(2.5, 0.8) + (True,),
}


def read(path):
    with open(path, newline="") as fh:
        rows = list(csv.reader(fh))
    if not rows or rows[0] != ["fc_hz", "vertical_ms2", "lateral_ms2"]:
        raise ValueError(f"{path}:1: expected the header fc_hz,vertical_ms2,lateral_ms2")
    return [tuple(float(x) for x in r) for r in rows[1:] if r]


def rel(a, b):
    return abs(a - b) / abs(b)


def check_rows(name, rows, fcs, fv, fl):
    """Return a list of error strings (empty when the table matches)."""
    errs = []
    if [r[0] for r in rows] != fcs:
        errs.append(f"{name}: fc_hz column differs from pedestrian.csv")
    for i, (fc, v, l) in enumerate(rows, start=2):
        for col, got, want in (("vertical_ms2", v, fv(fc)), ("lateral_ms2", l, fl(fc))):
            if rel(got, want) > TOL:
                errs.append(f"{name}:{i}: {col} at {fc:g} Hz is {got:.9g}, the equation gives {want:.9g}")
    return errs


def main(argv):
    write = "--write" in argv
    args = [a for a in argv if a != "--write"]
    src = args[0] if args else os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")
    d = os.path.join(src, "data", "comfort")
    fcs = [r[0] for r in read(os.path.join(d, "pedestrian.csv"))]
    if write:
        for name, (fv, fl, derived) in TABLES.items():
            if not derived:
                continue
            with open(os.path.join(d, name), "w", newline="") as fh:
                fh.write("fc_hz,vertical_ms2,lateral_ms2\n")
                for fc in fcs:
                    fh.write(f"{fc:g},{fv(fc):.9g},{fl(fc):.9g}\n")
    errs = []
    for name, (fv, fl, _) in TABLES.items():
        path = os.path.join(d, name)
        if not os.path.exists(path):
            errs.append(f"{name}: missing")
            continue
        errs += check_rows(name, read(path), fcs, fv, fl)
    # The check itself must be able to fail: a value off by 1e-5 is reported.
    rows = read(os.path.join(d, "iso10137-base.csv"))
    bad = [rows[0]] + [(rows[1][0], rows[1][1] * (1 + 1e-5), rows[1][2])] + rows[2:]
    if not check_rows("mutated", bad, fcs, iso_base_vertical, iso_base_lateral):
        errs.append("self-test: a value off by 1e-5 relative was not reported")
    for e in errs:
        print("FAIL:", e)
    if errs:
        return 1
    print(f"ped_curves: ok ({len(TABLES)} tables, {len(fcs)} bands each)")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
