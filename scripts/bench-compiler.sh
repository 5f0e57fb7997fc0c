#!/usr/bin/env bash
# Benchmarks of the behavior compiler (BENCHMARKS.md): `hmpc check` over behaviors/, and a behavior edit to a
# running closed loop (edit a weight, compile to a shared library, load it in `hmpc run`, first policy planned).
# Usage: scripts/bench-compiler.sh [RUNS]   (after scripts/build.sh)
set -euo pipefail
cd "$(dirname "$0")/.."
runs=${1:-10}
hmpc=build/bin/hmpc
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

now() { date +%s.%N; }
median_spread() {  # prints "median (min-max)" of the numbers on stdin
  sort -g | awk '{a[NR]=$1} END {m = (NR % 2) ? a[(NR+1)/2] : (a[NR/2] + a[NR/2+1]) / 2; printf "%.2f s (%.2f-%.2f, %d runs)\n", m, a[1], a[NR], NR}'
}

for i in $(seq "$runs"); do
  start=$(now)
  "$hmpc" check behaviors/*.yaml > /dev/null
  awk -v a="$(now)" -v b="$start" 'BEGIN { print a - b }'
done | { printf 'hmpc check behaviors/*.yaml: '; median_spread; }

for i in $(seq "$runs"); do
  # A different weight each time, so nothing is cached anywhere.
  sed "s/weight: 100\$/weight: $((100 + i))/" behaviors/stand.yaml > "$work/stand.yaml"
  start=$(now)
  "$hmpc" compile "$work/stand.yaml" -o "$work/stand.so" > /dev/null
  "$hmpc" run stand --behaviors "$work/stand.so" --seconds 0.02 --no-push > /dev/null
  awk -v a="$(now)" -v b="$start" 'BEGIN { print a - b }'
done | { printf 'edit -> compile -> running closed loop: '; median_spread; }

# Size: every pass of the checker is linear or n log n in the file. Two 1-2 MB files made from stand.yaml: 60 000
# residuals (each one warned unused), and 60 000 unknown top-level keys (past 50 errors, counted and not shown);
# then the project's own behaviors without the C++ compile.
/usr/bin/python3 - "$work" <<'PY'
import sys
base = open("behaviors/stand.yaml").read()
n = 60000
open(f"{sys.argv[1]}/residuals.yaml", "w").write(
    base.replace("residuals:\n", "residuals:\n" + "".join(f"  r{i}: pos(torso).z - {i}\n" for i in range(n))))
open(f"{sys.argv[1]}/keys.yaml", "w").write(base + "".join(f"junk_key_{i}: 1\n" for i in range(n)))
PY
for file in residuals keys; do
  size=$(stat -c %s "$work/$file.yaml")
  for i in $(seq "$runs"); do
    start=$(now)
    "$hmpc" check --no-compile "$work/$file.yaml" > /dev/null 2>&1 || true
    awk -v a="$(now)" -v b="$start" 'BEGIN { print a - b }'
  done | { printf 'hmpc check --no-compile, %s bytes of 60000 %s: ' "$size" "$file"; median_spread; }
done
for i in $(seq "$runs"); do
  start=$(now)
  "$hmpc" check --no-compile behaviors/*.yaml > /dev/null
  awk -v a="$(now)" -v b="$start" 'BEGIN { print a - b }'
done | { printf 'hmpc check --no-compile behaviors/*.yaml: '; median_spread; }
