# Sourced by the shell tests: `expect STATUS PATTERN -- COMMAND...` runs COMMAND and checks its exit status and
# that PATTERN (an extended regex) appears in its output (stdout and stderr); failures are counted in $failures.
failures=0
expect() {
  local status=$1 pattern=$2
  shift 3
  local out
  out=$("$@" 2>&1)
  local got=$?
  if [ "$got" -ne "$status" ] || ! grep -qE -- "$pattern" <<<"$out"; then
    echo "FAIL: $* -> status $got (want $status), wanted /$pattern/ in:"
    echo "$out" | head -20
    failures=$((failures + 1))
  else
    echo "ok: $* -> $(head -1 <<<"$out" | cut -c1-120)"
  fi
}
