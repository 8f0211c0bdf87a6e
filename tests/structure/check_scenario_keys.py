#!/usr/bin/python3
"""docs/scenario.md and the schema (src/scenario/schema.c) name the same keys,
both ways: every key of the schema is documented, and every key the docs
document is one of the schema's.

The schema is read from its libcyaml tables: a `NAME_fields[]` array of
CYAML_FIELD_*("key", ...) entries, a mapping's fields named by its last
argument, a sequence's entries by `&NAME_entry` (CYAML_VALUE_MAPPING of
fields: its keys are "parent[].key"). The docs' keys are the backquoted
names in the first cell of each table row, under the heading of their
section (`## \\`wind\\`` or `### \\`bridge.fe\\``); the keys of a list's
entries ("parent[].key", documented in prose) must appear backquoted in the
section of their list. Fails naming each key found on one side only.

usage: check_scenario_keys.py SOURCE_DIR
"""
import os
import re
import sys

ARRAY = re.compile(r"static const cyaml_schema_field_t (\w+)\[\] = \{(.*?)CYAML_FIELD_END\};", re.S)
ENTRY = re.compile(r"static const cyaml_schema_value_t (\w+) = \{\s*CYAML_VALUE_MAPPING\([^,]+,\s*\w+,\s*(\w+)\)\}", re.S)


def fields(body):
    """(kind, key, the rest of the entry) of each CYAML_FIELD_*(...) of an array's body."""
    for chunk in body.split("CYAML_FIELD_")[1:]:
        m = re.match(r'(\w+)\(\s*"([^"]+)"(.*)', chunk, re.S)
        if m:
            yield m.group(1), m.group(2), m.group(3)


def schema_keys(path):
    text = open(path, encoding="utf-8").read()
    arrays = {m.group(1): m.group(2) for m in ARRAY.finditer(text)}
    entries = {m.group(1): m.group(2) for m in ENTRY.finditer(text)}
    keys = set()

    def walk(name, prefix):
        for kind, key, rest in fields(arrays[name]):
            path = prefix + key
            keys.add(path)
            words = re.findall(r"&?\w+", rest)
            if kind.startswith("MAPPING"):
                child = next((w for w in reversed(words) if w in arrays), None)
                if child:
                    walk(child, path + ".")
            elif kind.startswith("SEQUENCE"):
                ref = next((w[1:] for w in words if w.startswith("&")), None)
                if ref in entries:
                    walk(entries[ref], path + "[].")

    walk("top_fields", "")
    return keys


HEADING = re.compile(r"^#{2,4} `([a-z_.]+)`")
ROW = re.compile(r"^\| ((?:`[^`]+`(?:, )?)+) \|")


def doc_keys(path):
    """The keys of the tables under the sections of keys (a backquoted heading,
    and the top-level table before the first section), and each such
    section's text (keys documented in prose: a list's entries, the sweep's)."""
    keys, sections, prefix = set(), {"": ""}, ""
    for line in open(path, encoding="utf-8"):
        h = HEADING.match(line)
        if h:
            prefix = h.group(1)
            sections.setdefault(prefix, "")
            continue
        if line.startswith("#") and prefix is not None and (prefix or line.startswith("## ")):
            prefix = None  # a section of other things (numbers, ranges, limits): not a key table
            continue
        if prefix is None:
            continue
        sections[prefix] += line
        r = ROW.match(line)
        if r:
            for k in re.findall(r"`([^`]+)`", r.group(1)):
                keys.add((prefix + "." if prefix else "") + k)
    return keys, sections


def main():
    src = sys.argv[1]
    schema = schema_keys(os.path.join(src, "src/scenario/schema.c"))
    documented, sections = doc_keys(os.path.join(src, "docs/scenario.md"))
    errors = []
    for k in sorted(schema):
        if "[]." in k:
            parent, child = k.rsplit("[].", 1)
            text = sections.get(parent.rsplit(".", 1)[0] if "." in parent else parent, "") + sections.get(parent, "")
            if "`%s`" % child not in text:
                errors.append("%s: a key of the schema's %s entries, not in docs/scenario.md's section of %s"
                              % (k, parent, parent))
            continue
        # a key with children is documented by its section, or by its own row; a key of a section written
        # in prose (the sweep's axes) by its name there
        parent, _, leaf = k.rpartition(".")
        prose = sections.get(parent, "")
        in_prose = "`%s`" % leaf in prose and not re.search(r"^\| `", prose, re.M)  # a section without a key table
        if k not in documented and k not in sections and not in_prose and not any(d.startswith(k + ".") for d in documented):
            errors.append("%s: in the schema (src/scenario/schema.c), not in docs/scenario.md" % k)
    for k in sorted(documented - schema):
        errors.append("%s: in docs/scenario.md, not a key of the schema (src/scenario/schema.c)" % k)
    for e in errors:
        print("FAIL: " + e)
    if not errors:
        print("scenario keys: ok, %d keys of the schema, each documented, and no other" % len(schema))
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main())
