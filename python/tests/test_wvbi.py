"""The Python layer against the installed library (run by tests/install/test_install.sh
with PYTHONPATH and WVBI_LIB pointing at a temporary prefix)."""
import locale
import os
import re
import shutil
import subprocess
import threading

import numpy as np
import pytest

import wvbi

SRC = os.environ.get("WVBI_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
DEFAULT = os.path.join(SRC, "scenarios", "queensferry-convoy.yaml")
SHORT = os.path.join(SRC, "tests", "data", "short-deck.yaml")


def test_version_is_the_library_s():
    assert wvbi.version().count(".") == 2


def test_check_builds_the_modes_of_the_default_bridge():
    info = wvbi.check(DEFAULT)
    # the built-in deck's first vertical mode, calibrated on the paper's 0.15 Hz (docs/model.md)
    assert info["frequencies_hz"][0] == pytest.approx(0.1504, abs=5e-4)
    assert info["kinds"][0] == "vertical" and info["deck_length_m"] == pytest.approx(2643.0)
    assert np.all(np.diff(info["frequencies_hz"]) >= 0)


def test_check_raises_with_file_line_column(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("bridge:\n  model: queensferry-like\n  damping_ratio: 1.5\n")
    with pytest.raises(wvbi.Error) as e:
        wvbi.check(bad)
    assert "bad.yaml:3:18: bridge.damping_ratio: expected a damping ratio in [0, 1), found 1.5" in str(e.value)
    assert e.value.status == -1


def test_run_returns_the_tables(tmp_path):
    res = wvbi.run(SHORT, records=1, speeds_kmh=[60, 80], out=tmp_path / "run")
    assert res.n_records == 1 and res.n_failed == 0
    v = res.vehicles
    assert len(v) == 2 * 2  # 2 trucks x 2 speeds
    assert set(v["speed_kmh"]) == {60.0, 80.0}
    assert np.all(np.isfinite(v["eta_accident"])) and np.all(v["eta_accident"] > 0)
    s = res.summary
    assert len(s) == 2 * 7 and set(s["ratio"]) >= {"accident", "comfort_driver"}
    # the run's peak is the largest over its vehicles
    for V in (60.0, 80.0):
        row = s[(s["ratio"] == "accident") & (s["speed_kmh"] == V)][0]
        assert row["mean"] == pytest.approx(v[v["speed_kmh"] == V]["eta_accident"].max(), rel=1e-7)


def test_run_bad_option_raises(tmp_path):
    with pytest.raises(wvbi.Error) as e:
        wvbi.run(SHORT, records=0, out=tmp_path / "x")
    assert "records" in str(e.value)


def test_sweep_gives_every_case(tmp_path):
    res = wvbi.sweep([SHORT], wind_speeds="10:20:10", speeds_kmh=[80], roads="A,B", records=1, out=tmp_path / "sw",
                     threads=2)
    c = res.cases
    assert len(c) == 2 * 2 and set(c["wind_speed_ms"]) == {10.0, 20.0} and set(c["road"]) == {"A", "B"}


def test_pandas_when_installed(tmp_path):
    pd = pytest.importorskip("pandas")
    res = wvbi.run(SHORT, records=1, out=tmp_path / "p")
    assert isinstance(res.table("vehicles"), pd.DataFrame)


def _shrunk_sumo(tmp_path, name):
    """A shipped SUMO scenario shrunk as tests/cli/test_sumo_matrix.sh does: 60 s
    of traffic on a 70 s wind record cut at 2 Hz, its SUMO files found from the copy."""
    text = open(os.path.join(SRC, "scenarios", name + ".yaml"), encoding="utf-8").read()
    text = text.replace("sumocfg: sumo/", "sumocfg: " + os.path.join(SRC, "scenarios", "sumo") + "/")
    text = text.replace("\nwind:\n", "\nwind:\n  cutoff_hz: 2\n")
    text = re.sub(r"(\nwind:\n(?:  .*\n)*?)  duration_s: \d+", r"\1  duration_s: 70", text)
    text = re.sub(r"(\nanalysis:\n(?:  .*\n)*?)  duration_s: \d+", r"\1  duration_s: 60", text)
    path = tmp_path / (name + ".yaml")
    path.write_text(text)
    return path


def test_two_threads_on_sumo_scenarios(tmp_path):
    # libsumo is one simulation per process: two Python threads checking and
    # running SUMO scenarios at once take turns at it (src/traffic/session.c)
    # and give the same bytes as each run alone. Before, two at once crashed
    # the process in Simulation::start.
    scns = {"a": _shrunk_sumo(tmp_path, "free-flow"), "b": _shrunk_sumo(tmp_path, "peak-hour")}
    done, errors = {}, []

    def work(key):
        try:
            info = wvbi.check(scns[key])
            assert info["deck_length_m"] == pytest.approx(2643.0)
            done[key] = wvbi.run(scns[key], records=1, out=tmp_path / key)
        except Exception as e:  # reported below, in the main thread
            errors.append(e)

    threads = [threading.Thread(target=work, args=(k,)) for k in scns]
    for th in threads:
        th.start()
    for th in threads:
        th.join()
    assert not errors, errors
    for key in scns:
        assert done[key].n_failed == 0 and len(done[key].vehicles) > 0
        alone = wvbi.run(scns[key], records=1, out=tmp_path / (key + "-alone"))
        for table in ("vehicles.csv", "cases.csv", "deck.csv"):
            with open(tmp_path / key / table, "rb") as f, open(tmp_path / (key + "-alone") / table, "rb") as g:
                assert f.read() == g.read(), (key, table)


def test_check_loads_the_vehicle_files(tmp_path):
    # wvbi.check is `wvbi check`: a vehicle model that does not exist is
    # refused by the check, not first by the run (before, only the modes were built)
    bad = tmp_path / "bad.yaml"
    bad.write_text(open(SHORT, encoding="utf-8").read().replace("direction: backward}",
                                                                  "direction: backward, model: no-such-truck}"))
    with pytest.raises(wvbi.Error) as e:
        wvbi.check(bad)
    assert "traffic.convoy.model" in str(e.value) and "no-such-truck" in str(e.value)

def test_two_threads_into_one_folder(tmp_path):
    # One writer per folder (src/sweep/lock.c): fcntl locks do not tell the
    # threads of one process apart, so the library lists the folders it holds.
    # Two threads sweeping into one folder (the second through a symlink to
    # it): one raises wvbi.Error naming its folder, the other gives the bytes
    # of a sweep alone. Before, both wrote into it at once.
    (tmp_path / "one").mkdir()
    (tmp_path / "link").symlink_to(tmp_path / "one")
    args = dict(wind_speeds="10:20:5", speeds_kmh="60:100:10", roads="A,B", records=6)
    start, done, errors = threading.Barrier(2), {}, {}

    def work(folder):
        start.wait()
        try:
            done[folder] = wvbi.sweep([SHORT], out=tmp_path / folder, **args)
        except wvbi.Error as e:
            errors[folder] = e

    threads = [threading.Thread(target=work, args=(f,)) for f in ("one", "link")]
    for th in threads:
        th.start()
    for th in threads:
        th.join()
    assert len(done) == 1 and len(errors) == 1, (done, errors)
    (refused, e), = errors.items()
    assert "%s is in use by this process (pid %d)" % (tmp_path / refused, os.getpid()) in str(e)
    assert e.status == -1
    alone = wvbi.sweep([SHORT], out=tmp_path / "alone", **args)
    assert alone.n_records == 6
    for table in ("cases.csv", "summary.csv", "cwc.csv"):
        with open(tmp_path / "one" / table, "rb") as f, open(tmp_path / "alone" / table, "rb") as g:
            assert f.read() == g.read(), table


def _tree(folder):
    """Every file under folder by its relative path (case folder names are the case keys), with its bytes;
    the manifest without its timings (seconds, SUMO's and the mapping's times) and its line breaks."""
    out = {}
    for dirpath, _, files in os.walk(folder):
        for name in files:
            path = os.path.join(dirpath, name)
            with open(path, "rb") as f:
                data = f.read()
            if name == "manifest.yaml":
                text = re.sub(rb"\s+", b" ", data.split(b"\nseconds:")[0])
                data = re.sub(rb"[0-9]+\.[0-9]+ s in SUMO, [0-9]+\.[0-9]+ s mapping", b"T s in SUMO, T s mapping", text)
            out[os.path.relpath(path, folder)] = data
    return out


def _everything(tmp_path, tag, sumo):
    """check, run and sweep (2 threads) on numbers with decimals (12.5 m/s, 62.5 km/h: the case keys), an error
    message with a number, and a SUMO scenario's run; their folders under tmp_path/tag."""
    info = wvbi.check(SHORT)
    wvbi.run(SHORT, records=1, speeds_kmh=[62.5, 80], out=tmp_path / tag / "run")
    wvbi.sweep([SHORT], wind_speeds=[10, 12.5], speeds_kmh=[62.5], roads="A", records=1, out=tmp_path / tag / "sweep",
               threads=2)
    wvbi.run(sumo, records=1, out=tmp_path / tag / "sumo")
    bad = tmp_path / "bad.yaml"
    bad.write_text("bridge:\n  model: queensferry-like\n  damping_ratio: 1.5\n")
    with pytest.raises(wvbi.Error) as e:
        wvbi.check(bad)
    return info, str(e.value)


def test_the_host_s_locale_changes_nothing(tmp_path):
    # A host in a decimal-comma locale (Python's locale.setlocale): strtod stopped at the '.' of "1.5e6" (every
    # scenario refused), printf wrote "12,5" into case keys, tables and plots, and SUMO refused its own files
    # ("Invalid Number Format (double) 0.1"). The locale is made here from the definitions of Debian's package
    # locales (scripts/install-deps.sh), whatever the machine has installed.
    loc = tmp_path / "locales"
    loc.mkdir()
    subprocess.run(["localedef", "-i", "de_DE", "-f", "UTF-8", str(loc / "de_DE.UTF-8")], check=True,
                   capture_output=True)
    sumo = _shrunk_sumo(tmp_path, "free-flow")
    c_info, c_msg = _everything(tmp_path, "c", sumo)
    saved, saved_path = locale.setlocale(locale.LC_ALL), os.environ.get("LOCPATH")
    try:
        os.environ["LOCPATH"] = str(loc)
        locale.setlocale(locale.LC_ALL, "de_DE.UTF-8")
        assert locale.localeconv()["decimal_point"] == ","
        de_info, de_msg = _everything(tmp_path, "de", sumo)
        # the library changed nothing process-wide
        assert locale.setlocale(locale.LC_ALL) == "de_DE.UTF-8" and locale.localeconv()["decimal_point"] == ","
    finally:
        locale.setlocale(locale.LC_ALL, saved)
        if saved_path is None:
            os.environ.pop("LOCPATH", None)
        else:
            os.environ["LOCPATH"] = saved_path
    assert np.array_equal(c_info["frequencies_hz"], de_info["frequencies_hz"])
    assert de_msg == c_msg and "found 1.5" in de_msg
    c, de = _tree(tmp_path / "c"), _tree(tmp_path / "de")
    assert sorted(de) == sorted(c)
    assert any(k.startswith(os.path.join("sweep", "cases")) for k in c) and "sumo/vehicles.csv" in c
    assert [k for k in c if c[k] != de[k]] == []


def test_a_nul_in_a_path_raises_value_error(tmp_path):
    # ctypes cut a path at its NUL: "s.yaml\0.bak" checked and ran s.yaml, "out\0x" wrote into out
    shutil.copy(SHORT, tmp_path / "s.yaml")
    s = str(tmp_path / "s.yaml")
    calls = [lambda: wvbi.check(s + "\0.bak"), lambda: wvbi.check(os.fsencode(s) + b"\0.bak"),
             lambda: wvbi.run(s + "\0.bak", records=1, out=tmp_path / "r1"),
             lambda: wvbi.run(s, records=1, out=str(tmp_path / "r2") + "\0x"),
             lambda: wvbi.sweep([s + "\0.bak"], wind_speeds=[10], speeds_kmh=[80], records=1, out=tmp_path / "s1"),
             lambda: wvbi.sweep([s], wind_speeds=[10], speeds_kmh=[80], records=1, out=str(tmp_path / "s2") + "\0x")]
    for call in calls:
        with pytest.raises(ValueError, match="NUL"):
            call()
    assert not [n for n in ("r1", "r2", "s1", "s2") if (tmp_path / n).exists()]
