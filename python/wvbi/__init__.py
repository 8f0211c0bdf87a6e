"""wvbi from Python: a thin ctypes layer over the installed libwvbi.so, in the
way REBOUND's Python package sits on its C library (no compiled extension).

    import wvbi
    info = wvbi.check("scenarios/queensferry-convoy.yaml")   # raises wvbi.Error
    res = wvbi.run("scenarios/queensferry-convoy.yaml", records=2, out="results/demo")
    res.vehicles["eta_accident"].max()                        # numpy structured arrays
    sw = wvbi.sweep(["scenarios/queensferry-convoy.yaml"], wind_speeds="10:20:5",
                    speeds_kmh="60:140:20", records=2, out="results/sweep", threads=2)

The library is found at $WVBI_LIB, else next to this package as installed
(../../<libdir>/libwvbi.so.0), else on the system's library path. Tables are
numpy structured arrays, or pandas DataFrames when pandas is installed and
asked for (Results.table(name, pandas=True)).
"""
import ctypes
import ctypes.util
import os

import numpy as np

__all__ = ["Error", "Results", "version", "check", "run", "sweep", "set_blas_threads"]


class Error(Exception):
    """An error of wvbi: the message names the file, line, column and key
    (several lines when several problems were found); status is wvbi's code
    (-1 bad input, -2 out of memory, -3 input/output, -4 numerical)."""

    def __init__(self, message, status):
        super().__init__(message)
        self.status = status


class _Error(ctypes.Structure):
    _fields_ = [("status", ctypes.c_int), ("msg", ctypes.c_char * 4096)]


class _Modes(ctypes.Structure):
    _fields_ = [("n_nodes", ctypes.c_size_t), ("x", ctypes.POINTER(ctypes.c_double)), ("n_modes", ctypes.c_size_t),
                ("freq_hz", ctypes.POINTER(ctypes.c_double)), ("damping", ctypes.POINTER(ctypes.c_double)),
                ("kind", ctypes.POINTER(ctypes.c_int)), ("phi", ctypes.POINTER(ctypes.c_double))]


class _Report(ctypes.Structure):
    # the leading fields of wvbi_sweep_report (include/wvbi/sweep.h)
    _fields_ = [("n_failed", ctypes.c_size_t), ("n_records", ctypes.c_size_t), ("stopped", ctypes.c_char * 128),
                ("interrupted", ctypes.c_int)]


def _candidates():
    env = os.environ.get("WVBI_LIB")
    if env:
        yield env
    here = os.path.dirname(os.path.abspath(__file__))
    try:
        from . import _paths  # written at install: the library relative to this folder
        yield os.path.normpath(os.path.join(here, _paths.LIBRARY))
    except ImportError:
        pass
    found = ctypes.util.find_library("wvbi")
    if found:
        yield found
    yield "libwvbi.so.0"


def _load():
    errors = []
    for path in _candidates():
        try:
            return ctypes.CDLL(path)
        except OSError as e:
            errors.append("%s: %s" % (path, e))
    raise ImportError("wvbi: libwvbi.so not found (set WVBI_LIB to its path): " + "; ".join(errors))


_lib = _load()
_P = ctypes.c_void_p
_lib.wvbi_version.restype = ctypes.c_char_p
_lib.wvbi_scenario_load.argtypes = [ctypes.c_char_p, ctypes.POINTER(_P), ctypes.POINTER(_Error)]
_lib.wvbi_scenario_free.argtypes = [_P]
_lib.wvbi_adapt_modes.argtypes = [_P, ctypes.POINTER(ctypes.POINTER(_Modes)), ctypes.POINTER(_Error)]
_lib.wvbi_bridge_modes_free.argtypes = [ctypes.POINTER(_Modes)]
_lib.wvbi_bridge_mode_kind_str.argtypes = [ctypes.c_int]
_lib.wvbi_study_check_speeds.argtypes = [_P, ctypes.POINTER(ctypes.c_double), ctypes.c_size_t]
_lib.wvbi_study_check_speeds.restype = ctypes.c_size_t
_lib.wvbi_study_check.argtypes = [_P, ctypes.POINTER(_Modes), ctypes.POINTER(ctypes.c_double), ctypes.c_size_t,
                                  ctypes.POINTER(_Error)]
