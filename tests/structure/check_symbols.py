#!/usr/bin/python3
"""Prefix = folder for every exported symbol (as REBOUND checks its reb_ prefixes).

The library is compiled with -fvisibility=hidden and exports the WVBI_API
functions of the public headers only. Every symbol an object file of
src/<module>/ defines with default visibility must be named wvbi_<module>_*
(the library-wide entry points of core, listed below, excepted). Fails naming
the object, the symbol and the prefix expected.

usage: check_symbols.py BUILD_DIR
"""
import glob
import os
import subprocess
import sys

CORE_ENTRY_POINTS = {"wvbi_status_str", "wvbi_error_set", "wvbi_version"}


def exported(obj):
    out = subprocess.run(["readelf", "-sW", obj], capture_output=True, text=True, check=True).stdout
    names = []
    for line in out.splitlines():
        f = line.split()
        # Num: Value Size Type Bind Vis Ndx Name
        if len(f) >= 8 and f[4] in ("GLOBAL", "WEAK") and f[5] == "DEFAULT" and f[6] != "UND" and f[3] != "FILE":
            names.append(f[7])
    return names


def cache_value(build, key):
    with open(os.path.join(build, "CMakeCache.txt"), encoding="utf-8") as f:
        for line in f:
            if line.startswith(key + ":"):
                return line.split("=", 1)[1].strip()
    sys.exit("check_symbols: %s not in %s/CMakeCache.txt" % (key, build))


missing = []  # library sources without an object: the build is not the sources'


def library_objects(build):
    """The objects of the library's current sources (the object library wvbi_obj and the SUMO shims)."""
    src = cache_value(build, "CMAKE_HOME_DIRECTORY")
    objs = []
    for path in glob.glob(os.path.join(src, "src", "*", "*.c*")):
        rel = os.path.relpath(path, src)
        if rel.startswith(os.path.join("src", "cli")):
            continue  # the wvbi program, not the library
        found = [os.path.join(build, "CMakeFiles", t + ".dir", rel + ".o")
                 for t in ("wvbi_obj", "wvbi_sumo_libsumo", "wvbi_sumo_libtraci")]
        found = [o for o in found if os.path.exists(o)]
        if not found and not rel.endswith(("mpi.c", "sumo_shim.cpp")):  # those two are build options
            missing.append(rel)
        objs += found
    return objs


def main():
    build = sys.argv[1]
    objs = library_objects(build)
    if missing:
        print("FAIL: no object file for %s in %s: build the tree first" % (", ".join(sorted(missing)), build))
        return 1
    if not objs:
        print("FAIL: no object files of the library under %s/CMakeFiles" % build)
        return 1
    errors, n = [], 0
    for obj in sorted(objs):
        module = os.path.basename(os.path.dirname(obj))
        for name in exported(obj):
            if name.startswith(".gomp_critical_user_"):
                continue  # the lock of a named OpenMP critical section, made by the compiler
            n += 1
            if name.startswith("wvbi_%s_" % module) or (module == "core" and name in CORE_ENTRY_POINTS):
                continue
            errors.append("%s: exports %s, expected the prefix wvbi_%s_ (or make it static, or leave it "
                          "out of the public header's WVBI_API)" % (os.path.relpath(obj, build), name, module))
    for e in errors:
        print("FAIL: " + e)
    if n == 0:
        print("FAIL: no exported symbol found: is WVBI_API defined?")
        return 1
    if not errors:
        print("symbols: ok, %d exported symbols in %d objects carry their folder's prefix" % (n, len(objs)))
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main())
