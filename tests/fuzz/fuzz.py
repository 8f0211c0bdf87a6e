#!/usr/bin/python3
"""Fuzzing of wvbi's parsers within a time budget (tests/fuzz/README.md).

Two parts share the budget:
  - the libFuzzer harnesses of the in-process parsers (fuzz_scenario,
    fuzz_modes, fuzz_vehicle, fuzz_replay, fuzz_accel), each on a corpus
    seeded from the shipped files;
  - a scripted mutator of those files for the sanitizer build of the wvbi
    command: `wvbi check` on every case, then on the cases it accepts
    `wvbi run --setup-only` (the property: what check accepts, the run's
    set-up must not refuse, exit 2) and a short `wvbi run` (one record, one
    speed, on shrunk scenarios), `wvbi assess-accel` on acceleration tables;
    a small SUMO scenario (tests/cli/small_net.sh) with its sumocfg, routes,
    additional file, network and axis mutated.

A finding is a crash, a sanitizer report (ASan, LSan, UBSan), a hang over
--timeout seconds, an exit code outside {0, 1, 2}, a non-finite number in a
results file, or a harness's own check (tests/fuzz/fuzz_util.h). Each is kept
under FINDINGS with the input and, for the mutator, a repro.sh; the exit code
is 1 when there is any.

usage: fuzz.py --fuzz-build DIR --src DIR --seconds N [--seed S] [--work DIR]
               [--findings DIR] [--only NAME,...] [--timeout S]
Standard library only; run with Debian's /usr/bin/python3.
"""
import argparse
import csv
import difflib
import glob
import math
import os
import random
import re
import shutil
import subprocess
import sys
import tempfile
import time

HARNESSES = ["fuzz_scenario", "fuzz_modes", "fuzz_vehicle", "fuzz_replay", "fuzz_accel"]
# Share of the budget of each harness; the mutator has the rest.
HARNESS_SHARE = 0.125
# LeakSanitizer's suppressions of third-party leaks (libsumo's xerces and ICU): tests/fuzz/lsan.supp
def sanitizer_env(src):
    return dict(os.environ, ASAN_OPTIONS="detect_leaks=1", UBSAN_OPTIONS="print_stacktrace=1",
                LSAN_OPTIONS="suppressions=%s:print_suppressions=0" % os.path.join(src, "tests/fuzz/lsan.supp"))


SANITIZER = re.compile(r"ERROR: AddressSanitizer|ERROR: LeakSanitizer|runtime error:|UndefinedBehaviorSanitizer|"
                       r"AddressSanitizer:DEADLYSIGNAL")
NONFINITE = re.compile(r"(?i)^\s*[-+]?(nan|inf|infinity)\s*$")


# ---- seeds ---------------------------------------------------------------------------

def read(path):
    with open(path, "rb") as f:
        return f.read()


def write(path, data):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "wb") as f:
        f.write(data if isinstance(data, bytes) else data.encode("latin-1", errors="replace"))


def short_deck(src):
    """tests/data/short-deck.yaml with records short enough for one case in
    a few seconds under ASan (40 s of wind, one vehicle at 80 km/h)."""
    text = read(os.path.join(src, "tests/data/short-deck.yaml")).decode("latin-1")
    text = text.replace("duration_s: 120", "duration_s: 40")
    return text.replace("count: 2", "count: 1")


def bridge_section(text):
    """The bridge: section of a scenario text (up to the next top-level key)."""
    lines, out, inside = text.splitlines(True), [], False
    for line in lines:
        if line.startswith("bridge:"):
            inside = True
        elif inside and line[:1] not in (" ", "\n", "#", ""):
            break
        if inside:
            out.append(line)
    return "".join(out)


def shrunk_scenarios(src):
    """The scenarios of the mutator's cases, all on the short deck's 300 m
    (their files are beside them in every case folder)."""
    sd = short_deck(src)
    deck = bridge_section(sd)
    deck_part = deck[deck.index("  deck:"):]
    imp = "bridge:\n  model: import\n  import:\n    frequencies: f.csv\n    shapes: s.csv\n" + deck_part
    rest = sd[sd.index("wind:"):]
    return {
        "short-deck.yaml": sd,
        "short-import.yaml": "name: short-import\n" + imp + rest,
        "short-vehicle.yaml": "name: short-vehicle\n" + imp + rest.replace("direction: backward}", "direction: backward, model: veh.yaml}"),
        # the recording's geometry is the default deck's (3 lanes a direction,
        # 340 m platforms) on the short deck's modes, as in fuzz_replay.c
        "short-replay.yaml": ("name: short-replay\n" + imp[:imp.index("  deck:")] + "wind:\n  mean_speed_ms: 15\n  duration_s: 40\n"
                              "pavement:\n  road: B\ntraffic:\n  kind: replay\n  replay: rec.csv\n  max_vehicles: 64\n"
                              "vehicles:\n  - {match: passenger, model: car}\n  - {match: truck, model: truck12}\n"
                              "  - {match: bus, model: bus}\nanalysis:\n  records: 1\n  duration_s: 10\n"),
    }


