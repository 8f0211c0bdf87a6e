#!/usr/bin/python3
"""The documents point inside the repository, and at what is there.

In README.md, CONTRIBUTING.md and docs/*.md (fenced code blocks left out):
  - every relative link [text](path) resolves to a file or folder of the
    repository, relative to the document, and a link's #anchor is a heading of
    the file it names (GitHub's anchors: lower case, punctuation dropped,
    blanks to hyphens, -1, -2 ... for repeats);
  - every path in backquotes that starts with a folder or file of the
    repository's top level (`src/traffic/sumo.c`, `docs/formats.md`,
    `scripts/baselines.sh`; a :LINE or :FIRST-LAST suffix allowed, a * matched
    as a glob) exists, and so does a bare source file name (`exec.c`,
    `check_layers.py`) somewhere in the repository;
  - a section named after a document, as in docs/design.md, "The same bytes",
    is a heading or a bold paragraph title of that document;
  - docs/reference.md §N names a section N of docs/reference.md;
  - an address on the web is one of those listed in docs/reference.md,
    "Addresses on the web" (listed, never fetched).
In every text file of the repository: no citation of the unpublished
"reference" document by section (its content is docs/reference.md).

usage: check_links.py SOURCE_DIR; exit 1 naming every file:line that breaks it.
"""
import fnmatch
import glob
import os
import re
import sys

DOCS_TOP = ["README.md", "CONTRIBUTING.md"]
TEXT_DIRS = ["src", "include", "docs", "tests", "scripts", "python", "bench", "tools", "data", "cmake",
             "scenarios", "sumo-net"]
TEXT_EXT = (".c", ".h", ".cpp", ".py", ".sh", ".md", ".txt", ".yaml", ".yml", ".cmake", ".in", ".gp", ".csv",
            ".supp", ".xml", ".cfg")
SOURCE_EXT = (".c", ".h", ".cpp", ".py", ".sh", ".cmake", ".gp")
# Source file names the documents give that are not wvbi's.
EXTERNAL = {"routeSampler.py": "SUMO's tool (package sumo-tools)",
            "findAllRoutes.py": "SUMO's tool (package sumo-tools)"}
# First folders of paths outside the repository that the documents name on
# purpose: the install tree (README, "Install") and the folders commands write.
OUTSIDE = {"bin", "lib", "share", "results", "out", "build"}
# The old citation, written so that this file does not match itself.
OLD_CITATION = re.compile(r"\breference \u00a7")
LINK = re.compile(r"!?\[([^\]]*)\]\(([^)\s]+)(?:\s+\"[^\"]*\")?\)")
SPAN = re.compile(r"(`+)(.+?)\1")
URL = re.compile(r"https?://[^\s)>`\"'\]]+")
SECTION_REF = re.compile(r"([\w./-]+\.md)(?:\]\([^)]*\))?,? [\"\u201c']([^\"\u201d']+)[\"\u201d']")
REF_SECTION = re.compile(r"reference\.md(?:\]\([^)]*\))?,? \u00a7(\d+)")
HEADING = re.compile(r"^(#{1,6})\s+(.*?)\s*#*\s*$")
BOLD = re.compile(r"\*\*([^*]+)\*\*")
WEB_SECTION = "Addresses on the web"


def slug(text):
    text = re.sub(r"`", "", text).strip().lower()
    text = re.sub(r"[^\w\- ]", "", text)
    return text.replace(" ", "-")


def norm(text):
    text = re.sub(r"[`*]", "", text).strip().lower()
    return re.sub(r"[\s.:,;]+$", "", text)


def lines_outside_code(path):
    """(line number, text) of a Markdown file, fenced code blocks left out."""
    fence = None
    with open(path, encoding="utf-8") as f:
        for no, line in enumerate(f, 1):
            m = re.match(r"^\s*(```+|~~~+)", line)
            if m:
                if fence is None:
                    fence = m.group(1)[0] * 3
                elif line.strip().startswith(fence):
                    fence = None
                continue
            if fence is None:
                yield no, line.rstrip("\n")


