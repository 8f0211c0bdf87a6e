# Sourced by CLI tests: expect CODE "TEXT" -- command...: the command exits
# with CODE and its output (stdout and stderr) holds TEXT; else a FAIL line
# and fail=1.
expect() {
  local code=$1 text=$2; shift 3
  local out; out=$("$@" 2>&1); local rc=$?
  if [ $rc -ne "$code" ] || ! grep -qF -- "$text" <<< "$out"; then
    echo "FAIL: [$rc, want $code] $* : wanted '$text', got: $(head -c 400 <<< "$out")"; fail=1
  fi
}