def accel_table(n=96, dt=0.01):
    rows = ["t_s,a_z_ms2,a_y_ms2"]
    for i in range(n):
        t = i * dt
        rows.append("%.10g,%.10g,%.10g" % (t, 0.31 * math.sin(2 * math.pi * 1.7 * t), 0.07 * math.cos(2 * math.pi * 0.9 * t)))
    return "\n".join(rows) + "\n"


def modes_pair(wvbi, src, work):
    """frequencies.csv and shapes.csv of the short deck, written by wvbi modes."""
    out = os.path.join(work, "modes")
    scn = os.path.join(work, "short-deck.yaml")
    write(scn, short_deck(src))
    r = subprocess.run([wvbi, "modes", scn, "--out", out, "--no-plot"], capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit("fuzz: wvbi modes on the short deck failed: " + r.stderr)
    return read(os.path.join(out, "frequencies.csv")), read(os.path.join(out, "shapes.csv"))


def vehicle_seeds(src):
    """The shipped vehicle files, their aero table named as it is beside them in a case."""
    out = {}
    for p in sorted(glob.glob(os.path.join(src, "data/vehicles/*.yaml"))):
        text = read(p).decode("latin-1")
        out[os.path.basename(p)] = re.sub(r"aero: \.\./vehicle_aero/", "aero: ", text)
    return out


SUMO_FILES = ["c.sumocfg", "r.rou.xml", "t.add.xml", "n.net.xml", "s.yaml"]


def sumo_seed(src, work):
    """The small SUMO scenario of the CLI tests (tests/cli/small_net.sh, two
    ways), its routes not gzipped: the files of the SUMO cases."""
    d = os.path.join(work, "small-net")
    r = subprocess.run(["bash", "-c", 'src="$1"; fail=0; . "$src/tests/cli/small_net.sh"; small_net "$2" 0 two-way; exit $fail',
                        "small_net", src, d], capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit("fuzz: the small SUMO scenario (tests/cli/small_net.sh): " + r.stdout + r.stderr)
    import gzip
    write(os.path.join(d, "r.rou.xml"), gzip.decompress(read(os.path.join(d, "r.rou.xml.gz"))))
    write(os.path.join(d, "c.sumocfg"), read(os.path.join(d, "c.sumocfg")).replace(b"r.rou.xml.gz", b"r.rou.xml"))
    return {k: read(os.path.join(d, k)).decode("latin-1") for k in SUMO_FILES}


def seeds(wvbi, src, work):
    freq, shapes = modes_pair(wvbi, src, work)
    s = {
        "scenario": {os.path.basename(p): read(p).decode("latin-1") for p in
                     sorted(glob.glob(os.path.join(src, "scenarios/*.yaml")))},
        "shrunk": shrunk_scenarios(src),
        "freq": {"frequencies.csv": freq.decode("latin-1"), "tiny-f.csv": "mode,frequency_hz,damping_ratio,kind\n1,0.75,0.01,vertical\n"},
        "shapes": {"shapes.csv": shapes.decode("latin-1"), "tiny-s.csv": "x_m,p_1,h_1,alpha_1\n0,0,0,0\n150,0,0.0021,0\n300,0,0,0\n"},
        "vehicle": vehicle_seeds(src),
        "replay": {"replay.csv": read(os.path.join(src, "tests/fuzz/seeds/replay.csv")).decode("latin-1")},
        "accel": {"accel.csv": accel_table()},
        "sumo": sumo_seed(src, work),
    }
    s["scenario"].update(s["shrunk"])
    return s


def corpora(sd, work, src):
    """A corpus folder per harness (written to by libFuzzer) and its dictionary."""
    c = {}
    def fill(name, files):
        d = os.path.join(work, "corpus", name)
        os.makedirs(d, exist_ok=True)
        for k, v in files.items():
            write(os.path.join(d, k), v)
        c[name] = d
    fill("fuzz_scenario", sd["scenario"])
    pairs = {"short-deck": sd["freq"]["frequencies.csv"] + "====\n" + sd["shapes"]["shapes.csv"],
             "tiny": sd["freq"]["tiny-f.csv"] + "====\n" + sd["shapes"]["tiny-s.csv"]}
    fill("fuzz_modes", pairs)
    fill("fuzz_vehicle", {k: v.replace("aero: ", "aero: ../vehicle_aero/") for k, v in sd["vehicle"].items()})
    fill("fuzz_replay", sd["replay"])
    fill("fuzz_accel", sd["accel"])
    # Dictionaries: the keys and words of the seeds, and YAML's and CSV's syntax.
    words = set()
    for files in (sd["scenario"], sd["vehicle"]):
        for v in files.values():
            words.update(re.findall(r"[A-Za-z_][A-Za-z0-9_]*:", v))
    yaml = sorted(words) + ["- ", ": ", "[", "]", "{", "}", "&a ", "*a", "<<: ", "!!str ", "!!int ", "---\n", "...\n",
                            ".nan", ".inf", "-.inf", "~", "null", "18446744073709551616", "1e400", "-1", "0x10", "010",
                            "f.csv", "s.csv", "r.csv", "p.csv", "sumo.cfg", "import", "fe", "replay", "convoy",
                            "twelve-dof", "quarter-car", "moving-force", "'", "\"", "|\n", ">\n", "#"] + SPECIAL_NUMBERS
    csv = ["mode", "frequency_hz", "damping_ratio", "kind", "x_m", "p_1", "h_1", "alpha_1", "t_s", "a_z", "\"", ",",
           "\r\n", "\xef\xbb\xbf", "nan", "inf", "1e300", "-0", "1e-320", "west_f", "deck_f", "east_b", "deck_b",
           "passenger", "truck", "bus", "-", "vertical", "lateral", "torsional", "coupled", "===="] + SPECIAL_NUMBERS
    def dict_file(name, toks):
        p = os.path.join(work, "dict", name + ".dict")
        os.makedirs(os.path.dirname(p), exist_ok=True)
        with open(p, "w", encoding="latin-1") as f:
            for t in toks:
                f.write('"%s"\n' % "".join("\\x%02x" % b if b < 32 or b > 126 or b in (34, 92) else chr(b)
                                           for b in t.encode("latin-1", "replace")))
        return p
    dicts = {"fuzz_scenario": dict_file("yaml", yaml), "fuzz_vehicle": dict_file("vehicle", yaml)}
    for h in ("fuzz_modes", "fuzz_replay", "fuzz_accel"):
        dicts[h] = dict_file(h, csv)
    return c, dicts


# ---- libFuzzer harnesses -------------------------------------------------------------

def run_harness(exe, corpus, dictionary, seconds, seed, timeout, findings, log, src):
    name = os.path.basename(exe)
    prefix = os.path.join(findings, name + "-")
    cmd = [exe, "-max_total_time=%d" % max(1, int(round(seconds))), "-timeout=%d" % timeout, "-rss_limit_mb=2048",
           "-seed=%d" % seed, "-dict=" + dictionary, "-artifact_prefix=" + prefix, "-print_final_stats=1",
           "-max_len=65536", "-use_value_profile=1", corpus]
    before = set(glob.glob(prefix + "*"))
    t0 = time.time()
    with open(log, "w") as lf:
        r = subprocess.run(cmd, stdout=lf, stderr=subprocess.STDOUT, env=sanitizer_env(src),
                           timeout=seconds + 4 * timeout + 60)
    dt = time.time() - t0
    text = open(log, errors="replace").read()
    m = re.search(r"stat::number_of_executed_units:\s*(\d+)", text) or re.search(r"Done (\d+) runs", text)
    runs = int(m.group(1)) if m else 0
    arts = sorted(set(glob.glob(prefix + "*")) - before)
    found = []
    if r.returncode != 0 or arts:
        why = re.findall(r"FINDING: .*|SUMMARY: .*|==\d+== ERROR: .*|ERROR: libFuzzer: .*|.*runtime error: .*", text)
        found.append({"where": name, "what": (why[0] if why else "exit code %d" % r.returncode).strip(),
                      "input": arts[0] if arts else None, "log": log,
                      "repro": "%s %s" % (exe, arts[0] if arts else "")})
    return runs, dt, found


# ---- the CLI mutator -----------------------------------------------------------------

SPECIAL_NUMBERS = ["1e308", "1e309", "-1e308", "1e400", "1e-320", "5e-324", "0", "-0", "-1", "-7.5", "nan", "NaN",
                   ".nan", ".inf", "-.inf", "inf", "-inf", "infinity", "18446744073709551616", "18446744073709551615",
                   "9223372036854775808", "4294967296", "4294967295", "2147483648", "0x10", "010", "1_000", "+5",
                   "1e", ".", "1.2.3", "1,5", "99999999999999999999999999", "1e-300", "123456789012"]
TYPE_SWAPS = ["[{v}]", "{{a: {v}}}", "'{v}'", "", "~", "null", "true", "[]", "{{}}", "\n  - {v}", "abc",
              "!!binary AAAA", "!!str {v}", "{v} {v}", "\"{v}\\u0000\"", "*undefined", "&a {v}", "|\n  {v}", "- {v}"]
CSV_FIELDS = SPECIAL_NUMBERS + ["", "\"\"", "\"1,2\"", "\"a\"\"b\"", "\"x\ny\"", "x" * 5000, "\x00", "1\x00garbage",
                                "\xef\xbb\xbf1", " 1", "1 ", "\t1", "-"]


class Mutator:
    def __init__(self, rng):
        self.rng = rng

    def nesting(self):
        r = self.rng
        d = r.choice([8, 64, 65, 200, 1000, 5000]) if r.random() < 0.95 else 100000
        kind = r.randrange(3)
        if kind == 0:
            return "[" * d + "1" + "]" * d
        if kind == 1:
            return "{a: " * d + "1" + "}" * d
        return "\n" + "".join("  " * (i + 2) + "k%d:\n" % i for i in range(min(d, 2000))) + "  " * (min(d, 2000) + 2) + "1"

    def aliases(self, text):
        r = self.rng
        k = r.randrange(4)
        if k == 0:  # billion laughs: each level a list of ten of the previous
            lol = "lol0: &l0 [1, 1, 1, 1, 1, 1, 1, 1, 1, 1]\n" + "".join(
                "lol%d: &l%d [%s]\n" % (i, i, ", ".join(["*l%d" % (i - 1)] * 10)) for i in range(1, r.randrange(2, 9)))
            return lol + text
        lines = text.splitlines(True)
        vals = [i for i, l in enumerate(lines) if re.match(r"^\s*[\w.]+: \S", l)]
        if len(vals) < 2:
            return text
        a, b = sorted(r.sample(vals, 2))
        key_a = lines[a].split(":", 1)
        if k == 1:  # a value anchored, then aliased by another key
            lines[a] = key_a[0] + ": &x" + key_a[1]
            key_b = lines[b].split(":", 1)
            lines[b] = key_b[0] + ": *x\n"
        elif k == 2:  # a merge key
            lines.insert(b, re.match(r"^\s*", lines[b]).group(0) + "<<: *x\n")
            lines[a] = key_a[0] + ": &x" + key_a[1]
        else:  # an anchored key
            lines[a] = "&k " + lines[a].lstrip() if not lines[a].startswith(" ") else lines[a]
        return "".join(lines)

    def mutate_text(self, text, csv):
        r = self.rng
        ops = ["flip", "insert", "truncate", "dup", "delete", "swap", "number", "splice"]
        ops += ["field", "bom", "crlf", "nul", "column"] if csv else ["type", "nesting", "alias"]
        op = r.choice(ops)
        lines = text.splitlines(True) or [""]
        if op == "flip" and text:
            b = bytearray(text.encode("latin-1", "replace"))
            for _ in range(r.randrange(1, 4)):
                i = r.randrange(len(b))
                b[i] ^= 1 << r.randrange(8)
            return op, b.decode("latin-1")
        if op == "insert":
            i = r.randrange(len(text) + 1)
            return op, text[:i] + r.choice(["\x00", "\r", "'", "\"", "\t", "#", ":", "-", "[", "{", "&", "*", "!", "%",
                                             "\xef\xbb\xbf", "\n", " ", ",", "\\"]) + text[i:]
        if op == "truncate":
            return op, text[:r.randrange(len(text) + 1)]
        if op == "dup":
            i = r.randrange(len(lines))
            lines.insert(r.randrange(len(lines) + 1), lines[i])
            return op, "".join(lines)
        if op == "delete":
            del lines[r.randrange(len(lines))]
            return op, "".join(lines)
        if op == "swap" and len(lines) > 1:
            i, j = r.sample(range(len(lines)), 2)
            lines[i], lines[j] = lines[j], lines[i]
            return op, "".join(lines)
        if op == "number":
            nums = list(re.finditer(r"(?<![\w.])[-+]?\d+(\.\d*)?([eE][-+]?\d+)?(?![\w.])", text))
            if nums:
                m = r.choice(nums)
                return op, text[:m.start()] + r.choice(SPECIAL_NUMBERS) + text[m.end():]
        if op == "type":
            vals = [m for m in re.finditer(r"(?m)(?<=: )[^\s{\[#][^\n#,}]*", text)]
            if vals:
                m = r.choice(vals)
                return op, text[:m.start()] + r.choice(TYPE_SWAPS).format(v=m.group(0).strip()) + text[m.end():]
        if op == "nesting":
            vals = [m for m in re.finditer(r"(?m)(?<=: )[^\s{\[#][^\n#]*$", text)]
            if vals:
                m = r.choice(vals)
                return op, text[:m.start()] + self.nesting() + text[m.end():]
        if op == "alias":
            return op, self.aliases(text)
        if op == "field" and len(lines) > 1:
            i = r.randrange(len(lines))
            f = lines[i].rstrip("\r\n").split(",")
            f[r.randrange(len(f))] = r.choice(CSV_FIELDS)
            lines[i] = ",".join(f) + "\n"
            return op, "".join(lines)
        if op == "column" and lines:
            i = r.randrange(len(lines))
            f = lines[i].rstrip("\r\n").split(",")
            if r.random() < 0.5 and len(f) > 1:
                del f[r.randrange(len(f))]
            else:
                f.insert(r.randrange(len(f) + 1), r.choice(CSV_FIELDS[:8]))
            lines[i] = ",".join(f) + "\n"
            return op, "".join(lines)
        if op == "bom":
            return op, "\xef\xbb\xbf" + text
        if op == "crlf":
            return op, text.replace("\n", r.choice(["\r\n", "\r", "\n\n"]))
        if op == "nul" and text:
            i = r.randrange(len(text))
            return op, text[:i] + "\x00" + "garbage"[:r.randrange(8)] + text[i:]
        if op == "splice":
            return op, text  # filled in by the caller with a line of another seed
        return "flip", self.mutate_text(text, csv)[1] if text else text

    def mutate(self, text, csv, donors):
        ops = []
        for _ in range(self.rng.choice([1, 1, 1, 2, 3])):
            op, text = self.mutate_text(text, csv)
            if op == "splice" and donors:
                donor = self.rng.choice(donors).splitlines(True)
                lines = text.splitlines(True)
                if donor:
                    lines.insert(self.rng.randrange(len(lines) + 1), self.rng.choice(donor))
                text = "".join(lines)
            ops.append(op)
        return ops, text


def run_cli(cmd, cwd, timeout, env, retry=True):
    """(exit code or None for a hang, stdout, stderr, seconds). A case over the
    limit runs once more, so that a busy machine is not taken for a hang."""
    t0 = time.time()
    try:
        r = subprocess.run(cmd, cwd=cwd, capture_output=True, timeout=timeout, env=env)
        return r.returncode, r.stdout.decode(errors="replace"), r.stderr.decode(errors="replace"), time.time() - t0
    except subprocess.TimeoutExpired as e:
        if retry:
            return run_cli(cmd, cwd, timeout, env, retry=False)
        out = (e.stdout or b"").decode(errors="replace")
        err = (e.stderr or b"").decode(errors="replace")
        return None, out, err, time.time() - t0


# A crash whose first frames are in SUMO or the libraries it parses with is
# SUMO's own (listed apart and reported upstream, not counted as wvbi's).
UPSTREAM = re.compile(r"lib(sumocpp|tracicpp|xerces-c|proj|gdal|fox)")


def upstream_crash(err, rc=None):
    # an assertion of SUMO's own source (Debian builds SUMO with them): "wvbi: ./src/netload/X.cpp:395: ... Assertion"
    if rc == -6 and re.search(r"^\S+: \./src/[\w/]+\.(cpp|h):\d+: .*Assertion", err, re.M):
        return True
    frames = re.findall(r"^\s*#([0-3]) 0x[0-9a-f]+ in .*$", err, re.M)
    lines = [l for l in err.splitlines() if re.match(r"^\s*#[0-3] 0x", l)]
    return bool(frames) and bool(re.search(r"AddressSanitizer: (SEGV|stack-overflow|heap-buffer|heap-use|ABRT)|"
                                           r"AddressSanitizer:DEADLYSIGNAL", err)) and \
        any(UPSTREAM.search(l) for l in lines[:4]) and not any("/src/" in l for l in lines[:2])


# An input that check cannot know before SUMO runs (issue 28 moves it into
# check): a vehicle type SUMO meets only as its routes load.
KNOWN_GAP = re.compile(r"SUMO vehicle type '.*' \(vClass .*\) is not mapped to a vehicle model")


def cli_problem(rc, err):
    if rc is None:
        return "hang: no answer within the time limit"
    m = SANITIZER.search(err)
    if m:
        lines = [l for l in err.splitlines() if SANITIZER.search(l) or l.startswith("SUMMARY")]
        return "sanitizer: " + (lines[0] if lines else m.group(0)).strip()
    if rc < 0:
        return "killed by signal %d" % -rc
    if rc not in (0, 1, 2):
        return "exit code %d" % rc
    return None


# Text columns of the results (docs/formats.md): a SUMO id may well be "inf".
TEXT_COLUMNS = {"case", "scenario", "road", "correlation", "ratio", "vehicle_id", "vehicle_model", "vclass", "direction",
                "line", "id", "type", "edge"}


def nonfinite_output(out_dir):
    for p in sorted(glob.glob(os.path.join(out_dir, "**", "*.csv"), recursive=True)):
        with open(p, errors="replace", newline="") as f:
            rows = csv.reader(f)
            header = next(rows, [])
            numeric = [i for i, h in enumerate(header) if h not in TEXT_COLUMNS]
            for n, row in enumerate(rows, 2):
                for i in numeric:
                    if i < len(row) and NONFINITE.search(row[i]):
                        return "non-finite output: %s:%d: column %s = %s" % (os.path.relpath(p, out_dir), n, header[i], row[i])
    return None


def short_enough(check_out):
    """The check's summary of a case that runs in a few seconds under ASan."""
    m = re.search(r"deck\s+([\d.]+) m long.*platforms (\d+) m \+ (\d+) m", check_out)
    w = re.search(r"wind\s+U = [\d.]+ m/s.*, (\d+) s$", check_out, re.M)
    dt = re.search(r"analysis\s+dt = ([\d.e+-]+) s", check_out)
    if not (m and w and dt):
        return False
    road = float(m.group(1)) + float(m.group(2)) + float(m.group(3))
    if road > 1000 or float(w.group(1)) > 60 or float(dt.group(1)) < 0.005:
        return False
    conv = re.search(r"traffic\s+convoy: (\d+) x", check_out)
    if conv and int(conv.group(1)) > 3:
        return False
    return not re.search(r"traffic\s+sumo", check_out)


# Keys a check does not print whose value sets how long a run takes.
LONG_KEYS = re.compile(r"duration_s|history|speeds_kmh|records|count|max_vehicles|replay")


def mutator(wvbi, sd, seconds, seed, timeout, findings, work):
    rng = random.Random(seed)
    mut = Mutator(rng)
    empty_path = tempfile.mkdtemp(dir=work, prefix="nopath")  # no gnuplot: runs write no plots
    env = sanitizer_env(sd["src"])
    run_env = dict(env, PATH=empty_path)
    base = {"f.csv": sd["freq"]["frequencies.csv"], "s.csv": sd["shapes"]["shapes.csv"],
            "rec.csv": sd["replay"]["replay.csv"], "veh.yaml": sd["vehicle"]["car.yaml"],
            "car.csv": None, "high-sided-lorry.csv": None, "a.csv": sd["accel"]["accel.csv"]}
    src_aero = {k: read(os.path.join(sd["src"], "data/vehicle_aero", k)).decode("latin-1") for k in ("car.csv", "high-sided-lorry.csv")}
    base.update(src_aero)
    donors_yaml = list(sd["scenario"].values())
    targets = ["scenario", "scenario", "freq", "shapes", "vehicle", "replay", "accel", "sumo"]
    stats = {"cases": 0, "check": 0, "run": 0, "assess": 0, "setup": 0, "known": 0, "upstream": []}
    found = []
    t_end = time.time() + seconds
    i = 0
    while time.time() < t_end:
        i += 1
        target = targets[i % len(targets)]
        case = os.path.join(work, "case")
        shutil.rmtree(case, ignore_errors=True)
        os.makedirs(case)
        files = dict(base)
        if target == "sumo":
            files = dict(sd["sumo"])
            key = rng.choice(SUMO_FILES)
            if key == "s.yaml" and rng.random() < 0.7:  # the axis block, most of the time
                text = files[key]
                a, b = text.index("  axis:"), text.index("\n", text.index("    edges:")) + 1
                ops, block = mut.mutate(text[a:b], False, [text[a:b]])
                files[key] = text[:a] + block + text[b:]
                ops = ["axis: " + o for o in ops]
            else:
                ops, files[key] = mut.mutate(files[key], key != "s.yaml", [files[key]])
            scn, may_run, mutated = "s.yaml", False, key
        elif target == "scenario":
            # The shrunk scenarios most of the time; the shipped ones (check only, a big deck) sometimes.
            pool = sd["shrunk"] if rng.random() < 0.75 else sd["scenario"]
            name = rng.choice(sorted(pool))
            scn = name
            files[name] = pool[name]
            ops, files[name] = mut.mutate(pool[name], False, donors_yaml)
            changed = files[name]
            diff = "".join(l for l in difflib.ndiff(pool[name].splitlines(True), changed.splitlines(True))
                           if l.startswith(("+", "-")))
            may_run = not LONG_KEYS.search(diff)
            mutated = name
        else:
            scn = {"freq": "short-import.yaml", "shapes": "short-import.yaml", "vehicle": "short-vehicle.yaml",
                   "replay": "short-replay.yaml", "accel": None}[target]
            key = {"freq": "f.csv", "shapes": "s.csv", "vehicle": "veh.yaml", "replay": "rec.csv", "accel": "a.csv"}[target]
            seed_text = rng.choice(list({"freq": sd["freq"], "shapes": sd["shapes"], "vehicle": sd["vehicle"],
                                         "replay": sd["replay"], "accel": sd["accel"]}[target].values()))
            ops, files[key] = mut.mutate(seed_text, target != "vehicle", list(sd["vehicle"].values()) if target == "vehicle" else [seed_text])
            may_run = True
            mutated = key
            if scn:
                files[scn] = sd["shrunk"][scn]
        for k, v in files.items():
            write(os.path.join(case, k), v)
        stats["cases"] += 1
        steps = []
        if target == "accel":
            steps.append(["assess-accel", "a.csv", "--weighting", rng.choice(["Wk", "Wd"])])
        else:
            steps.append(["check", scn])
        problem, stage, last_rc = None, None, None
        for k, step in enumerate(steps):
            rc, out, err, _ = run_cli([wvbi] + step, case, timeout, env)
            last_rc = rc
            stats["assess" if target == "accel" else "check"] += 1
            problem, stage = cli_problem(rc, err), " ".join(step)
            if problem or target == "accel":
                break
            if rc == 0 and time.time() < t_end and (target == "sumo" or not re.search(r"traffic\s+sumo", out)):
                # the property: what check accepts, the run's set-up accepts (exactly as checked)
                setup = ["run", scn, "--setup-only", "--out", "setup"]
                rc2, _, err2, _ = run_cli([wvbi] + setup, case, timeout, run_env)
                last_rc = rc2
                stats["setup"] += 1
                problem, stage, err = cli_problem(rc2, err2), " ".join(setup), err2
                if not problem and rc2 == 2:
                    if KNOWN_GAP.search(err2):
                        stats["known"] += 1
                    else:
                        problem = "property: check accepted it, the run's set-up refused it: " + \
                            (err2.strip().splitlines() or [""])[-1]
                if problem:
                    break
            if rc == 0 and may_run and short_enough(out) and time.time() < t_end:
                runstep = ["run", scn, "--records", "1", "--out", "out"]
                if "traffic    convoy" in out:
                    runstep += ["--speed-kmh", "80"]
                rc, out2, err2, _ = run_cli([wvbi] + runstep, case, timeout, run_env)
                last_rc = rc
                stats["run"] += 1
                problem, stage = cli_problem(rc, err2), " ".join(runstep)
                if not problem and rc == 0:
                    problem = nonfinite_output(os.path.join(case, "out"))
                err = err2
        if problem and upstream_crash(err, last_rc):
            d = os.path.join(findings, "upstream-%03d-%s" % (len(stats["upstream"]) + 1, target))
            shutil.rmtree(d, ignore_errors=True)
            shutil.copytree(case, d, ignore=shutil.ignore_patterns("out", "setup"))
            write(os.path.join(d, "stderr.txt"), err)
            stats["upstream"].append({"what": problem, "input": d, "repro": "cd %s && %s %s" % (d, wvbi, stage)})
            problem = None
        if problem:
            d = os.path.join(findings, "cli-%03d-%s" % (len(found) + 1, target))
            shutil.rmtree(d, ignore_errors=True)
            shutil.copytree(case, d, ignore=shutil.ignore_patterns("out", "setup"))
            write(os.path.join(d, "repro.sh"), "#!/bin/sh\n# %s (mutated %s: %s)\ncd \"$(dirname \"$0\")\" && %s%s %s\n"
                  % (problem, mutated, ", ".join(ops), "PATH=/nonexistent " if stage.startswith("run") else "",
                     wvbi, stage))
            write(os.path.join(d, "stderr.txt"), err)
            found.append({"where": "cli " + target, "what": problem, "input": d, "log": os.path.join(d, "stderr.txt"),
                          "repro": "sh %s/repro.sh" % d})
    shutil.rmtree(os.path.join(work, "case"), ignore_errors=True)
    return stats, found


# ---- regressions ---------------------------------------------------------------------

def regressions(wvbi, src, timeout, findings, work):
    """The cases of tests/fuzz/regressions/, each a folder with its files and a
    file cmd: the exit code expected (or *) and the arguments of wvbi. They run
    first, every time, on the sanitizer build (a leak, say, is seen only there)."""
    found, n = [], 0
    env = sanitizer_env(src)
    empty_path = tempfile.mkdtemp(dir=work, prefix="nopath")
    for d in sorted(glob.glob(os.path.join(src, "tests/fuzz/regressions/*/"))):
        name = os.path.basename(d.rstrip("/"))
        case = os.path.join(work, "regression", name)
        shutil.rmtree(case, ignore_errors=True)
        shutil.copytree(d, case)
        want, *args = open(os.path.join(case, "cmd")).read().split()
        rc, _, err, _ = run_cli([wvbi] + args, case, timeout, dict(env, PATH=empty_path))
        n += 1
        problem = cli_problem(rc, err) or (None if want == "*" or rc == int(want) else
                                           "exit code %s, expected %s" % (rc, want))
        if problem:
            found.append({"where": "regression " + name, "what": problem, "input": d, "log": "",
                          "repro": "cd %s && %s %s" % (d, wvbi, " ".join(args))})
    return n, found


# ---- main ----------------------------------------------------------------------------

def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--fuzz-build", required=True, help="build tree configured with WVBI_FUZZ=ON (clang)")
    ap.add_argument("--src", required=True)
    ap.add_argument("--seconds", type=float, default=120)
    ap.add_argument("--seed", type=int, default=None, help="default: random, printed")
    ap.add_argument("--timeout", type=int, default=10, help="a case slower than this is a hang [s]")
    ap.add_argument("--work", default=None)
    ap.add_argument("--findings", default=None)
    ap.add_argument("--only", default=None, help="comma-separated harness names and/or 'cli'")
    a = ap.parse_args()
    seed = a.seed if a.seed is not None else random.SystemRandom().randrange(1, 2**31)
    src = os.path.realpath(a.src)
    build = os.path.realpath(a.fuzz_build)
    work = a.work or tempfile.mkdtemp(prefix="wvbi-fuzz-")
    # a folder per run: a finding of an earlier run is not one of this run
    findings = os.path.realpath(a.findings or os.path.join(build, "findings", time.strftime("%Y%m%d-%H%M%S-seed") + str(seed)))
    os.makedirs(work, exist_ok=True)
    os.makedirs(findings, exist_ok=True)
    wvbi = os.path.join(build, "wvbi")
    only = set(a.only.split(",")) if a.only else set(HARNESSES + ["cli"])
    harnesses = [h for h in HARNESSES if h in only]
    for exe in [wvbi] + [os.path.join(build, "tests/fuzz", h) for h in harnesses]:
        if not os.access(exe, os.X_OK):
            sys.exit("fuzz: %s not built (tests/fuzz/run.sh builds it)" % exe)
    print("fuzz: seed %d, %.0f s, work %s, findings %s" % (seed, a.seconds, work, findings), flush=True)
    sd = seeds(wvbi, src, work)
    sd["src"] = src
    corpus, dicts = corpora(sd, work, src)
    n_reg, found = regressions(wvbi, src, a.timeout, findings, work)
    print("fuzz: %-14s %d cases  %s" % ("regressions", n_reg, found[0]["what"] if found else "no finding"), flush=True)
    share = a.seconds * HARNESS_SHARE if "cli" in only else a.seconds / max(1, len(harnesses))
    results, total = [], n_reg
    for h in harnesses:
        runs, dt, f = run_harness(os.path.join(build, "tests/fuzz", h), corpus[h], dicts[h], share, seed, a.timeout,
                                  findings, os.path.join(work, h + ".log"), src)
        results.append((h, runs, dt, f))
        found += f
        total += runs
        print("fuzz: %-14s %5.0f s %9d runs %8.0f/s  %s" % (h, dt, runs, runs / dt if dt else 0,
              f[0]["what"] if f else "no finding"), flush=True)
    if "cli" in only:
        left = a.seconds - share * len(harnesses)
        t0 = time.time()
        stats, f = mutator(wvbi, sd, left, seed, a.timeout, findings, work)
        dt = time.time() - t0
        found += f
        total += stats["cases"]
        print("fuzz: %-14s %5.0f s %9d cases %6.1f/s (%d check, %d run --setup-only, %d run, %d assess-accel)  %s"
              % ("cli mutator", dt, stats["cases"], stats["cases"] / dt if dt else 0, stats["check"], stats["setup"],
                 stats["run"], stats["assess"], "%d findings" % len(f) if f else "no finding"), flush=True)
        print("fuzz: %-14s %d set-ups refused a vehicle type that check cannot know before SUMO runs (issue 28)"
              % ("known gap", stats["known"]), flush=True)
        for k, u in enumerate(stats["upstream"], 1):
            print("UPSTREAM %d (SUMO's, not counted): %s\n  input: %s\n  repro: %s" % (k, u["what"], u["input"], u["repro"]))
    for k, f in enumerate(found, 1):
        print("FINDING %d: %s: %s\n  input: %s\n  log:   %s\n  repro: %s" % (k, f["where"], f["what"], f["input"],
                                                                        f["log"], f["repro"]))
    print("fuzz: %d cases in %.0f s, %d findings (seed %d)" % (total, a.seconds, len(found), seed))
    if not a.work:
        shutil.rmtree(work, ignore_errors=True)
    if not found and not os.listdir(findings):
        os.rmdir(findings)
    return 1 if found else 0


if __name__ == "__main__":
    sys.exit(main())
