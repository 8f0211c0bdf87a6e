#!/usr/bin/env bash
# The README's CLI tour and the commands' --help say the same (issue 27):
# every command and option the tour shows is in that command's --help, and
# every command of `wvbi --help` (and every subcommand of `wvbi traffic`) is
# in the tour, and the traffic command's line in `wvbi --help` names each
# of its subcommands. Also run on a copy of the README made to fail.
#   usage: test_help.sh WVBI SOURCE_DIR
set -u
wvbi=$(readlink -f "$1"); src=$(cd "$2" && pwd)
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
compare() { # README: the tour against the help; prints the differences, exit 1 if any
  /usr/bin/python3 - "$wvbi" "$1" << 'PY'
import re, subprocess, sys
wvbi, readme = sys.argv[1], sys.argv[2]
text = open(readme, encoding="utf-8").read()
m = re.search(r"## A quick tour of the CLI\n+```sh\n(.*?)```", text, re.S)
if not m:
    sys.exit("FAIL: %s has no 'A quick tour of the CLI' block" % readme)
lines, cur = [], ""
for l in m.group(1).splitlines():
    cur += l.split("#")[0].rstrip()
    if cur.endswith("\\"):
        cur = cur[:-1] + " "
        continue
    if cur.strip():
        lines.append(cur.strip())
    cur = ""
def help_of(cmd):
    r = subprocess.run([wvbi] + cmd + ["--help"], capture_output=True, text=True)
    return r.stdout + r.stderr
errors, shown = [], set()
for l in lines:
    words = l.split()
    if not words[0].endswith("wvbi"):
        continue
    cmd = [w for w in words[1:] if not w.startswith("-")][:1]
    if cmd == ["traffic"]:
        cmd = words[1:3]
    shown.add(" ".join(cmd))
    h = help_of(cmd[:1])
    for opt in (w.split("=")[0] for w in words if w.startswith("--")):
        if opt != "--help" and not re.search(re.escape(opt) + r"\b", h):
            errors.append("the tour's `%s` shows %s, which `wvbi %s --help` does not know" % (" ".join(cmd), opt, cmd[0]))
commands = re.findall(r"^  ([a-z][a-z-]+)  ", help_of([]), re.M)
subs = re.findall(r"wvbi traffic (\w+)", help_of(["traffic"]))
for c in commands + ["traffic " + s for s in subs]:
    if c != "traffic" and c not in shown:
        errors.append("`wvbi %s` (in wvbi's help) is not in the README's tour" % c)
summary = re.search(r"^  traffic +(.*)$", help_of([]), re.M)
for s in subs:  # the traffic command's one line in `wvbi --help` names each of its subcommands
    if not summary or not re.search(r"\b%s\b" % s, summary.group(1)):
        errors.append("`wvbi --help` sums up traffic without its subcommand %s" % s)
for e in errors:
    print("FAIL: " + e)
if not errors:
    print("help: ok, %d tour lines, %d commands and %d traffic subcommands, each in the other" % (len(lines), len(commands), len(subs)))
sys.exit(1 if errors else 0)
PY
}
fail=0
compare "$src/README.md" || fail=1
# made to fail: an option the command has not, and a command the tour lost
sed -e 's|build/wvbi check scenarios/queensferry-convoy.yaml |build/wvbi check scenarios/queensferry-convoy.yaml --no-such-option |' \
    -e '/build\/wvbi assess-accel/d' "$src/README.md" > "$tmp/README.md"
out=$(compare "$tmp/README.md" 2>&1); rc=$?
{ [ $rc -eq 1 ] && grep -q "shows --no-such-option, which .wvbi check --help. does not know" <<< "$out" &&
  grep -q "wvbi assess-accel. (in wvbi's help) is not in the README's tour" <<< "$out"; } \
  || { echo "FAIL: the comparison missed a difference (exit $rc): $out"; fail=1; }
[ $fail -eq 0 ] && echo "help tour: ok"
exit $fail
