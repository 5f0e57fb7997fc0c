#!/usr/bin/env bash
# The operator's window (inside a network namespace, via scripts/netns-run.sh), under Xvfb: hmpc view connected
# to a lockstep system shows the robot (screenshots through mjr_readPixels: not blank, the robot's pixels in the
# 3D view, changing as it moves), and a click on a weight's slider and on the cost menu (xdotool, at the places
# --print-layout gives) sends the operator command, which the planner acknowledges.
# Usage: view.sh HMPC
set -uo pipefail
hmpc=$1
source "$(dirname "$0")/../fixtures/expect.sh"
work=$(mktemp -d)
pids=()
trap 'kill "${pids[@]}" 2>/dev/null; wait 2>/dev/null; rm -rf "$work"' EXIT

# Without a display it says so in one line and exits 1.
expect 1 "^hmpc view: no display \(.*\); run it where there is one, or under Xvfb" -- env -u DISPLAY "$hmpc" view --seconds 1

Xvfb -displayfd 3 -screen 0 1024x1400x24 -nolisten tcp 3> "$work/display" 2> "$work/xvfb.log" &
pids+=($!)
for _ in $(seq 100); do [ -s "$work/display" ] && break; sleep 0.1; done
[ -s "$work/display" ] || { echo "FAIL: Xvfb did not start"; cat "$work/xvfb.log"; exit 1; }
export DISPLAY=":$(cat "$work/display")"
"$hmpc" up --scenario reach --seconds 60 --lockstep > "$work/up.log" 2>&1 &
pids+=($!)
"$hmpc" view --size 800x1300 --seconds 40 --print-layout --screenshot "$work/a.ppm@8" --screenshot "$work/b.ppm@14" \
  > "$work/view.log" 2>&1 &
view=$!
pids+=($view)
# The controls' places, once the first status built them.
for _ in $(seq 300); do grep -q "^layout: Cost/stand " "$work/view.log" && break; sleep 0.1; done
grep -q "^layout: Cost/stand " "$work/view.log" || { echo "FAIL: no layout"; cat "$work/view.log"; exit 1; }
window=$(xdotool search --name "hmpc view" | head -1)
click() {  # X Y in the window
  xdotool mousemove --window "$window" "$1" "$2" click 1
  sleep 0.5
}
wait_for() {  # PATTERN: waits up to 20 s for it in the view's output
  for _ in $(seq 200); do grep -qE -- "$1" "$work/view.log" && return 0; sleep 0.1; done
  return 1
}
# A slider: a click a quarter of the way along stand_height's weight (its range is the library's).
place() {  # NAME: the control's x, y (its top), width and height in the window
  grep "^layout: $1 " "$work/view.log" | head -1 | awk '{print $(NF-3), $(NF-2), $(NF-1), $NF}'
}
read -r x y w h < <(place "Weights of stand/stand_height")
click $((x + w / 4)) $((y + h / 2))
if wait_for "^hmpc view: sent weight stand.stand_height [0-9.e+]+ " && wait_for "^hmpc view: accepted: .*stand_height"; then
  echo "ok: the slider: $(grep -E '^hmpc view: (sent weight|accepted)' "$work/view.log" | tr '\n' ' ' | cut -c1-200)"
else
  echo "FAIL: the slider sent no weight, or no acknowledgement"; cat "$work/view.log" | grep -v "^layout"; failures=$((failures + 1))
fi
# The cost menu: its row r_stance.
read -r x y w h < <(place "Cost/r_stance")
click $((x + w / 2)) $((y + h / 2))
if wait_for "^hmpc view: sent switch r_stance " && wait_for "^hmpc view: accepted: .*r_stance"; then
  echo "ok: the menu: $(grep -E '^hmpc view: (sent switch|accepted: .*r_stance)' "$work/view.log" | tr '\n' ' ' | cut -c1-200)"
else
  echo "FAIL: the menu sent no switch, or no acknowledgement"; grep -v "^layout" "$work/view.log"; failures=$((failures + 1))
fi
wait "$view"
status=$?
grep -E "frames in" "$work/view.log"
[ $status -eq 0 ] || { echo "FAIL: hmpc view exited $status"; failures=$((failures + 1)); }
# The screenshots: not blank, the robot's orange in the 3D view (right of the panel), and the two differ there.
/usr/bin/python3 - "$work/a.ppm" "$work/b.ppm" "$(grep '^layout: Planner/Resume' "$work/view.log" | awk '{print $3 + $5}')" <<'PY' || failures=$((failures + 1))
import sys
def read(path):
    data = open(path, "rb").read()
    parts = data.split(b"\n", 3)
    width, height = map(int, parts[1].split())
    return width, height, parts[3]
wa, ha, a = read(sys.argv[1])
wb, hb, b = read(sys.argv[2])
left = int(sys.argv[3]) + 20
def orange(p, w, x0):
    n = 0
    for y in range(0, len(p) // (3 * w), 2):
        for x in range(x0, w, 2):
            r, g, bl = p[3 * (y * w + x): 3 * (y * w + x) + 3]
            n += r > 90 and r > g + 30 and g > bl
    return n
oa, ob = orange(a, wa, left), orange(b, wb, left)
changed = sum(1 for i in range(3 * left, len(a), 3) if (i // 3) % wa >= left and a[i] != b[i])
ok = (wa, ha) == (800, 1300) and len(set(a[::997])) > 20 and oa > 500 and ob > 500 and changed > 1000
print(("ok" if ok else "FAIL") + f": screenshots {wa}x{ha}: robot pixels {oa} and {ob}, {changed} pixels of the 3D view changed")
sys.exit(0 if ok else 1)
PY
[ "$failures" -eq 0 ] && echo "all view checks passed"
exit $((failures > 0))