_lib.wvbi_bridge_mode_kind_str.restype = ctypes.c_char_p
_lib.wvbi_sweep_request_create.restype = _P
_lib.wvbi_sweep_request_free.argtypes = [_P]
_lib.wvbi_sweep_request_set.argtypes = [_P, ctypes.c_char_p, ctypes.c_char_p, ctypes.POINTER(_Error)]
_lib.wvbi_sweep_request_run.argtypes = [_P, ctypes.POINTER(_Error)]
_lib.wvbi_sweep_request_report.argtypes = [_P]
_lib.wvbi_sweep_request_report.restype = ctypes.POINTER(_Report)


def _path(what, p):
    """A path argument (str, bytes or os.PathLike) as text for the library:
    C strings end at a NUL, so a path with one would name another file
    (os.fsencode keeps the NUL and ctypes cut there)."""
    s = os.fsdecode(os.fspath(p))
    if "\0" in s:
        raise ValueError("wvbi: %s: a path with a NUL character, which would cut it short: %r" % (what, s))
    return s


def _raise(rc, err):
    if rc:
        raise Error(err.msg.decode("utf-8", "replace"), rc)


def version():
    """The version of the loaded libwvbi."""
    return _lib.wvbi_version().decode()


def set_blas_threads(n):
    """BLAS threads for this process (the wvbi command uses 1: the same bytes
    whatever the core count). A process-wide choice, so it is the caller's."""
    blas = ctypes.CDLL(ctypes.util.find_library("openblas") or "libopenblas.so.0")
    blas.openblas_set_num_threads(int(n))


def check(scenario):
    """Loads and checks a scenario as `wvbi check` does: its keys and files,
    the bridge modes, and everything a run of it would need (vehicle files
    with their variants, counts, a replay read through, SUMO's configuration:
    wvbi_study_check). Returns a dict: frequencies_hz and kinds of the modes,
    node positions x_m, and the deck length. Raises Error with the
    file:line:column messages."""
    err = _Error()
    s = _P()
    _raise(_lib.wvbi_scenario_load(os.fsencode(_path("scenario", scenario)), ctypes.byref(s), ctypes.byref(err)), err)
    m = ctypes.POINTER(_Modes)()
    try:
        _raise(_lib.wvbi_adapt_modes(s, ctypes.byref(m), ctypes.byref(err)), err)
        speeds = (ctypes.c_double * 128)()
        n = _lib.wvbi_study_check_speeds(s, speeds, 128)
        _raise(_lib.wvbi_study_check(s, m, speeds, n, ctypes.byref(err)), err)
        md = m.contents
        out = {"n_modes": md.n_modes,
               "frequencies_hz": np.ctypeslib.as_array(md.freq_hz, (md.n_modes,)).copy(),
               "kinds": [_lib.wvbi_bridge_mode_kind_str(md.kind[j]).decode() for j in range(md.n_modes)],
               "x_m": np.ctypeslib.as_array(md.x, (md.n_nodes,)).copy()}
        out["deck_length_m"] = float(out["x_m"][-1])
        return out
    finally:
        if m:
            _lib.wvbi_bridge_modes_free(m)
        _lib.wvbi_scenario_free(s)


