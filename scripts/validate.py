#!/usr/bin/python3
"""wvbi against the reference paper: runs wvbi and writes docs/validation.md.

    scripts/validate.py --wvbi BUILD/wvbi [--src DIR] [--work DIR] [--report FILE]
                        [--smoke] [--records N] [--threads T] [--nice N]

Every row of the report comes from the runs below, made here with the wvbi
program given (nothing is copied from an earlier run); the report names, for
each row, the run (its exact command is in the table of runs) and how the
number is read from its output. Rows: the paper's Table 1 (the bridge modes of
the built-in deck and of the CalculiX model, the vehicle's modes), the 36.9 kN
side force of §4.2, Figs. 5-8 (ratios against the driving speed, the spread of
single records, the bootstrap confidence widths), the cabin pitch resonance at
70 km/h (§4.3), Fig. 12 (the pedestrian comfort along the deck, both bridges),
the critical speeds of Fig. 13, and Figs. 14-15 (the transverse correlation of
the road and the disk filter), with the road model's own checks.

--smoke: 2 records, driving speeds 60-100 km/h, 1 pavement record: every row
is produced, with the verdicts of so few records (a plumbing check, about two
minutes). The full run (default): N_r = 100 records for Figs. 5-8 (the
paper's bootstrap sample) and N_r = 20 (the paper's N_r,ref) for the others,
wind speeds 0, 20 and 25 m/s for Fig. 13 (about 25 min on two free cores, 60 on a busy machine).
Without --report the report is written in the work folder. Also written:
WORK/validation.csv (one line per row) for the tests. Exit code 0 when every
row has finite numbers and a verdict, 1 otherwise, 2 on bad usage.

Only Debian's /usr/bin/python3 and numpy.
"""
import argparse
import csv
import math
import os
import re
import shlex
import subprocess
import sys
import time

import numpy as np

# Paper §3, Fig. 2 (docs/model.md, "The queensferry-like deck"): supports along x [m].
SUPPORTS = {"A1": 0.0, "P1": 112.6, "P2": 225.2, "P3": 337.8, "P4": 450.4, "P5": 563.0, "P6": 675.6,
            "P7": 788.2, "P8": 898.7, "T1": 1009.2, "T2": 1659.2, "T3": 2309.2, "P9": 2419.7,
            "P10": 2530.2, "A2": 2643.0}
SPEEDS = list(range(60, 141, 10))  # paper §4: 60-140 km/h every 10 km/h
# The likeliest cause where a vehicle ratio differs: the vehicle's aerodynamic table is a labelled default.
VEH_WHY = ("open question; candidate: the labelled default of the vehicle's aerodynamic coefficients "
           "(data/vehicle_aero/README.md: C_S = 7.699 sin ψ fitted to the 36.9 kN datum, C_L, C_R assumed)")
ROAD_WHY = ("open question; the road enters through the truck's tyres only: a candidate is the paper's Eq. 3 "
            "(√γ, more correlated lines than the isotropic surface wvbi synthesises, docs/reference.md §10)")
DISK_WHY = ("open question: on wvbi's n^-2 road a 0.3 m disk removes only waves shorter than about 1 m, which "
            "carry little of the cabin's vertical response (see the disk filter row of the road model); the "
            "paper's 5 % may come from its misprinted Eq. 21 (docs/reference.md §10)")
RATIOS = ["accident", "overturning", "sideslip", "comfort_centroid", "comfort_driver", "ped_lateral",
          "ped_vertical"]


class Driver:
    def __init__(self, a):
        self.wvbi = os.path.abspath(a.wvbi)
        self.src = os.path.abspath(a.src)
        self.work = os.path.abspath(a.work)
        self.smoke = a.smoke
        self.threads = a.threads
        self.speeds = SPEEDS[:5] if a.smoke else SPEEDS  # smoke: 60-100 km/h
        self.vgrid = "%d:%d:10" % (self.speeds[0], self.speeds[-1])
        self.runs = []  # (id, command shown, seconds, what)
        self.rows = []  # dicts: section, quantity, paper, wvbi, n_r, run, verdict, why, values
        self.t0 = time.time()
        os.makedirs(self.work, exist_ok=True)
        # WVBI_VALIDATE_REUSE=1: rewrite the report from the outputs of the last run (kept with their times
        # in WORK/runs.tsv) instead of running again: for work on this script's text only.
        self.reuse = os.environ.get("WVBI_VALIDATE_REUSE") == "1"
        self.logged = {}
        self.n_reused = 0
        log = os.path.join(self.work, "runs.tsv")
        if self.reuse and os.path.exists(log):
            with open(log) as f:
                for line in f:
                    rid, cmd, dt = line.rstrip("\n").split("\t")
                    self.logged[(rid, cmd)] = float(dt)
        elif os.path.exists(log):
            os.remove(log)
        env = dict(os.environ)
        env.setdefault("WVBI_CACHE", os.path.join(self.work, "cache"))  # the CalculiX run, once
        env.setdefault("SUMO_HOME", "/usr/share/sumo")
        self.env = env

    # -- running wvbi ---------------------------------------------------------
    def shown(self, args):
        """The command as a reader types it: wvbi, paths relative to the source tree or $WORK."""
        out = []
        for x in args:
            s = str(x)
            if s == self.wvbi:
                s = "wvbi"
            elif s.startswith(self.work):
                s = "$WORK" + s[len(self.work):]
            elif s.startswith(self.src + "/"):
                s = s[len(self.src) + 1:]
            out.append(s if re.fullmatch(r"[\w@%+=:,./$-]+", s) else shlex.quote(s))
        return " ".join(out)

    def run(self, rid, args, what, out_dir=None):
        # WVBI_VALIDATE_REUSE=1 (for work on this script only): keep the outputs of an earlier run
        if self.reuse and out_dir and complete(out_dir):
            dt = self.logged.get((rid, self.shown(args)), manifest_seconds(out_dir))
            self.runs.append((rid, self.shown(args), dt, what + " (made by an earlier invocation, reused)"))
            self.n_reused += 1
            return ""
        if out_dir and os.path.isdir(out_dir):
            subprocess.run(["rm", "-rf", out_dir], check=True)
        t = time.time()
        sys.stderr.write("validate: [%s] %s\n" % (rid, self.shown(args)))
        sys.stderr.flush()
        p = subprocess.run([str(x) for x in args], env=self.env, cwd=self.src, stdout=subprocess.PIPE,
                           stderr=subprocess.PIPE, universal_newlines=True)
        dt = time.time() - t
        if p.returncode != 0:
            sys.stderr.write(p.stdout[-3000:] + p.stderr[-3000:])
            raise RuntimeError("[%s] exit code %d: %s" % (rid, p.returncode, self.shown(args)))
        self.runs.append((rid, self.shown(args), dt, what))
        with open(os.path.join(self.work, "runs.tsv"), "a") as f:
            f.write("%s\t%s\t%.3f\n" % (rid, self.shown(args), dt))
        return p.stdout

    def scenario(self, name, text):
        """A derived scenario written in the work folder (its text goes into the report)."""
        path = os.path.join(self.work, name)
        with open(path, "w") as f:
            f.write(text)
        self.derived = getattr(self, "derived", [])
        self.derived.append((name, text))
        return path

    # -- rows -----------------------------------------------------------------
    def row(self, section, quantity, paper, value, n_r, run, verdict, why="", values=()):
        """values: the numbers behind `value` (checked finite by --smoke)."""
        self.rows.append(dict(section=section, quantity=quantity, paper=paper, wvbi=value, n_r=n_r, run=run,
                              verdict=verdict, why=why, values=list(values)))


def complete(out):
    """A finished output: a file, a modes folder, or a run/sweep folder with its manifest (written last)."""
    if os.path.isfile(out):
        return True
    return any(os.path.exists(os.path.join(out, f)) for f in ("manifest.yaml", "frequencies.csv"))


