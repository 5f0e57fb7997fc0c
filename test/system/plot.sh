#!/usr/bin/env bash
# Plots (inside a network namespace, via scripts/netns-run.sh, for the LCM log): scripts/plot.py turns a trace,
# a run's JSON report and an LCM log into PNG and SVG figures, and refuses malformed input with the file (and
# the line) and exit status 1.
# Usage: plot.sh HMPC
set -uo pipefail
hmpc=$1
plot="$(dirname "$0")/../../scripts/plot.py"
source "$(dirname "$0")/../fixtures/expect.sh"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

"$hmpc" run stand --seconds 2 --trace "$work/stand.csv" --json > "$work/stand.json" 2> "$work/run.log" ||
  { echo "FAIL: hmpc run"; cat "$work/run.log"; exit 1; }
"$hmpc" up --seconds 2 --lockstep --log "$work/up.lcmlog" > "$work/up.log" 2>&1 || { echo "FAIL: hmpc up"; cat "$work/up.log"; exit 1; }
mkdir "$work/figures"
if "$plot" --hmpc "$hmpc" --out "$work/figures" "$work/stand.csv" "$work/stand.json" "$work/up.lcmlog" > "$work/plot.log" 2>&1; then
  echo "ok: plot.py wrote $(wc -l < "$work/plot.log") files"
else
  echo "FAIL: plot.py"; cat "$work/plot.log"; failures=$((failures + 1))
fi
for figure in stand-torso stand-balance stand-lag stand-cost stand-iteration up-lag up-cost up-iteration up-torso; do
  png="$work/figures/$figure.png" svg="$work/figures/$figure.svg"
  if [ "$(head -c 8 "$png" 2>/dev/null | od -An -tx1 | tr -d ' \n')" = "89504e470d0a1a0a" ] && [ "$(stat -c %s "$png")" -gt 5000 ] &&
     grep -q "<svg" "$svg" 2>/dev/null; then
    echo "ok: $figure as PNG ($(stat -c %s "$png") bytes) and SVG"
  else
    echo "FAIL: $figure: no PNG or SVG"; failures=$((failures + 1))
  fi
done

# Malformed input: each refused, naming the file and what was wrong, with exit status 1 and no figure.
{ head -1 "$work/stand.csv"; sed -n 2p "$work/stand.csv" | cut -d, -f1-5; } > "$work/cut.csv"  # a row cut short
printf 'time,cost\n0.1,stand\n' > "$work/other.csv"
sed '3s/^[^,]*,/oops,/' "$work/stand.csv" > "$work/word.csv"
printf '{"fell": false' > "$work/broken.json"
printf '{"fell": false}\n' > "$work/other.json"
printf '\xed\xa1\xda\x01 not events' > "$work/bad.lcmlog"
printf 'hello\n' > "$work/notes.txt"
mkdir "$work/bad"
expect 1 "error: .*cut.csv:2: expected [0-9]+ fields as in the header" -- "$plot" --out "$work/bad" "$work/cut.csv"
expect 1 "error: .*other.csv:1: not a trace of hmpc run --trace: no column torso_z" -- "$plot" --out "$work/bad" "$work/other.csv"
expect 1 "error: .*word.csv:3: column time: expected a number, got 'oops'" -- "$plot" --out "$work/bad" "$work/word.csv"
expect 1 "error: .*broken.json:1: not JSON" -- "$plot" --out "$work/bad" "$work/broken.json"
expect 1 "error: .*other.json: not a report of hmpc run --json" -- "$plot" --out "$work/bad" "$work/other.json"
# The sync word and then no events: hmpc spy refuses the log as corrupt, and plot.py says so.
expect 1 "error: .*bad.lcmlog: hmpc spy could not read the log: .*not an lcm-logger log read whole" -- \
  "$plot" --hmpc "$hmpc" --out "$work/bad" "$work/bad.lcmlog"
expect 1 "error: .*notes.txt: not a trace \(.csv\), a run's report \(.json\) or an LCM log" -- "$plot" --out "$work/bad" "$work/notes.txt"
expect 1 "error: .*missing.csv: No such file or directory" -- "$plot" --out "$work/bad" "$work/missing.csv"
expect 1 "error: --out .*nowhere: no such folder" -- "$plot" --out "$work/nowhere" "$work/stand.csv"
[ -z "$(ls "$work/bad")" ] || { echo "FAIL: figures from malformed input: $(ls "$work/bad")"; failures=$((failures + 1)); }

[ "$failures" -eq 0 ] && echo "all plot checks passed"
exit $((failures > 0))