class Results:
    """The results folder of a run or sweep (docs/formats.md, "Results")."""

    def __init__(self, folder, n_records, n_failed, stopped, interrupted):
        self.folder, self.n_records, self.n_failed = folder, n_records, n_failed
        self.stopped, self.interrupted = stopped, interrupted

    def table(self, name, pandas=None):
        """A result table (cases, summary, w95, cwc, comparison, vehicles, deck)
        as a numpy structured array, or a pandas DataFrame when pandas is
        installed and pandas is not False."""
        path = os.path.join(self.folder, name if name.endswith(".csv") else name + ".csv")
        if pandas is not False:
            try:
                import pandas as pd
                return pd.read_csv(path)
            except ImportError:
                if pandas:
                    raise
        return np.genfromtxt(path, delimiter=",", names=True, dtype=None, encoding="utf-8", ndmin=1)

    def __getattr__(self, name):
        if name in ("cases", "summary", "w95", "cwc", "comparison", "vehicles", "deck"):
            return self.table(name, pandas=False)
        raise AttributeError(name)

    def __repr__(self):
        return "wvbi.Results(%r, records=%d, failed=%d%s)" % (self.folder, self.n_records, self.n_failed,
                                                              ", stopped=%r" % self.stopped if self.stopped else "")


def _text(v):
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, (list, tuple, np.ndarray)):
        return ",".join("%.17g" % x if not isinstance(x, str) else x for x in v)
    if isinstance(v, float):
        return "%.17g" % v
    return str(v)


def _request(options):
    q = _lib.wvbi_sweep_request_create()
    if not q:
        raise MemoryError("wvbi: out of memory")
    err = _Error()
    try:
        for key, value in options:
            if value is None:
                continue
            _raise(_lib.wvbi_sweep_request_set(q, key.encode(), os.fsencode(_text(value)), ctypes.byref(err)), err)
        _raise(_lib.wvbi_sweep_request_run(q, ctypes.byref(err)), err)
        rep = _lib.wvbi_sweep_request_report(q).contents
        return rep.n_records, rep.n_failed, rep.stopped.decode(), bool(rep.interrupted)
    finally:
        _lib.wvbi_sweep_request_free(q)


def run(scenario, out=None, records=None, wind_speed=None, speeds_kmh=None, seed=None):
    """`wvbi run`: one scenario at one U (default: its own) over its driving
    speeds and records. Returns Results (vehicles, deck, cases, summary, ...)."""
    opts = [("mode", "run"), ("scenario", _path("scenario", scenario)), ("out", out and _path("out", out)),
            ("records", records),
            ("wind_speed", wind_speed), ("speeds_kmh", speeds_kmh), ("seed", seed), ("quiet", True)]
    n, failed, stopped, interrupted = _request(opts)
    folder = out if out is not None else _default_out(scenario)
    return Results(os.fspath(folder), n, failed, stopped, interrupted)


def sweep(scenarios, wind_speeds, records, out, speeds_kmh=None, roads=None, correlations=None, wheel_radius=None,
          threads=1, resume=False, seed=None):
    """`wvbi sweep`: every case of the scenarios over the axes on records 1..N
    (records: N or "auto"). Lists are Python lists or "A:B:STEP" strings."""
    if isinstance(scenarios, (str, os.PathLike)):
        scenarios = [scenarios]
    opts = [("scenario", _path("scenario", s)) for s in scenarios]
    opts += [("wind_speeds", wind_speeds), ("speeds_kmh", speeds_kmh), ("roads", roads), ("correlations", correlations),
             ("wheel_radius", wheel_radius), ("records", records), ("out", _path("out", out)), ("threads", threads),
             ("resume", resume), ("seed", seed), ("quiet", True)]
    n, failed, stopped, interrupted = _request(opts)
    return Results(os.fspath(out), n, failed, stopped, interrupted)


def _default_out(scenario):
    # results/<name>, the name read from the file's `name:` key with a regular expression: the scenario's
    # output.dir is not seen (the library's own folder is asked for by the public-API issue, 33)
    import re
    name = os.path.splitext(os.path.basename(os.fspath(scenario)))[0]
    with open(scenario, encoding="utf-8") as f:
        m = re.search(r"^name:\s*(\S+)", f.read(), re.M)
    return os.path.join("results", m.group(1) if m else name)