class Doc:
    """The anchors, headings and bold paragraph titles of one Markdown file."""

    def __init__(self, path):
        self.anchors, self.titles, self.numbers = set(), [], set()
        seen = {}
        for _, line in lines_outside_code(path):
            m = HEADING.match(line)
            if m:
                text = m.group(2)
                base = slug(text)
                n = seen.get(base, 0)
                seen[base] = n + 1
                self.anchors.add(base if n == 0 else "%s-%d" % (base, n))
                self.titles.append(norm(text))
                num = re.match(r"(\d+)\.", text)
                if num:
                    self.numbers.add(num.group(1))
            for b in BOLD.findall(line):
                self.titles.append(norm(b))

    def has_title(self, quoted):
        q = norm(quoted)
        for t in self.titles:
            if t == q or (t.startswith(q) and not t[len(q)].isalnum()):
                return True
        return False


class Checker:
    def __init__(self, src):
        self.src = src
        self.errors = []
        self.docs = {}
        self.top = set(os.listdir(src)) - {".git"}
        self.names = set()
        for d in TEXT_DIRS:
            for root, _, files in os.walk(os.path.join(src, d)):
                self.names.update(files)
        self.web = self.listed_addresses()

    def doc(self, path):
        if path not in self.docs:
            self.docs[path] = Doc(path)
        return self.docs[path]

    def error(self, path, no, msg):
        self.errors.append("%s:%d: %s" % (os.path.relpath(path, self.src), no, msg))

    def listed_addresses(self):
        ref = os.path.join(self.src, "docs", "reference.md")
        listed, inside = set(), False
        if not os.path.exists(ref):
            return listed
        for _, line in lines_outside_code(ref):
            m = HEADING.match(line)
            if m:
                inside = m.group(2).split(".", 1)[-1].strip() == WEB_SECTION or m.group(2) == WEB_SECTION
                continue
            if inside:
                listed.update(u.rstrip(".,;") for u in URL.findall(line))
        return listed

    def inside(self, path):
        real = os.path.realpath(path)
        root = os.path.realpath(self.src)
        return real == root or real.startswith(root + os.sep)

    def check_target(self, doc, no, target, what):
        """A relative link's target: inside the repository, existing, anchor a heading."""
        path, _, anchor = target.partition("#")
        if path == "":
            full = doc
        else:
            full = os.path.normpath(os.path.join(os.path.dirname(doc), path))
        if not self.inside(full):
            self.error(doc, no, "%s %s points outside the repository" % (what, target))
            return
        if not os.path.exists(full):
            self.error(doc, no, "%s %s: no such file in the repository" % (what, target))
            return
        if anchor and full.endswith(".md") and anchor not in self.doc(full).anchors:
            self.error(doc, no, "%s %s: %s has no heading with the anchor #%s"
                       % (what, target, os.path.relpath(full, self.src), anchor))

    def check_span(self, doc, no, span):
        """A path in backquotes: a file or folder of the repository, or a place it names on purpose."""
        if re.search(r"[\s<>{}$|=,;()\[\]]", span) or span.startswith(("/", "~", "-")):
            return  # not a path, a placeholder, an absolute path (the system's)
        path = re.sub(r":\d+(-\d+)?$", "", span)
        if "/" not in path:
            if path in self.top:
                return
            if re.fullmatch(r"[\w.+-]+", path) and path.endswith(SOURCE_EXT) and not path.startswith("."):
                if path not in self.names and path not in EXTERNAL:
                    self.error(doc, no, "`%s`: no file of that name in the repository" % span)
            return
        if "/../" in path or path.endswith("/.."):
            return  # a string that holds a path, not a path
        first = path.split("/")[0]
        if first in OUTSIDE and not path.startswith(("./", "../")):
            return  # an install or output folder: what a build or a run makes, present or not
        if path.startswith(("./", "../")):
            full = os.path.normpath(os.path.join(os.path.dirname(doc), path))
        elif first in self.top:
            full = os.path.normpath(os.path.join(self.src, path))
        elif first == "wvbi" and path.endswith(".h"):
            full = os.path.join(self.src, "include", path)  # as #included
        elif first in OUTSIDE or re.fullmatch(r"[A-Z][A-Z0-9_]*", first):
            return  # the install tree, an output folder, a placeholder
        else:
            self.error(doc, no, "`%s`: not a path of the repository (install and output paths start with "
                       "%s or a placeholder in capitals)" % (span, ", ".join(sorted(OUTSIDE))))
            return
        if not self.inside(full):
            self.error(doc, no, "`%s` points outside the repository" % span)
        elif "*" in path or "?" in path:
            if not glob.glob(full):
                self.error(doc, no, "`%s`: no file of the repository matches" % span)
        elif not os.path.exists(full):
            self.error(doc, no, "`%s`: no such file in the repository" % span)

    def check_doc(self, doc):
        ref = os.path.join(self.src, "docs", "reference.md")
        for no, line in lines_outside_code(doc):
            for m in LINK.finditer(line):
                target = m.group(2).strip("<>")
                if re.match(r"[a-z][a-z0-9+.-]*:", target):
                    continue  # an address, checked below
                self.check_target(doc, no, target, "link")
            for m in SPAN.finditer(line):
                self.check_span(doc, no, m.group(2).strip())
            plain = line.replace("`", "")
            for m in SECTION_REF.finditer(plain):
                name = m.group(1)
                here = os.path.dirname(doc)
                cands = [os.path.normpath(os.path.join(here, name)), os.path.join(self.src, name),
                         os.path.join(self.src, "docs", os.path.basename(name))]
                target = next((c for c in cands if os.path.exists(c) and self.inside(c)), None)
                if target is None:
                    self.error(doc, no, "%s: no such document in the repository" % name)
                elif not self.doc(target).has_title(m.group(2)):
                    self.error(doc, no, '%s, "%s": no such heading or paragraph title in %s'
                               % (name, m.group(2), os.path.relpath(target, self.src)))
            for m in REF_SECTION.finditer(plain):
                if not os.path.exists(ref) or m.group(1) not in self.doc(ref).numbers:
                    self.error(doc, no, "docs/reference.md \u00a7%s: no such section" % m.group(1))
            for u in URL.findall(line):
                u = u.rstrip(".,;")
                if u not in self.web:
                    self.error(doc, no, "%s: an address not listed in docs/reference.md, \"%s\""
                               % (u, WEB_SECTION))

    def check_citations(self):
        paths = [os.path.join(self.src, n) for n in sorted(self.top) if n.endswith(".md")]
        for d in TEXT_DIRS:
            for root, dirs, files in os.walk(os.path.join(self.src, d)):
                dirs.sort()
                paths += [os.path.join(root, n) for n in sorted(files) if n.endswith(TEXT_EXT)
                          or n in ("CMakeLists.txt", "Makefile")]
        paths += [os.path.join(self.src, n) for n in ("CMakeLists.txt", "Makefile")]
        for p in paths:
            if not os.path.isfile(p):
                continue
            with open(p, encoding="utf-8", errors="replace") as f:
                for no, line in enumerate(f, 1):
                    if OLD_CITATION.search(line):
                        self.error(p, no, "cites the unpublished reference by section: cite the paper's "
                                   "section or equation, or docs/reference.md \u00a7N")

    def run(self):
        docs = [os.path.join(self.src, n) for n in DOCS_TOP if os.path.exists(os.path.join(self.src, n))]
        docs += sorted(glob.glob(os.path.join(self.src, "docs", "*.md")))
        for d in docs:
            self.check_doc(d)
        self.check_citations()
        return self.errors


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    errors = Checker(os.path.abspath(sys.argv[1])).run()
    for e in errors:
        print(e)
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main())
