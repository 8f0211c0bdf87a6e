#!/usr/bin/python3
"""Numbers are read and printed in one place (docs/design.md, "Numbers in the
C locale"): the C library's readers (strtod, strtol, atoi, sscanf, ...) accept
hexadecimal, inf and nan and follow the thread's locale, and printf's %g, %f,
%e write a decimal comma in a host's de_DE locale. So in the library and the
tools:
  - no reader outside src/core/number.c (wvbi_core_parse_*), but the few
    listed below with their reason;
  - no printf-family call with a floating conversion in the library, src/
    but src/cli/ (the programs, src/cli/ and tools/, never set a locale):
    wvbi_core_snprintf, wvbi_core_fprintf, wvbi_error_set and
    wvbi_core_format_message print in the C locale.
Usage: check_numbers.py SRC_DIR; exit 1 naming every call that breaks it."""
import os
import re
import sys

READERS = re.compile(r"(?<![\w.])(strto(?:d|f|ld|l|ll|ul|ull|imax|umax)|ato(?:f|i|l|ll)|v?f?sscanf|v?fscanf|scanf)\s*\(")
PRINTERS = re.compile(r"(?<![\w])(v?s?n?printf|v?fprintf|v?sprintf)\s*\(")
FLOAT_CONV = re.compile(r"%[-+ #0]*(\*|\d+)?(\.(\*|\d+))?[lLq]?[aAeEfFgG]")
# (file, reader): why it may stay
ALLOWED = {
    ("src/core/number.c", "strtod"): "the one reader, when newlocale had no memory for the C locale",
    ("src/traffic/map.c", "atoi"): "the lane index that ends a SUMO lane id (edge_2): SUMO's naming, digits only",
    ("src/sweep/exec.c", "strtol"): "the work counter file that wvbi itself writes with %ld",
    ("src/sweep/lock.c", "strtol"): "the holder's pid that wvbi itself writes in DIR/.wvbi-lock with %ld",
    ("src/bridge/ccx_run.c", "strtol"): "the pid in a ccx scratch folder's name that wvbi itself gives it",
}


def strip_comments(text):
    # comments and character literals out, string literals kept, lines kept
    def blank(m):
        return re.sub(r"[^\n]", " ", m.group(0))
    return re.sub(r"//[^\n]*|/\*.*?\*/|'(?:\\.|[^'\\\n])'", blank, text, flags=re.S)


def call_text(text, start):
    """The text of a call from its '(' at start to the matching ')'."""
    depth, i, in_str = 0, start, False
    while i < len(text):
        c = text[i]
        if in_str:
            if c == "\\":
                i += 1
            elif c == '"':
                in_str = False
        elif c == '"':
            in_str = True
        elif c == "(":
            depth += 1
        elif c == ")":
            depth -= 1
            if depth == 0:
                return text[start:i + 1]
        i += 1
    return text[start:]


def check(src):
    bad = []
    for top in ("src", "tools"):
        for dirpath, _, files in os.walk(os.path.join(src, top)):
            for name in sorted(files):
                if not name.endswith((".c", ".cpp", ".h")):
                    continue
                path = os.path.join(dirpath, name)
                rel = os.path.relpath(path, src)
                text = strip_comments(open(path, encoding="utf-8").read())
                line_of = lambda pos: text.count("\n", 0, pos) + 1
                for m in READERS.finditer(text):
                    if (rel, m.group(1)) not in ALLOWED:
                        bad.append("%s:%d: %s: a number read outside wvbi_core_parse_* (decimal, C locale)" %
                                   (rel, line_of(m.start()), m.group(1)))
                if rel.startswith(("src/cli/", "tools/")):
                    continue
                for m in PRINTERS.finditer(text):
                    call = call_text(text, m.end() - 1)
                    literals = "".join(re.findall(r'"((?:\\.|[^"\\])*)"', call))
                    conv = FLOAT_CONV.search(literals.replace("%%", ""))
                    if conv:
                        bad.append("%s:%d: %s with %s: a number printed in the thread's locale (wvbi_core_snprintf)" %
                                   (rel, line_of(m.start()), m.group(1), conv.group(0)))
    return bad


def main():
    bad = check(sys.argv[1])
    for b in bad:
        print(b)
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
