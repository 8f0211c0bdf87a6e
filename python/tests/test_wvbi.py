"""The Python layer against the installed library (run by tests/install/test_install.sh
with PYTHONPATH and WVBI_LIB pointing at a temporary prefix)."""
import os
import re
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
