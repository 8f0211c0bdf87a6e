#!/usr/bin/python3
"""Every file the configured build uses, and every program the tests run,
belongs to a Debian package that scripts/install-deps.sh pulls in through hard
Depends (apt-get runs with --no-install-recommends, so Recommends do not count).

A green CI on a developer's machine once hid a missing package (sumo-tools held
SUMO's CMake config): this test fails naming the file and its package.

Files checked:
  - the paths in CMakeCache.txt (and package config folders, <Pkg>_DIR), the CMake
    files the configure step read and the pkg-config files it used;
  - the headers in the compiler's depfiles (*.o.d), which include those that
    come through imported targets;
  - the libraries on every link line (link.txt), with -l names and the
    compilers' implicit link libraries resolved by the compiler;
  - the programs the tests run, resolved on the tests' PATH, and the Python
    modules they import (with Debian's /usr/bin/python3).
Each is resolved with realpath (alternatives such as /usr/bin/cc, mpirun,
gnuplot, libopenblas.so) and its owner found with dpkg -S.

usage: check_closure.py BUILD_DIR INSTALL_DEPS_SCRIPT [PROGRAM ...]
Exit 0 ok, 1 a file outside the closure, 77 skipped (no dpkg or apt-cache).
"""
import glob
import os
import re
import shutil
import subprocess
import sys

SKIP = 77
# The programs (and data files) the tests and the demo use, besides the compilers in the cache.
PROGRAMS = ["sumo", "netconvert", "mpirun", "gnuplot", "/usr/bin/python3", "cmake", "ctest",
            "make", "pkg-config", "readelf", "cc", "/usr/bin/time", "awk", "sed", "grep", "cmp", "find", "mktemp", "timeout", "bash",
            "ccx", "/usr/share/sumo/tools/routeSampler.py", "/usr/share/sumo/tools/findAllRoutes.py", "clang", "clang-format-14",
            # a decimal-comma locale made by the locale tests (test_core, python/tests) from these definitions
            "localedef", "/usr/share/i18n/locales/de_DE", "/usr/share/i18n/charmaps/UTF-8.gz"]


def run(cmd):
    return subprocess.run(cmd, capture_output=True, text=True)


def install_list(script):
    out = run(["bash", script, "--list"])
    if out.returncode != 0 or not out.stdout.split():
        sys.exit("check_closure: %s --list failed: %s" % (script, out.stderr))
    return out.stdout.split()


def closure(packages):
    """The hard-Depends closure: every package apt-cache depends --recurse
    reaches without Recommends/Suggests, which includes every member of an OR
    group and every provider of a virtual package; plus the Essential packages
    that every Debian system has."""
    out = run(["apt-cache", "depends", "--recurse", "--no-recommends", "--no-suggests", "--no-conflicts",
               "--no-breaks", "--no-replaces", "--no-enhances"] + packages)
    if out.returncode != 0:
        sys.exit("check_closure: apt-cache depends failed: " + out.stderr)
    names = set()
    for line in out.stdout.splitlines():
        if line and not line[0].isspace():
            names.add(line.strip("<>").split(":")[0])
    missing = [p for p in packages if p not in names]
    if missing:
        sys.exit("check_closure: apt-cache does not know %s (run apt-get update)" % " ".join(missing))
    ess = run(["dpkg-query", "-W", "-f", "${Package} ${Essential}\n"])
    for line in ess.stdout.splitlines():
        parts = line.split()
        if len(parts) == 2 and parts[1] == "yes":
            names.add(parts[0])
    return names


def inside(path, roots):
    return any(path == r or path.startswith(r + os.sep) for r in roots)


def cache_value(build, key):
    with open(os.path.join(build, "CMakeCache.txt"), encoding="utf-8", errors="replace") as f:
        for line in f:
            if line.startswith(key + ":"):
                return line.split("=", 1)[1].strip()
    sys.exit("check_closure: %s not in %s/CMakeCache.txt" % (key, build))


def cache_files(build):
    files = set()
    with open(os.path.join(build, "CMakeCache.txt"), encoding="utf-8", errors="replace") as f:
        for line in f:
            if line.startswith(("#", "//")):
                continue
            key = line.split(":", 1)[0]
            for p in re.findall(r"(/[^;:\"' \n]+)", line):
                # a directory counts only as a package's config folder (<Pkg>_DIR)
                if not os.path.isdir(p) or key.endswith("_DIR"):
                    files.add(p)
    return files


def configure_files(build):
    """The CMake files the configure step read (CMAKE_MAKEFILE_DEPENDS: package
    configs such as SUMOConfig.cmake, find modules) and the pkg-config .pc files
    of the modules the cache records."""
    files = set()
    mk = os.path.join(build, "CMakeFiles", "Makefile.cmake")
    if os.path.exists(mk):
        with open(mk, encoding="utf-8", errors="replace") as f:
            files.update(re.findall(r'^\s*"(/[^"]+)"', f.read(), re.M))
    with open(os.path.join(build, "CMakeCache.txt"), encoding="utf-8", errors="replace") as f:
        mods = re.findall(r"^\w+_MODULE_NAME:INTERNAL=(\S+)", f.read(), re.M)
    for m in mods:
        out = run(["pkg-config", "--path", m])
        if out.returncode == 0:
            files.add(out.stdout.strip())
    return files


def depfile_files(build):
    files = set()
    for d in glob.glob(os.path.join(build, "**", "*.o.d"), recursive=True):
        with open(d, encoding="utf-8", errors="replace") as f:
            text = f.read().replace("\\\n", " ")
        for tok in text.split():
            if tok.startswith("/") and not tok.endswith(":"):
                files.add(tok)
    return files