def manifest_seconds(out):
    """wvbi's own total time of a run or sweep (manifest.yaml, seconds: {total: ...}), else NaN."""
    try:
        with open(os.path.join(out, "manifest.yaml")) as f:
            m = re.search(r"seconds: \{total: ([0-9.]+)", f.read())
        return float(m.group(1)) if m else float("nan")
    except OSError:
        return float("nan")


# -- reading wvbi's tables ------------------------------------------------------
def read_csv(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def cases(path):
    """cases.csv -> {(U, road, corr, R, V): array[records, 7]} in record order."""
    d = {}
    for r in read_csv(path):
        k = (float(r["wind_speed_ms"]), r["road"], r["correlation"], float(r["wheel_radius_m"]),
             float(r["speed_kmh"]))
        d.setdefault(k, []).append((int(r["record"]), [float(r[x]) for x in RATIOS]))
    return {k: np.array([v for _, v in sorted(rows)]) for k, rows in d.items()}


def summary(path):
    """summary.csv -> {(U, road, corr, R, V, ratio): (mean, std)}."""
    d = {}
    for r in read_csv(path):
        k = (float(r["wind_speed_ms"]), r["road"], r["correlation"], float(r["wheel_radius_m"]),
             float(r["speed_kmh"]), r["ratio"])
        d[k] = (float(r["mean"]), float(r["std"]))
    return d


def fmt(x, nd=3):
    if x is None:
        return "none"
    if isinstance(x, str):
        return x
    return ("%." + str(nd) + "f") % x


def pct(x, nd=1):
    return ("%+." + str(nd) + "f %%") % (100 * x)


def within(value, ref, tol):
    return abs(value / ref - 1) <= tol


def k1(x):
    """Modified Bessel function K1(x) = int_0^inf exp(-x cosh t) cosh t dt (x > 0), trapezoidal."""
    t = np.linspace(0.0, 12.0, 24001)
    y = np.exp(-x * np.cosh(t)) * np.cosh(t)
    return float(np.sum(0.5 * (y[1:] + y[:-1])) * (t[1] - t[0]))


# -- Table 1 ---------------------------------------------------------------------
def table1(d):
    inp = os.path.join(d.src, "data/bridges/queensferry/queensferry.inp")
    par = {}
    with open(inp) as f:
        for line in f:
            m = re.match(r"\*\*\s+(\w+)\s+=\s+(\S+)", line)
            if m:
                par[m.group(1)] = m.group(2)
    mass, moment = par["deck_mass"], par["deck_mass_moment"]  # the FE model's own (its header)
    specs = [("R1", "scenarios/queensferry-convoy.yaml", "built-in queensferry-like deck"),
             ("R2", "scenarios/queensferry-fe.yaml", "CalculiX model (scenarios/queensferry-fe.yaml)")]
    for rid, scn, label in specs:
        out = os.path.join(d.work, "modes-" + rid)
        d.run(rid, [d.wvbi, "modes", os.path.join(d.src, scn), "--out", out], "bridge modes: " + label, out)
        d.run(rid + "t", ["/usr/bin/python3", os.path.join(d.src, "scripts/ccx-targets.py"), out, mass, moment],
              "modes classified against Table 1 (kinetic-energy shares with the deck's %s kg/m, %s kg m2/m)"
              % (mass, moment))
        tg = {r["target"]: r for r in read_csv(os.path.join(out, "targets.csv"))}
        freqs = [(int(r["mode"]), float(r["frequency_hz"]), r["kind"]) for r in
                 read_csv(os.path.join(out, "frequencies.csv"))]
        sec = "Table 1, bridge: " + label
        names = [("first vertical", "1st vertical deck flexure (mode 1)"),
                 ("first lateral (deck)", "1st lateral deck flexure (mode 5)"),
                 ("second vertical", "2nd vertical deck flexure (mode 7)"),
                 ("first torsion", "1st torsion of the deck (mode 11)"),
                 ("side-span lateral-torsional", "coupled lateral-torsional side-span mode (§4.4)")]
        for key, q in names:
            r = tg[key]
            ref = float(r["paper_hz"])
            if not r["frequency_hz"]:
                why = ("a uniform deck beam with uncoupled bending and torsion has no coupled mode (labelled "
                       "assumption of the built-in deck, docs/model.md); the CalculiX model has it"
                       if rid == "R1" else "no coupled mode with >= 40 % of its deck energy in the side spans "
                       "within 10 % of 2.2 Hz (open question)")
                nearest = [f for _, f, k in freqs if k == "torsional" and abs(f / 2.2 - 1) <= 0.1]
                v = "none coupled" + (" (nearest torsional %.3f Hz)" % min(nearest, key=lambda f: abs(f - 2.2))
                                      if nearest else "")
                d.row(sec, q, "%.2f Hz ± 10 %%" % ref, v, "—", rid + ", " + rid + "t", "differs", why,
                      [min(nearest, key=lambda f: abs(f - 2.2))] if nearest else [0.0])
                continue
            f = float(r["frequency_hz"])
            ok = abs(f / ref - 1) <= 0.10
            extra = ""
            if key == "side-span lateral-torsional":
                extra = "; lateral/torsion energy %s/%s, side-span share %s" % (r["share_p"], r["share_a"],
                                                                                r["side_span_share"])
            why = ""
            if key == "second vertical" and not ok and rid == "R1":
                v2 = [(f2, m2) for m2, f2, k in freqs if k == "vertical" and m2 > 2]
                near = min(v2, key=lambda t: abs(t[0] - 0.25))
                why = ("labelled assumption (docs/model.md): without towers the two 650 m main spans give "
                       "near-twin vertical pairs; the 2nd vertical family starts at %.4f Hz (mode %d, %s), the "
                       "paper's Table 1 skips its mode 6" % (near[0], near[1], pct(near[0] / 0.25 - 1)))
            d.row(sec, q, "%.2f Hz ± 10 %%" % ref, "%.4f Hz (mode %s, %s)%s" % (f, r["mode"], r["kind"], extra),
                  "—", rid + ", " + rid + "t", ("agrees within 10 %% (%s)" % pct(f / ref - 1)) if ok else
                  "differs (%s)" % pct(f / ref - 1), why, [f])
        n_kind = {}
        for _, _, k in freqs:
            n_kind[k] = n_kind.get(k, 0) + 1
        d.row(sec, "deck modes kept up to 2.7 Hz", "82", "%d (%s)" % (len(freqs), ", ".join(
            "%d %s" % (v, k) for k, v in sorted(n_kind.items()))), "—", rid, "differs" if len(freqs) != 82 else
            "agrees", "the paper's ABAQUS model is not published; the count follows from the labelled section "
            "and support assumptions (docs/model.md)" if len(freqs) != 82 else "", [len(freqs)])

    # the vehicle (wvbi check prints its frequencies on a rigid road)
    out = d.run("R3", [d.wvbi, "check", os.path.join(d.src, "scenarios/queensferry-convoy.yaml")],
                "the scenario and its vehicle's natural frequencies")
    m = re.search(r"vehicle\s+(\S+): (\d+) modes on a rigid road \[Hz\]:(.*)", out)
    f = [float(x) for x in m.group(3).split()]
    paper = [("1 transverse movement", 1.12, f[0]), ("2 body heave", 1.80, f[1]), ("3 body roll", 2.86, f[2]),
             ("4 wheel and body pitch", 3.29, f[3]), ("5-10 wheel modes (lowest)", 3.64, f[4]),
             ("5-10 wheel modes (highest)", 5.45, f[9]), ("11 body pitch", 11.85, f[10]),
             ("12 body roll", 14.51, f[11])]
    for q, ref, v in paper:
        ok = within(v, ref, 0.01)
        why = ""
        if q.startswith("2 ") or q.startswith("5-10 wheel modes (lowest)"):
            why = "Table 1 rounds to 0.01 Hz" if ok else ""
        if q.startswith("3 ") or q.startswith("12 "):
            why = ("labelled assumption: truck12 reads Table 2's roll terms with the full track (docs/model.md, "
                   "'The truck and Table 1'); Table 2 read literally gives 2.56 and 8.20 Hz (paper "
                   "inconsistency between its Tables 1 and 2, docs/reference.md §2)")
        d.row("Table 1, vehicle (truck12, 12 DOF)", "mode " + q, "%.2f Hz" % ref, "%.2f Hz" % v, "—", "R3",
              ("agrees within 1 %% (%s)" % pct(v / ref - 1)) if ok else "differs (%s)" % pct(v / ref - 1), why, [v])
    d.row("Table 1, vehicle (truck12, 12 DOF)", "wheel modes 5-10", "3.64-5.45 Hz (six)",
          ", ".join("%.2f" % x for x in f[4:10]) + " Hz", "—", "R3",
          "agrees" if len(f) == 12 and within(f[4], 3.64, 0.01) and within(f[9], 5.45, 0.01) else "differs",
          "the paper gives only the range", f[4:10])


# -- the 36.9 kN side force ---------------------------------------------------------
def side_force(d):
    text = ("# The paper's 36.9 kN (§4.2): the mean side force on the truck at U = 20 m/s, V = 110 km/h.\n"
            "# One truck on a flat road in a wind with (almost) no turbulence: the force of the mean wind.\n"
            "name: side-force\nbridge:\n  model: queensferry-like\n  damping_ratio: 0.005\n"
            "  max_frequency_hz: 2.7\nwind:\n  mean_speed_ms: 20\n  intensity_u: 0.0001\n"
            "  intensity_v: 0.0001\n  intensity_w: 0.0001\n  duration_s: 200\n  air_density_kg_m3: 1.25\n"
            "pavement:\n  road: perfect\ntraffic:\n  kind: convoy\n  convoy:\n    count: 1\n    speed_kmh: 110\n"
            "    lane: 0\n    direction: backward\n    model: truck12\nanalysis:\n  records: 1\n"
            "output:\n  vehicle_history: [1]\n  history_every: 10\n")
    scn = d.scenario("side-force.yaml", text)
    out = os.path.join(d.work, "side-force")
    d.run("R4", [d.wvbi, "run", scn, "--out", out], "one truck, U = 20 m/s, V = 110 km/h, flat road, I = 0.01 %",
          out)
    h = read_csv(os.path.join(out, "histories", "U20_V110_r1_vehicle_history.csv"))
    fs = np.array([float(r["side_force_n"]) for r in h])
    x = np.array([float(r["x_m"]) for r in h])
    plat = fs[x > SUPPORTS["A2"]]  # on the downstream approach platform (the convoy drives backward)
    mean = float(np.mean(plat))
    d.row("§4.2 side force", "mean wind side force on the truck, U = 20 m/s, V = 110 km/h, ρ = 1.25, A_v = 10.5 m²",
          "36.9 kN", "%.2f kN (%.2f-%.2f kN along the whole crossing)" % (mean / 1e3, fs.min() / 1e3, fs.max() / 1e3),
          "1", "R4 (side_force_n of the vehicle history on the approach platform)",
          ("agrees within 1 %% (%s)" % pct(mean / 36.9e3 - 1)) if within(mean, 36.9e3, 0.01) else "differs",
          "labelled assumption: the paper's coefficient tables are not published; the default table's "
          "C_S(33.2°) is set from this datum (docs/reference.md §3), so this checks the force chain (ψ, V_r, ρ, A_v), "
          "not the table", [mean, fs.min(), fs.max()])


# -- Figs. 5-8 ------------------------------------------------------------------------
def figs5_8(d, n_rec):
    scn = os.path.join(d.src, "scenarios/queensferry-convoy.yaml")
    out = os.path.join(d.work, "fig5-8")
    d.run("R5", [d.wvbi, "sweep", scn, "--wind-speeds", "20", "--roads", "A", "--speeds-kmh", d.vgrid,
                 "--records", n_rec, "--threads", d.threads, "--out", out],
          "9 trucks at 70 m, U = 20 m/s, road A, V = %s km/h" % d.vgrid, out)
    c = cases(os.path.join(out, "cases.csv"))
    key = lambda v: (20.0, "A", "isotropic", 0.0, float(v))
    ia, iot, iss, icc, icd, ipl, ipv = range(7)
    n = c[key(100)].shape[0]
    sec = "Figs. 5-8: U = 20 m/s, road A, 9 trucks (R5)"
    acc100 = c[key(100)][:, ia]
    m100 = float(np.mean(acc100))
    m20 = float(np.mean(acc100[:20]))
    d.row(sec, "global accident ratio η_a,G at V = 100 km/h, mean (Fig. 7a)", "≈ 1.14 (1.11-1.17 at N_r = 20)",
          "%.3f (N_r = %d); %.3f (records 1-20)" % (m100, n, m20), str(n), "R5 cases.csv",
          ("agrees within 5 %% (%s)" % pct(m100 / 1.14 - 1)) if within(m100, 1.14, 0.05) else
          "differs (%s)" % pct(m100 / 1.14 - 1),
          "" if within(m100, 1.14, 0.05) else VEH_WHY, [m100, m20])
    # W95 at N = 1 and 20 (wvbi's w95.csv, Eq. 20); the paper's interval 1.01-1.31 and 1.11-1.17
    w = {}
    for r in read_csv(os.path.join(out, "w95.csv")):
        w[(float(r["speed_kmh"]), r["ratio"], int(r["n_records"]))] = float(r["w95_normalised"])
    w1, w20 = w[(100.0, "accident", 1)], w.get((100.0, "accident", min(20, n)))
    lo, hi = np.percentile(acc100, [2.5, 97.5])
    d.row(sec, "normalised 95 % width Ŵ95 of η_a,G at 100 km/h, N_r = 1 and 20 (Fig. 7)",
          "0.26 (1.01-1.31), 0.053 (1.11-1.17)",
          "%.3f (records' 2.5-97.5 %%: %.3f-%.3f), %.3f at N_r = %d" % (w1, lo, hi, w20, min(20, n)), str(n),
          "R5 w95.csv", ("agrees within a factor 1.5" if 1 / 1.5 <= w1 / 0.26 <= 1.5 and 1 / 1.5 <= w20 / 0.053 <= 1.5
                         else "differs (%.2f and %.2f times the paper's)" % (w1 / 0.26, w20 / 0.053)),
          "the spread of single records sets both; see the next row", [w1, w20, lo, hi])
    acc60 = c[key(60)][:, ia]
    m60 = float(np.mean(acc60))
    lo60, hi60 = float(np.min(acc60)) / m60 - 1, float(np.max(acc60)) / m60 - 1
    ok = abs(100 * lo60 + 15) <= 10 and abs(100 * hi60 - 20) <= 10
    d.row(sec, "single-record spread of η_a,G at 60 km/h about the N_r-record mean (Fig. 6a)", "−15 % / +20 %",
          "%s / %s (mean %.3f)" % (pct(lo60), pct(hi60), m60), str(n), "R5 cases.csv",
          "agrees within 10 points" if ok else "differs",
          "" if ok else "open question: fewer or milder gust/pavement coincidences than the paper's", [lo60, hi60])
    means = [float(np.mean(c[key(v)][:, ia])) for v in d.speeds]
    inc = all(b >= a for a, b in zip(means, means[1:]))
    d.row(sec, "mean η_a,G increases with V (N_r ≥ 10, §4.2)", "yes",
          ("yes" if inc else "no") + ": " + ", ".join("%.2f" % x for x in means) + " at 60..140 km/h", str(n),
          "R5 cases.csv", "agrees" if inc else "differs",
          "" if inc else ("only %d records: the paper's statement is for N_r >= 10" % n if n < 10 else
                          "open question (a dip within the record scatter)"), means)
    sso = [float(np.mean(c[key(v)][:, iss] >= c[key(v)][:, iot])) for v in d.speeds]
    d.row(sec, "side-slip dominates over overturning at U = 20 m/s (§4.2)", "yes",
          "side-slip ≥ overturning in %.0f %% of the analyses" % (100 * np.mean(sso)), str(n), "R5 cases.csv",
          "agrees" if np.mean(sso) > 0.5 else "differs", "" if np.mean(sso) > 0.5 else "open question",
          [float(np.mean(sso))])
    cd = [float(np.mean(c[key(v)][:, icd])) for v in d.speeds]
    cc = [float(np.mean(c[key(v)][:, icc])) for v in d.speeds]
    above = sum(1 for x in cd if x > 1)
    d.row(sec, "cabin discomfort η_c,v (driver) > centroid, and > 1 for most V (Fig. 5b)", "yes; most V",
          "driver > centroid at %d/%d speeds; driver > 1 at %d (driver %s; centroid %s)" % (
              sum(1 for a, b in zip(cd, cc) if a > b), len(cd), above, "/".join("%.2f" % x for x in cd),
              "/".join("%.2f" % x for x in cc)), str(n), "R5 cases.csv",
          "agrees" if all(a > b for a, b in zip(cd, cc)) and above > len(cd) / 2 else "differs",
          "" if all(a > b for a, b in zip(cd, cc)) and above > len(cd) / 2 else VEH_WHY, cd + cc)
    pv = np.concatenate([c[key(v)][:, ipv] for v in d.speeds])
    pl = np.concatenate([c[key(v)][:, ipl] for v in d.speeds])
    d.row(sec, "pedestrian ratios (storm) < 1 in every record; lateral < vertical (Fig. 5c)", "yes",
          "max vertical %.3f, max lateral %.3f" % (pv.max(), pl.max()), str(n), "R5 cases.csv",
          "agrees" if pv.max() < 1 and pl.max() < 1 and pl.max() < pv.max() else "differs",
          "pedestrian limits are a labelled assumption (docs/pedestrian-limits.md): magnitudes are not "
          "comparable, the paper says so itself (§4.4)", [pv.max(), pl.max()])
    dev = max(float(np.max(np.abs(c[key(v)][:, ipv] / np.mean(c[key(v)][:, ipv]) - 1))) for v in d.speeds)
    d.row(sec, "record-to-record deviation of the pedestrian vertical ratio from its mean (Fig. 6g)",
          "up to 90 %", "up to %.0f %%" % (100 * dev), str(n), "R5 cases.csv",
          "agrees within 20 points" if abs(dev - 0.9) <= 0.2 else "differs",
          "" if abs(dev - 0.9) <= 0.2 else "open question: the deck's vertical response varies far less from "
          "record to record than the paper's; candidates are labelled assumptions of the deck (flat-plate "
          "aerodynamics, exponential coherence instead of Solari-Piccardo, the built-in deck's modes: see Fig. 12 "
          "rows)", [dev])
    # Fig. 8: the smallest N with max-over-V W95 <= 0.1
    wm = read_csv(os.path.join(out, "w95_max.csv"))
    nn = np.array([int(r["n_records"]) for r in wm])

    def first_n(ratio):
        y = np.array([float(r[ratio]) for r in wm])
        ok = np.nonzero(y <= 0.1)[0]
        return (int(nn[ok[0]]) if len(ok) else None), y

    for ratio, paper, label in [("accident", 10, "η_a,G"), ("overturning", None, "η_a,o"),
                                ("sideslip", None, "η_a,s"), ("comfort_centroid", 4, "η_c,v centroid"),
                                ("comfort_driver", 4, "η_c,v driver"), ("ped_vertical", 100, "η_c,b vertical"),
                                ("ped_lateral", None, "η_c,b lateral")]:
        n1, y = first_n(ratio)
        sel = (nn >= 2) & (y > 1e-6)
        slope = float(np.polyfit(np.log(nn[sel]), np.log(y[sel]), 1)[0]) if sel.sum() >= 2 else float("nan")
        v = ("N_r = %d" % n1 if n1 else "not reached at N_r = %d" % nn[-1]) + \
            " (Ŵ95 at N_r = 1: %.3f; log-log slope %.2f)" % (y[0], slope)
        if paper is None:
            verdict, p = "reported", "—"
            why = {"overturning": "the paper gives no number; Fig. 8(a): overturning narrower than side-slip",
                   "sideslip": "the paper gives no number; Fig. 8(a): side-slip wider than overturning",
                   "ped_lateral": "the paper gives no number for the lateral ratio (Fig. 8c); it is small (about "
                                  "0.01-0.02) and varies much relatively"}[ratio]
        elif ratio == "ped_vertical":
            p = "N_r ≥ 100"
            verdict = "agrees" if n1 is None or n1 >= 50 else "differs"
            why = "" if verdict == "agrees" else "open question: see the record-to-record deviation row above"
        else:
            p = "N_r = %d" % paper
            verdict = "agrees within a factor 2" if n1 and paper / 2 <= n1 <= 2 * paper else "differs"
            why = "" if verdict != "differs" else "open question (follows from the spread of single records)"
        if d.smoke:
            why = (why + "; " if why else "") + "smoke run: only 2 records"
        d.row("Fig. 8: records for Ŵ95 ≤ 0.1, largest over V (R5)", label, p, v, str(n), "R5 w95_max.csv",
              verdict, why, [y[0], slope if sel.sum() >= 2 else 0.0])
    return c


def pitch(d, c5, c13):
    """Cabin pitch resonance at 70 km/h (§4.3, Fig. 11): with wind (R5) and without (R8, U = 0)."""
    for label, c, u, rid in [("U = 20 m/s", c5, 20.0, "R5"), ("U = 0 (no wind)", c13, 0.0, "R8")]:
        cd = [float(np.mean(c[(u, "A", "isotropic", 0.0, float(v))][:, 4])) for v in d.speeds]
        local = cd[1] > cd[0] and cd[1] > cd[2]
        n = c[(u, "A", "isotropic", 0.0, 70.0)].shape[0]
        d.row("Cabin pitch resonance (§4.3, Fig. 11)", "driver-seat η_c,v against V, road A, " + label,
              "local maximum at 70 km/h", "%s at 60/70/80/90 km/h: %s" % (
                  "local maximum at 70" if local else "no local maximum at 70",
                  "/".join("%.3f" % x for x in cd[:4])), str(n), rid + " cases.csv",
              "agrees" if local else "differs", "3.29 Hz wheel+body pitch at 70 km/h is n = 0.169 cycles/m of the "
              "road" if local else "open question", cd)


# -- Fig. 12 --------------------------------------------------------------------------
def deck_profile(path):
    """deck.csv -> x, and per line the mean over records and the record-max of the vertical storm ratio."""
    rows = read_csv(path)
    data = {}
    for r in rows:
        data.setdefault(r["line"], {}).setdefault(float(r["x_m"]), []).append(
            (int(r["record"]), float(r["eta_ped_vertical_storm"])))
    x = np.array(sorted(data["centre"]))
    prof = {}
    for line, byx in data.items():
        prof[line] = np.array([[v for _, v in sorted(byx[xx])] for xx in x])  # [node, record]
    return x, prof


def fig12(d, n_rec):
    spans = [(a, b) for a, b in zip(list(SUPPORTS)[:-1], list(SUPPORTS)[1:])]
    for rid, scn, label in [("R6", "scenarios/queensferry-convoy.yaml", "built-in deck"),
                            ("R7", "scenarios/queensferry-fe.yaml", "CalculiX model")]:
        out = os.path.join(d.work, "fig12-" + rid)
        d.run(rid, [d.wvbi, "run", os.path.join(d.src, scn), "--records", n_rec, "--speed-kmh", "60", "--out", out],
              "Fig. 12: U = 20 m/s, V = 60 km/h, road A, " + label, out)
        x, prof = deck_profile(os.path.join(out, "deck.csv"))
        n = prof["centre"].shape[1]
        edges = [k for k in prof if k != "centre"]
        cen = prof["centre"].mean(axis=1)
        edg = np.max([prof[k].mean(axis=1) for k in edges], axis=0)
        sec = "Fig. 12: pedestrian vertical ratio along the deck, U = 20, V = 60 km/h, " + label + " (" + rid + ")"
        # per span: peak of the edges over the peak of the centre line (means over the records)
        ratio = {}
        for a, b in spans:
            s = (x >= SUPPORTS[a]) & (x <= SUPPORTS[b])
            ratio[a + "-" + b] = float(edg[s].max() / cen[s].max())
        approach = [k for k in ratio if k.split("-")[0] in ("A1", "P1", "P2", "P3", "P4", "P5", "P6")
                    or k == "P10-A2"]
        stayed = ["P7-P8", "P8-T1", "T1-T2", "T2-T3", "T3-P9", "P9-P10"]
        ap = [ratio[k] for k in approach]
        ok1 = all(0.8 <= r <= 1.2 for r in ap)
        d.row(sec, "approach spans A1-P7, P10-A2: edges within 20 % of the centre (span peaks)",
              "edges ≈ centre", "edge/centre %.2f-%.2f over the 8 approach spans" % (min(ap), max(ap)), str(n),
              rid + " deck.csv", "agrees" if ok1 else "differs",
              "" if ok1 else ("labelled assumption: the built-in deck is a uniform beam whose torsion is not "
                              "restrained between supports any differently in the approach spans (docs/model.md)"
                              if rid == "R6" else "open question: the model's approach-span torsion is not "
                              "restrained enough by its bearings and piers"), ap)
        st = max(stayed, key=lambda k: ratio[k])
        ok2 = ratio[st] >= 2
        d.row(sec, "cable-stayed region P7-P10: edges ≥ 2× centre somewhere (span peaks)", "yes",
              "largest edge/centre %.2f (%s); %s" % (ratio[st], st, ", ".join("%s %.2f" % (k, ratio[k]) for k in stayed)),
              str(n), rid + " deck.csv", "agrees" if ok2 else "differs", "" if ok2 else "open question",
              [ratio[k] for k in stayed])
        i = int(np.argmax(edg))
        where = [k for k, (a, b) in zip(ratio, spans) if SUPPORTS[a] <= x[i] <= SUPPORTS[b]][0]
        ok3 = where == "P7-P8"
        d.row(sec, "largest edge discomfort in the first cable-stayed span P7-P8", "P7-P8 (x 788-899 m)",
              "x = %.0f m (%s), η = %.3f edge, %.3f centre there" % (x[i], where, edg[i], cen[i]), str(n),
              rid + " deck.csv", "agrees" if ok3 else "differs",
              "" if ok3 else ("labelled assumption (uniform deck, no coupled side-span mode)" if rid == "R6" else
                              "open question: the model's coupled 2.14 Hz mode lies in the T3-P10 side spans, "
                              "its P7-T1 twin is torsion-dominated (docs/model.md)"), [x[i], edg[i], cen[i]])
        # the single analysis with the largest peak (the paper's record #19)
        allmax = np.max([prof[k] for k in prof], axis=(0, 1))
        r = int(np.argmax(allmax))
        e1 = np.max([prof[k][:, r] for k in edges], axis=0)
        j = int(np.argmax(e1))
        wj = [k for k, (a, b) in zip(ratio, spans) if SUPPORTS[a] <= x[j] <= SUPPORTS[b]][0]
        d.row(sec, "record with the largest peak (the paper's record #19): its peak and where",
              "edges, P7-P8", "record %d: %.3f at x = %.0f m (%s), centre %.3f there" % (
                  r + 1, e1[j], x[j], wj, prof["centre"][j, r]), str(n), rid + " deck.csv",
              "agrees" if wj == "P7-P8" else "differs", "" if wj == "P7-P8" else (
                  "labelled assumption: on the built-in deck the edges are 2-3.5 times the centre in the approach "
                  "spans too, so a single record may peak there (uniform deck, docs/model.md)" if rid == "R6" else
                  "open question: single records peak where the edges are largest in that record; the mean "
                  "profile is in the row above"), [e1[j]])


# -- Fig. 13 --------------------------------------------------------------------------
def fig13(d, n_rec):
    scn = os.path.join(d.src, "scenarios/queensferry-convoy.yaml")
    out = os.path.join(d.work, "fig13")
    us = "0,20,25"  # the wind speeds of the paper's quoted critical speeds (§5.1)
    d.run("R8", [d.wvbi, "sweep", scn, "--wind-speeds", us, "--roads", "perfect,A,B", "--speeds-kmh", d.vgrid,
                 "--records", n_rec, "--threads", d.threads, "--out", out],
          "critical wind curves: U = %s m/s, roads perfect, A, B, V = %s km/h" % (us, d.vgrid), out)
    cw = {}
    for r in read_csv(os.path.join(out, "cwc.csv")):
        v = r["v_critical_kmh"]
        cw[(r["road"], r["ratio"], float(r["wind_speed_ms"]))] = float(v) if v else None
    n = str(n_rec)
    sec = "Fig. 13: critical driving speeds V_C (R8, §5.1 rules)"

    def vrow(q, road, ratio, u, ref, why_miss):
        v = cw[(road, ratio, u)]
        if v is None:
            d.row(sec, q, "%g km/h" % ref, "none (η < 1 at %d km/h)" % d.speeds[-1], n, "R8 cwc.csv", "differs",
              why_miss, [float(d.speeds[-1])])
            return
        ok = within(v, ref, 0.10) if ref > 0 else v == 0
        d.row(sec, q, "%g km/h" % ref, "%.1f km/h" % v, n, "R8 cwc.csv",
              ("agrees within 10 %% (%s)" % pct(v / ref - 1)) if ok and ref > 0 else ("agrees" if ok else
                                                                                     "differs (%s)" % (
                                                                                         pct(v / ref - 1) if ref else "%.0f km/h" % v)),
              "" if ok else why_miss, [v])

    vrow("η_a,G, U = 20 m/s, perfect road", "perfect", "accident", 20.0, 91, VEH_WHY)
    vrow("η_a,G, U = 20 m/s, road A", "A", "accident", 20.0, 84, VEH_WHY)
    rule = ("paper inconsistency: by the paper's own rule (§5.1) a case unsafe at the lowest speed of its "
            "60-140 km/h grid gets V_C = 0, so %s km/h cannot come from that grid (extrapolated?)")
    vb = cw[("B", "accident", 20.0)]
    d.row(sec, "η_a,G, U = 20 m/s, road B", "42 km/h (below the 60 km/h grid)",
          "none" if vb is None else "%.1f km/h" % vb, n, "R8 cwc.csv",
          "agrees with the paper's rule (V_C = 0: η > 1 at 60 km/h)" if vb == 0 else
          "differs: paper inconsistency", (rule % 42) + "; also its percentages are relative to the reduced speed, "
          "not 'with respect to the flat pavement': (91-84)/84 = 8.3 %, (91-42)/42 = 117 %",
          [vb if vb is not None else 140.0])
    vrow("η_c,v centroid, U = 25 m/s, perfect road", "perfect", "comfort_centroid", 25.0, 115, VEH_WHY)
    vrow("η_c,v centroid, U = 25 m/s, road A", "A", "comfort_centroid", 25.0, 106, VEH_WHY)
    vc = cw[("B", "comfort_centroid", 25.0)]
    d.row(sec, "η_c,v centroid, U = 25 m/s, road B", "36 km/h (below the 60 km/h grid)",
          "none" if vc is None else "%.1f km/h" % vc, n, "R8 cwc.csv",
          "agrees with the paper's rule (V_C = 0: η > 1 at 60 km/h)" if vc == 0 else "differs: paper inconsistency",
          (rule % 36) + "; and (115-36)/36 = 219 %, (115-106)/106 = 8.5 %", [vc if vc is not None else 140.0])
    vrow("η_c,v driver, U = 25 m/s, perfect road", "perfect", "comfort_driver", 25.0, 70, VEH_WHY)
    v0 = cw[("A", "comfort_driver", 0.0)]
    ok = v0 is not None and abs(v0 - 120) <= 12
    d.row(sec, "η_c,v driver, U = 0, road A ('uncomfortable above about 120 km/h even without wind')",
          "≈ 120 km/h", "none" if v0 is None else "%.1f km/h" % v0, n, "R8 cwc.csv",
          "agrees within 10 %" if ok else "differs", "" if ok else VEH_WHY, [v0 if v0 is not None else 140.0])
    us_all = sorted({k[2] for k in cw})
    vb_all = [cw[("B", "comfort_driver", u)] for u in us_all]
    allzero = all(v == 0 for v in vb_all)
    d.row(sec, "η_c,v driver, road B: uncomfortable at every U and V (V_C = 0)", "0 at every U",
          ", ".join("U=%g: %s" % (u, "none" if v is None else "%.0f" % v) for u, v in zip(us_all, vb_all)), n,
          "R8 cwc.csv", "agrees" if allzero else "differs", "" if allzero else "open question",
          [v if v is not None else 140.0 for v in vb_all])
    a25 = [cw[(road, "accident", 25.0)] for road in ("perfect", "A", "B")]
    ok = all(v == 0 for v in a25)
    d.row(sec, "η_a,G at U = 25 m/s: accidents at every V and road (V_C = 0)", "0, 0, 0",
          ", ".join("none" if v is None else "%.0f" % v for v in a25) + " (perfect, A, B)", n, "R8 cwc.csv",
          "agrees" if ok else "differs", "" if ok else VEH_WHY, [v if v is not None else 140.0 for v in a25])
    c = cases(os.path.join(out, "cases.csv"))
    return c


# -- Figs. 14-15 ------------------------------------------------------------------------
def figs14_15(d, n_rec):
    """Only the options are run here: the isotropic, unfiltered cases are R8's at U = 20 m/s. The same
    records are the same wind and road realisations in every sweep (streams keyed by seed, purpose and
    record, docs/design.md), so R8's cases are bit for bit those a combined sweep would make."""
    scn = os.path.join(d.src, "scenarios/queensferry-convoy.yaml")
    o14 = os.path.join(d.work, "fig14")
    d.run("R9", [d.wvbi, "sweep", scn, "--wind-speeds", "20", "--roads", "A,B", "--correlations", "full,none",
                 "--speeds-kmh", d.vgrid, "--records", n_rec, "--threads", d.threads, "--out", o14],
          "transverse correlation of the road: full and none, U = 20 m/s, roads A, B (isotropic: R8)", o14)
    o15 = os.path.join(d.work, "fig15")
    d.run("R10", [d.wvbi, "sweep", scn, "--wind-speeds", "20", "--roads", "A,B", "--wheel-radius", "0.3",
                  "--speeds-kmh", d.vgrid, "--records", n_rec, "--threads", d.threads, "--out", o15],
          "disk filter R_W = 0.3 m, U = 20 m/s, roads A, B (R_W = 0: R8)", o15)
    s13 = summary(os.path.join(d.work, "fig13", "summary.csv"))
    s14 = summary(os.path.join(o14, "summary.csv"))
    s15 = summary(os.path.join(o15, "summary.csv"))
    s14.update({k: v for k, v in s13.items() if k[0] == 20.0 and k[1] in ("A", "B")})
    s15.update({k: v for k, v in s13.items() if k[0] == 20.0 and k[1] in ("A", "B")})
    n = str(n_rec)
    sec = "Fig. 14: transverse correlation of the road, U = 20 m/s (R9)"
    m = lambda s, road, corr, r, v, ratio: s[(20.0, road, corr, r, float(v), ratio)]
    for road, paper in [("A", 0.24), ("B", 0.67)]:
        red = [1 - m(s14, road, "full", 0.0, v, "overturning")[0] / m(s14, road, "none", 0.0, v, "overturning")[0]
               for v in d.speeds]
        k = int(np.argmax(red))
        ok = red[k] > 0 and abs(red[k] - paper) <= 0.15
        d.row(sec, "overturning: full correlation below none, largest reduction over V, road " + road,
              "up to %.0f %%" % (100 * paper), "up to %.0f %% (at %d km/h); %s" % (
                  100 * red[k], d.speeds[k], " ".join("%.0f" % (100 * x) for x in red)), n, "R9, R8 summary.csv",
              "agrees within 15 points" if ok else ("differs in size (same sign)" if red[k] > 0 else "differs"),
              "" if ok else ROAD_WHY, red)
        between = [min(m(s14, road, "full", 0.0, v, "overturning")[0], m(s14, road, "none", 0.0, v, "overturning")[0])
                   - 1e-9 <= m(s14, road, "isotropic", 0.0, v, "overturning")[0] <=
                   max(m(s14, road, "full", 0.0, v, "overturning")[0], m(s14, road, "none", 0.0, v, "overturning")[0])
                   + 1e-9 for v in d.speeds]
        d.row(sec, "overturning: isotropic between full and none, road " + road, "yes",
              "at %d/%d speeds" % (sum(between), len(d.speeds)), n, "R9, R8 summary.csv",
              "agrees" if sum(between) >= 0.75 * len(d.speeds) else "differs",
              "" if sum(between) >= 0.75 * len(d.speeds) else "open question", [sum(between)])
        ds = [abs(m(s14, road, "full", 0.0, v, "sideslip")[0] - m(s14, road, "none", 0.0, v, "sideslip")[0]) /
              max(m(s14, road, "none", 0.0, v, "sideslip")[1], 1e-12) for v in d.speeds]
        d.row(sec, "side-slip: full vs none differ by less than 1σ, road " + road, "typically < 1σ",
              "largest %.2fσ, below 1σ at %d/%d speeds" % (max(ds), sum(1 for x in ds if x < 1), len(d.speeds)), n,
              "R9, R8 summary.csv", "agrees" if sum(1 for x in ds if x < 1) >= 0.75 * len(d.speeds) else "differs",
              "" if sum(1 for x in ds if x < 1) >= 0.75 * len(d.speeds) else "open question", ds)
        paper_c = {"A": 0.24, "B": 0.33}[road]
        inc = m(s14, road, "full", 0.0, 70, "comfort_driver")[0] / m(s14, road, "none", 0.0, 70, "comfort_driver")[0] - 1
        ok = inc > 0 and abs(inc - paper_c) <= 0.15
        d.row(sec, "driver-seat η_c,v at 70 km/h: full above none, road " + road, "+%.0f %%" % (100 * paper_c),
              pct(inc, 0), n, "R9, R8 summary.csv", "agrees within 15 points" if ok else
              ("differs in size (same sign)" if inc > 0 else "differs"), "" if ok else ROAD_WHY, [inc])
        dp = max(abs(m(s14, road, corr, 0.0, v, "ped_vertical")[0] / m(s14, road, "isotropic", 0.0, v,
                                                                          "ped_vertical")[0] - 1)
                 for v in d.speeds for corr in ("full", "none"))
        d.row(sec, "pedestrian vertical ratio not influenced by the correlation, road " + road, "not significant",
              "largest change %s" % pct(dp), n, "R9, R8 summary.csv", "agrees" if dp <= 0.05 else "differs",
              "" if dp <= 0.05 else "open question", [dp])
    sec = "Fig. 15: disk filter R_W = 0.3 m, U = 20 m/s (R10)"
    for road in ("A", "B"):
        da = max(abs(m(s15, road, "isotropic", 0.3, v, "accident")[0] - m(s15, road, "isotropic", 0.0, v, "accident")[0])
                 / max(m(s15, road, "isotropic", 0.0, v, "accident")[1], 1e-12) for v in d.speeds)
        d.row(sec, "accident ratio not significantly changed, road " + road, "no significant influence",
              "largest change %.2fσ" % da, n, "R10, R8 summary.csv", "agrees" if da <= 1 else "differs",
              "" if da <= 1 else "open question", [da])
        red = [1 - m(s15, road, "isotropic", 0.3, v, "comfort_driver")[0] / m(s15, road, "isotropic", 0.0, v,
                                                                             "comfort_driver")[0] for v in d.speeds]
        mr = float(np.mean(red))
        ok = all(x > 0 for x in red) and abs(mr - 0.05) <= 0.05
        d.row(sec, "driver-seat η_c,v reduced at every V, by about 5 %, road " + road, "≈ 5 % at every V",
              "%s on average (%s to %s; reduced at %d/%d speeds)" % (pct(mr), pct(min(red)), pct(max(red)),
                                                                     sum(1 for x in red if x > 0), len(red)), n,
              "R10, R8 summary.csv", "agrees within 5 points" if ok else "differs", "" if ok else DISK_WHY, red)
        dp = max(abs(m(s15, road, "isotropic", 0.3, v, "ped_vertical")[0] / m(s15, road, "isotropic", 0.0, v,
                                                                             "ped_vertical")[0] - 1) for v in d.speeds)
        d.row(sec, "pedestrian vertical ratio not influenced, road " + road, "no influence",
              "largest change %s" % pct(dp), n, "R10, R8 summary.csv", "agrees" if dp <= 0.05 else "differs",
              "" if dp <= 0.05 else "open question", [dp])


def coherence(files, seg=10000, dx=0.01):
    """Normalised real cross-spectrum Re S_LW / sqrt(S_LL S_WW) of the two wheel lines (columns 2, 3),
    averaged over Hann-windowed segments of seg points; returns the spatial frequencies, it, the segments."""
    acc = None
    nseg_all = 0
    for f in files:
        a = np.loadtxt(f, delimiter=",", skiprows=1, usecols=(1, 2))
        nseg = len(a) // seg
        w = np.hanning(seg)
        fl = np.fft.rfft(a[:nseg * seg, 0].reshape(nseg, seg) * w, axis=1)
        fw = np.fft.rfft(a[:nseg * seg, 1].reshape(nseg, seg) * w, axis=1)
        p = np.array([np.sum(np.abs(fl) ** 2, 0), np.sum(np.abs(fw) ** 2, 0), np.sum(np.real(fl * np.conj(fw)), 0)])
        acc = p if acc is None else acc + p
        nseg_all += nseg
    return np.fft.rfftfreq(seg, dx), acc[2] / np.sqrt(acc[0] * acc[1]), nseg_all


def road_model(d):
    """The road surface itself: the isotropic coherence (docs/reference.md §4, Eq. 2-4) and the disk filter (Eq. 21)."""
    scn = os.path.join(d.src, "scenarios/queensferry-convoy.yaml")
    sec = "Figs. 14-15: the road model (analytic references, not paper figures)"
    recs = [1] if d.smoke else [1, 2, 3, 4]
    rho = 2.2  # the truck's wheel lines, 2b
    files = []
    for rec in recs:
        f = os.path.join(d.work, "road", "iso_r%d.csv" % rec)
        os.makedirs(os.path.dirname(f), exist_ok=True)
        d.run("R11", [d.wvbi, "pavement", scn, "--record", rec, "--out", f],
              "road A surface, record %d: the truck's two wheel lines 2.2 m apart" % rec, f)
        files.append(f)
    nfreq, gam, nseg = coherence(files)
    rows = []
    for n0 in (0.02, 0.05, 0.1, 0.2, 0.5):
        i = int(np.argmin(np.abs(nfreq - n0)))
        band = slice(max(i - 2, 1), i + 3)
        x = 2 * math.pi * n0 * rho
        rows.append((n0, float(np.mean(gam[band])), x * k1(x)))
    err = max(abs(a - b) for _, a, b in rows)
    tol = 3 / math.sqrt(5 * nseg)  # three standard errors of a band of 5 bins
    d.row(sec, "isotropic coherence of two lines 2.2 m apart, γ = x K1(x), x = 2πnρ (docs/reference.md §4)",
          "x K1(x): " + ", ".join("%.3f" % b for _, _, b in rows) + " at n = 0.02, 0.05, 0.1, 0.2, 0.5 c/m",
          ", ".join("%.3f" % a for _, a, _ in rows) + " (estimated from %d segments of 100 m)" % nseg,
          str(len(recs)), "R11 (cross-spectrum of r_leeward_m, r_windward_m)",
          "agrees within %.2f (3 standard errors)" % tol if err <= tol else "differs (%.2f)" % err,
          "the paper's Eq. 3 would give √γ (docs/reference.md §10); wvbi synthesises the isotropic cross-spectrum"
          if err <= tol else "open question", [a for _, a, _ in rows])
    band = (nfreq >= 0.05) & (nfreq <= 2.0)
    for corr, want in (("full", 1.0), ("none", 0.0)):
        f = os.path.join(d.work, "road", corr + ".csv")
        d.run("R11", [d.wvbi, "pavement", scn, "--record", 1, "--correlation", corr, "--out", f],
              "road A, record 1, correlation " + corr, f)
        _, g, ns = coherence([f])
        mg = float(np.mean(g[band]))
        tol = 1e-9 if want == 1 else 3 / math.sqrt(ns * band.sum())
        ok = abs(mg - want) <= tol
        d.row(sec, "wheel lines with correlation '%s': mean coherence over n = 0.05-2 cycles/m" % corr,
              "%g" % want, "%.4f" % mg, "1", "R11", ("agrees within %.2g" % tol) if ok else "differs",
              "" if ok else "open question", [mg])
    text = ("# Road B with the disk tyre filter R_W = 0.3 m (paper Eq. 21, Fig. 4b).\n"
            "name: disk\nbridge:\n  model: queensferry-like\n  max_frequency_hz: 2.7\n"
            "pavement:\n  road: B\n  correlation: isotropic\n  wheel_radius_m: 0.3\n"
            "traffic:\n  kind: convoy\n  convoy:\n    model: truck12\n")
    scn2 = d.scenario("disk.yaml", text)
    f = os.path.join(d.work, "road", "disk.csv")
    d.run("R12", [d.wvbi, "pavement", scn2, "--record", 1, "--out", f], "road B, record 1, disk filter 0.3 m", f)
    a = np.loadtxt(f, delimiter=",", skiprows=1, usecols=(1, 2, 3, 4))
    r, rf = a[:, 0], a[:, 2]
    below = float(np.min(rf - r))
    rms = float(np.std(rf) / np.std(r))
    # high spatial frequencies are attenuated: RMS of the first differences over 1 cm
    dr = float(np.std(np.diff(rf)) / np.std(np.diff(r)))
    d.row(sec, "disk filter (Eq. 21 as corrected, docs/reference.md §10): the disk rides on the profile, r̄ ≥ r",
          "r̄ = max_P [r(x_P) + √(R² − d²)] − R ≥ r", "min(r̄ − r) = %.2e m; RMS r̄/r = %.4f; RMS of 1 cm "
          "slopes r̄/r = %.3f" % (below, rms, dr), "1", "R12", "agrees" if below >= -1e-9 and dr < 1 else "differs",
          "the printed Eq. 21, r + √(R² + d²), is a misprint (docs/reference.md §10); the paper's |r̄| ≤ |r| (§5.3) "
          "does not hold pointwise: a disk bridges the hollows (r̄ ≥ r) and smooths only the short waves, so the "
          "RMS hardly changes on an n^-2 road", [below, rms, dr])


# -- the report -------------------------------------------------------------------------
def cell(s):
    return str(s).replace("|", "\\|").replace("\n", " ")


def write_report(d, path, seconds):
    ver = subprocess.run([d.wvbi, "--version"], stdout=subprocess.PIPE, universal_newlines=True).stdout.strip()
    git = subprocess.run(["git", "-C", d.src, "rev-parse", "--short", "HEAD"], stdout=subprocess.PIPE,
                         stderr=subprocess.DEVNULL, universal_newlines=True).stdout.strip() or "unknown"
    dirty = subprocess.run(["git", "-C", d.src, "status", "--porcelain", "--untracked-files=no"],
                           stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, universal_newlines=True).stdout.strip()
    L = []
    L.append("# wvbi against the reference paper\n")
    L.append("Generated by `scripts/validate.py`%s (`make validate`): every number below comes from the wvbi runs "
             "listed at the end, made by that script; nothing is typed in. Do not edit by hand: rerun it.\n" %
             (" --smoke" if d.smoke else ""))
    L.append("- wvbi: %s, source commit %s%s" % (ver, git, " (with local changes)" if dirty else ""))
    L.append("- machine: %s, %d cores; the runs took %.0f s (%.1f min) in all%s" % (
        os.uname().nodename, os.cpu_count() or 0, seconds, seconds / 60,
        (" (%d of the %d runs were made by an earlier invocation and reused, WVBI_VALIDATE_REUSE=1; their "
         "times are those logged then, or wvbi's own in their manifest.yaml)" % (d.n_reused, len(d.runs)))
        if d.n_reused else ""))
    L.append("- records: %s" % ("2 (smoke run: the verdicts of 2 records are not meaningful)" if d.smoke else
                                "N_r = 100 for Figs. 5-8 (the paper's bootstrap sample, §4.1), N_r = 20 (the paper's "
                                "N_r,ref) for Figs. 12-15 and the critical speeds"))
    L.append("- the paper: A. Camara et al., \"Complete framework of wind-vehicle-bridge interaction with random road "
             "surfaces\", *Journal of Sound and Vibration* 458 (2019) 197–217; its known misprints: "
             "docs/reference.md §10.")
    L.append("- verdicts: *agrees within X* (the tolerance used); *differs*, and why: a paper inconsistency, a "
             "labelled assumption (named in docs/model.md or docs/pedestrian-limits.md), or an open question.\n")
    counts = {}
    for r in d.rows:
        k = next((w for w in ("agrees", "differs") if r["verdict"].startswith(w)), r["verdict"].split(" ")[0])
        counts[k] = counts.get(k, 0) + 1
    L.append("Summary: %d rows; %s.\n" % (len(d.rows), ", ".join("%d %s" % (v, k) for k, v in sorted(counts.items()))))
    sec = None
    for r in d.rows:
        if r["section"] != sec:
            sec = r["section"]
            L.append("\n## %s\n" % sec)
            L.append("| quantity | paper | wvbi | N_r | run | verdict | why |")
            L.append("|---|---|---|---|---|---|---|")
        L.append("| %s |" % " | ".join(cell(r[k]) for k in ("quantity", "paper", "wvbi", "n_r", "run", "verdict",
                                                              "why")))
    L.append("\n## Paper inconsistencies met on the way\n")
    L.append("- Fig. 13, §5.1: the road-B critical speeds 42 km/h (accident, U = 20) and 36 km/h (centroid "
             "comfort, U = 25) lie below the 60-140 km/h speed grid, where the paper's own rule gives V_C = 0.")
    L.append("- §5.1: the reductions 8.3 %, 117 %, 8.5 % and 219 % are relative to the reduced speed, not 'with "
             "respect to the flat pavement' (which would be 7.7 %, 54 %, 7.8 % and 69 %).")
    L.append("- Table 1 and Table 2: the roll frequencies 2.86 and 14.51 Hz do not follow from Table 2 read "
             "literally (2.56 and 8.20 Hz); docs/reference.md §2.")
    L.append("- §3 and Table 2: the truck is 8 m long in §3 and 13.45 m in Table 2.")
    L.append("- Eq. 13 (side-slip), Eq. 3 (second wheel line), Eq. 21 (disk model): misprints, "
             "docs/reference.md §10.\n")
    L.append("## Runs\n")
    L.append("`$WORK` is the work folder (`%s` for this report); commands run from the source tree, `wvbi` is the "
             "program of the build tree. Times are wall-clock on the machine above.\n" %
             ("<build>/validate-smoke" if d.smoke else "<build>/validate"))
    L.append("| run | what | command | s |")
    L.append("|---|---|---|---|")
    for rid, cmd, dt, what in d.runs:
        L.append("| %s | %s | `%s` | %s |" % (rid, cell(what), cmd.replace("|", "\\|"),
                                            "%.1f" % dt if math.isfinite(dt) else "—"))
    for name, text in getattr(d, "derived", []):
        L.append("\n`$WORK/%s`, written by the script:\n\n```yaml\n%s```" % (name, text))
    with open(path, "w") as f:
        f.write("\n".join(L) + "\n")


SECTIONS = ["Table 1", "§4.2", "Figs. 5-8", "Fig. 8", "Cabin", "Fig. 12", "Fig. 13", "Fig. 14:", "Fig. 15",
            "Figs. 14-15"]


def check_rows(d):
    bad = ["no rows of section '%s'" % p for p in SECTIONS if not any(r["section"].startswith(p) for r in d.rows)]
    for r in d.rows:
        vals = r["values"]
        if not r["verdict"] or not vals or not all(isinstance(v, (int, float)) and math.isfinite(v) for v in vals):
            bad.append(r["quantity"])
        if r["verdict"].startswith("differs") and not r["why"]:
            bad.append(r["quantity"] + " (differs without a reason)")
    return bad


def main():
    ap = argparse.ArgumentParser(description="wvbi against the reference paper: writes docs/validation.md")
    ap.add_argument("--wvbi", required=True, help="the wvbi program (build tree)")
    ap.add_argument("--src", default=os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
    ap.add_argument("--work", help="work folder (default: validate or validate-smoke beside the wvbi program)")
    ap.add_argument("--report", help="the report (default: WORK/validation.md)")
    ap.add_argument("--smoke", action="store_true", help="2 records, fewer wind speeds: every row, quickly")
    ap.add_argument("--records", type=int, help="records of Figs. 5-8 (default 100; smoke 2)")
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--nice", type=int, default=None, help="niceness increment (default 10 for the full run)")
    a = ap.parse_args()
    if not os.access(a.wvbi, os.X_OK):
        ap.error("--wvbi %s: not an executable program" % a.wvbi)
    if a.records is not None and a.records < 2:
        ap.error("--records: expected at least 2, found %d" % a.records)
    if a.threads < 1:
        ap.error("--threads: expected at least 1, found %d" % a.threads)
    a.work = a.work or os.path.join(os.path.dirname(os.path.abspath(a.wvbi)),
                                    "validate-smoke" if a.smoke else "validate")
    nice = a.nice if a.nice is not None else (0 if a.smoke else 10)
    if nice:
        os.nice(nice)
    d = Driver(a)
    n5 = a.records or (2 if a.smoke else 100)
    n_ref = 2 if a.smoke else 20
    t0 = time.time()
    try:
        table1(d)
        side_force(d)
        c5 = figs5_8(d, n5)
        fig12(d, n_ref)
        c13 = fig13(d, n_ref)
        pitch(d, c5, c13)
        figs14_15(d, n_ref)
        road_model(d)
    except (RuntimeError, KeyError, OSError, ValueError) as e:
        sys.stderr.write("validate: %s: %s\n" % (type(e).__name__, e))
        return 1
    # the pitch rows were made after Fig. 13 (they need its U = 0 runs): show them after Figs. 5-8
    d.rows.sort(key=lambda r: next(i for i, p in enumerate(SECTIONS) if r["section"].startswith(p)))
    report = a.report or os.path.join(d.work, "validation.md")
    total = time.time() - t0
    if d.n_reused:
        total = sum(dt for _, _, dt, _ in d.runs if math.isfinite(dt))
    write_report(d, report, total)
    with open(os.path.join(d.work, "validation.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["section", "quantity", "paper", "wvbi", "n_r", "run", "verdict", "why", "finite"])
        for r in d.rows:
            fin = all(math.isfinite(v) for v in r["values"]) and bool(r["values"])
            w.writerow([r[k] for k in ("section", "quantity", "paper", "wvbi", "n_r", "run", "verdict", "why")] +
                       [int(fin)])
    bad = check_rows(d)
    sys.stderr.write("validate: %d rows in %s (%.0f s)\n" % (len(d.rows), report, time.time() - t0))
    if bad:
        sys.stderr.write("validate: rows without finite numbers or a verdict: %s\n" % "; ".join(bad))
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
