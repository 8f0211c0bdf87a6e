#!/usr/bin/env bash
# The link check on the source tree, and on a small tree made to fail (a link
# outside the tree, a missing file, an anchor that is no heading, a path in
# backquotes that is not there, a section that does not exist, an address not
# listed, the old citation of the unpublished reference), so that the check
# itself can fail.
set -u
src=$(cd "$1" && pwd)
py=/usr/bin/python3
fail=0
$py "$src/tests/structure/check_links.py" "$src" || fail=1
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
mkdir -p "$tmp/docs" "$tmp/src/traffic"
touch "$tmp/src/traffic/sumo.c"
cat > "$tmp/docs/reference.md" <<'EOF'
# Reference
## 4. Pavement
## 12. Addresses on the web
- https://example.org/listed
EOF
cat > "$tmp/docs/design.md" <<'EOF'
# Design
## The same bytes
**A paragraph title.** text
```
[not a link](nowhere.md) `src/in/a/code/block.c`
```
EOF
cat > "$tmp/README.md" <<'EOF'
# wvbi
Good: [design](docs/design.md#the-same-bytes), `src/traffic/sumo.c:12-30`, `sumo.c`,
`results/demo/`, `/usr/bin/python3`, `DIR/traffic/x.csv`, docs/design.md, "The same bytes",
docs/design.md, "A paragraph title", docs/reference.md §4, https://example.org/listed.
[outside](../outside.md) and [missing](docs/gone.md) and [anchor](docs/design.md#no-such-heading).
Paths: `src/traffic/gone.c`, `gone.c`, `shared/paper/`.
Sections: docs/design.md, "No such section", and docs/reference.md §7.
An address: https://example.org/unlisted
EOF
printf '/* Eq. 13 (reference \302\2476). */\n' > "$tmp/src/traffic/old.c"
out=$($py "$src/tests/structure/check_links.py" "$tmp" 2>&1); rc=$?
[ $rc -eq 1 ] || { echo "FAIL: the check passed a tree with broken links (exit $rc): $out"; fail=1; }
expect() {
  grep -qF -- "$1" <<< "$out" || { echo "FAIL: not reported: $1"; fail=1; }
}
expect 'README.md:5: link ../outside.md points outside the repository'
expect 'README.md:5: link docs/gone.md: no such file in the repository'
expect 'README.md:5: link docs/design.md#no-such-heading: docs/design.md has no heading with the anchor #no-such-heading'
expect 'README.md:6: `src/traffic/gone.c`: no such file in the repository'
expect 'README.md:6: `gone.c`: no file of that name in the repository'
expect 'README.md:6: `shared/paper/`: not a path of the repository'
expect 'README.md:7: docs/design.md, "No such section": no such heading or paragraph title in docs/design.md'
expect 'README.md:7: docs/reference.md §7: no such section'
expect 'README.md:8: https://example.org/unlisted: an address not listed in docs/reference.md'
expect 'src/traffic/old.c:1: cites the unpublished reference by section'
n=$(grep -c . <<< "$out")
[ "$n" -eq 10 ] || { echo "FAIL: $n problems reported, 10 expected (a good line was reported?):"; echo "$out"; fail=1; }
[ $fail -eq 0 ] && echo "links: ok" || { echo "the check said, on the tree made to fail:"; echo "$out"; }
exit $fail