def resolve_lib(cc, name):
    for lib in ("lib%s.so" % name, "lib%s.a" % name):
        out = run([cc, "-print-file-name=" + lib]).stdout.strip()
        if out.startswith("/"):
            return out
    return None


def link_files(build, cc):
    files, libs = set(), set()
    for lt in glob.glob(os.path.join(build, "**", "link.txt"), recursive=True):
        with open(lt, encoding="utf-8", errors="replace") as f:
            for tok in f.read().split():
                if tok.startswith("/"):
                    files.add(tok)
                elif tok.startswith("-l"):
                    libs.add(tok[2:])
    # the compilers' implicit link libraries (libc, libstdc++, libgcc ...)
    for cm in glob.glob(os.path.join(build, "CMakeFiles", "*", "CMake*Compiler.cmake")):
        with open(cm, encoding="utf-8") as f:
            m = re.search(r'IMPLICIT_LINK_LIBRARIES "([^"]*)"', f.read())
        if m:
            libs.update(x for x in m.group(1).split(";") if x and not x.startswith("/"))
    unresolved = []
    for name in sorted(libs):
        p = resolve_lib(cc, name)
        if p:
            files.add(p)
        else:
            unresolved.append("-l" + name)
    return files, unresolved


# The Python modules the tests import, with Debian's python3.
PYTHON_MODULES = ["numpy", "pytest"]


def python_module_files(names):
    files, missing = set(), []
    for n in names:
        out = run(["/usr/bin/python3", "-c", "import %s; print(%s.__file__)" % (n, n)])
        if out.returncode == 0 and out.stdout.strip().startswith("/"):
            files.add(out.stdout.strip())
        else:
            missing.append(n)
    return files, missing


def program_files(names):
    files, missing = set(), []
    for n in names:
        p = n if n.startswith("/") else shutil.which(n)
        if p and os.path.exists(p):
            files.add(p)
        else:
            missing.append(n)
    return files, missing


def aliases(path):
    """The same file under the merged-/usr aliases dpkg may have recorded."""
    out = [path]
    for a, b in (("/usr/lib/", "/lib/"), ("/usr/bin/", "/bin/"), ("/usr/sbin/", "/sbin/"),
                 ("/usr/lib64/", "/lib64/")):
        if path.startswith(a):
            out.append(b + path[len(a):])
        elif path.startswith(b):
            out.append(a + path[len(b):])
    return out


def owners(paths):
    """{path: set(packages)} from one dpkg -S over all paths and their aliases."""
    query = sorted({a for p in paths for a in aliases(p)})
    found = {}
    for i in range(0, len(query), 500):
        out = run(["dpkg-query", "-S"] + query[i:i + 500])
        for line in out.stdout.splitlines():
            if line.startswith("diversion by"):
                continue
            pk, sep, path = line.partition(": /")
            if sep:
                found.setdefault("/" + path, set()).update(x.strip().split(":")[0] for x in pk.split(","))
    return {p: set().union(*(found.get(a, set()) for a in aliases(p))) for p in paths}


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    if not shutil.which("dpkg-query") or not shutil.which("apt-cache"):
        print("SKIP: dpkg-query/apt-cache not found: not a Debian system, package closure not checked")
        return SKIP
    build = os.path.realpath(sys.argv[1])
    src = os.path.realpath(cache_value(build, "CMAKE_HOME_DIRECTORY"))
    programs = PROGRAMS + sys.argv[3:]
    packages = install_list(sys.argv[2])
    names = closure(packages)

    cc = shutil.which("cc") or "cc"
    used = {}  # realpath -> where it was seen
    def add(paths, why):
        for p in paths:
            if not os.path.exists(p):
                continue
            rp = os.path.realpath(p)
            if inside(rp, (src, build)) or inside(p, (src, build)):
                continue
            used.setdefault(rp, "%s (%s)" % (p, why) if rp != p else "%s (%s)" % (p, why))
    add(cache_files(build), "CMakeCache.txt")
    add(configure_files(build), "read by the configure step")
    add(depfile_files(build), "compiler depfile")
    lf, unresolved = link_files(build, cc)
    add(lf, "link line")
    pf, missing = program_files(programs)
    add(pf, "program the tests run")
    mf, missing_mod = python_module_files(PYTHON_MODULES)
    add(mf, "Python module the tests import")

    errors = []
    for n in missing:
        errors.append("program '%s' run by the tests is not installed" % n)
    for n in missing_mod:
        errors.append("Python module '%s' imported by the tests is not installed for /usr/bin/python3" % n)
    for n in unresolved:
        errors.append("link library %s not found by %s" % (n, cc))
    own = owners(list(used))
    for rp in sorted(used):
        pk = own[rp]
        if not pk:
            errors.append("%s -> %s: owned by no Debian package" % (used[rp], rp))
        elif not pk & names:
            errors.append("%s -> %s: owned by %s, which scripts/install-deps.sh does not pull in "
                          "(not in the hard-Depends closure of its list)" % (used[rp], rp, ", ".join(sorted(pk))))
    print("check_closure: %d files of the build and tests, %d packages listed, closure of %d packages"
          % (len(used), len(packages), len(names)))
    if errors:
        for e in errors:
            print("FAIL: " + e)
        return 1
    print("check_closure: ok, every file comes from a package install-deps.sh pulls in")
    return 0


if __name__ == "__main__":
    sys.exit(main())
