#!/usr/bin/python3
"""Layers point down only (docs/design.md, "Layers").

Every module is a folder of src/ with its public header include/wvbi/<module>.h.
An #include of another module's public header must point to a module of a lower
(or the same) layer; another module's private header (src/<module>/*_impl.h) is
never included. Fails naming the file, the line and the two layers.

usage: check_layers.py SOURCE_DIR [--graph]   (--graph prints the module graph)
"""
import os
import re
import sys

# Lowest first. Physics modules take plain spec structs; adapt reads the
# scenario for them; observers and the run loop sit with traffic.
LAYERS = ["core", "io", "scenario", "stats", "bridge", "pavement", "wind", "vehicle", "aero", "adapt",
          "engine", "traffic", "assess", "study", "results", "sweep", "cli"]
HEADER_MODULE = {"rng": "core", "sweep_mpi": "sweep"}  # public headers named otherwise than their module
RANK = {m: i for i, m in enumerate(LAYERS)}
INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"')


def module_of_header(inc):
    if inc.startswith("wvbi/") and inc.endswith(".h"):
        name = inc[5:-2]
        return HEADER_MODULE.get(name, name), False
    if "/" in inc:
        return inc.split("/")[0], True  # a private header of src/<module>/
    return None, True


def files(src):
    for root, _, names in os.walk(os.path.join(src, "src")):
        for n in names:
            if n.endswith((".c", ".h", ".cpp")):
                p = os.path.join(root, n)
                yield p, os.path.relpath(p, os.path.join(src, "src")).split(os.sep)[0]
    inc = os.path.join(src, "include", "wvbi")
    for n in sorted(os.listdir(inc)):
        if n.endswith(".h"):
            m, _ = module_of_header("wvbi/" + n)
            yield os.path.join(inc, n), m


def main():
    src = sys.argv[1]
    errors, edges = [], set()
    for path, mod in files(src):
        if mod not in RANK:
            errors.append("%s: module '%s' has no layer in %s" % (path, mod, os.path.basename(__file__)))
            continue
        with open(path, encoding="utf-8") as f:
            for no, line in enumerate(f, 1):
                m = INCLUDE.match(line)
                if not m:
                    continue
                dep, private = module_of_header(m.group(1))
                if dep is None or dep == mod:
                    continue
                where = "%s:%d: #include \"%s\"" % (os.path.relpath(path, src), no, m.group(1))
                if dep not in RANK:
                    errors.append("%s: unknown module '%s'" % (where, dep))
                elif private:
                    errors.append("%s: the private header of module %s (use include/wvbi/%s.h)" % (where, dep, dep))
                elif RANK[dep] > RANK[mod]:
                    errors.append("%s: points up, from %s (layer %d) to %s (layer %d)"
                                  % (where, mod, RANK[mod], dep, RANK[dep]))
                else:
                    edges.add((mod, dep))
    if "--graph" in sys.argv:
        for mod in reversed(LAYERS):
            deps = sorted({d for m, d in edges if m == mod}, key=lambda d: -RANK[d])
            print("%-9s -> %s" % (mod, ", ".join(deps) if deps else "(libraries only)"))
    for e in errors:
        print("FAIL: " + e)
    if not errors and "--graph" not in sys.argv:
        print("layers: ok, every include points down (%d module edges)" % len(edges))
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main())
