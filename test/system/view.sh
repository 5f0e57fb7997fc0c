#!/usr/bin/env bash
# The operator's window (inside a network namespace, via scripts/netns-run.sh), under Xvfb: hmpc view connected
# to a lockstep system shows the robot (screenshots through mjr_readPixels: not blank, the robot's pixels in the
# 3D view, changing as it moves), and a click on a weight's slider and on the cost menu (xdotool, at the places
# --print-layout gives) sends the operator command, which the planner acknowledges. On the estimate (hmpc up
# --estimate) it receives the true state beside it and says how far the estimate is from it.
# The same window in process (`hmpc run reach --estimate --view`): its screenshots, a cost switch from the menu
# reaching the run's agent, pause and resume (a lockstep run holds the robot while paused), and the estimate
# beside the truth.
# Usage: view.sh HMPC
set -uo pipefail
hmpc=$1
source "$(dirname "$0")/../fixtures/expect.sh"
work=$(mktemp -d)
pids=()
trap 'kill "${pids[@]}" 2>/dev/null; wait 2>/dev/null; rm -rf "$work"' EXIT

# Without a display it says so in one line and exits 1 (the run before it starts).
expect 1 "^hmpc view: no display \(.*\); run it where there is one, or under Xvfb" -- env -u DISPLAY "$hmpc" view --seconds 1
expect 1 "^hmpc run: --view: no display \(.*\); run it where there is one, or under Xvfb" -- env -u DISPLAY "$hmpc" run stand --view
expect 2 "flags shape the window of --view; add --view" -- "$hmpc" run stand --view-size 640x360

Xvfb -displayfd 3 -screen 0 1024x1400x24 -nolisten tcp 3> "$work/display" 2> "$work/xvfb.log" &
pids+=($!)
for _ in $(seq 100); do [ -s "$work/display" ] && break; sleep 0.1; done
[ -s "$work/display" ] || { echo "FAIL: Xvfb did not start"; cat "$work/xvfb.log"; exit 1; }
export DISPLAY=":$(cat "$work/display")"
"$hmpc" up --scenario reach --seconds 60 --lockstep > "$work/up.log" 2>&1 &
up=$!
pids+=($up)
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
finished() {  # PID LOG WHAT: waits for the process, shows its summary, and requires exit status 0
  wait "$1"
  local status=$?
  grep -E "frames in|did not fall|FELL" "$2"
  [ $status -eq 0 ] || { echo "FAIL: $3 exited $status"; failures=$((failures + 1)); }
}
finished "$view" "$work/view.log" "hmpc view"
# --behaviors names the planner's library; one that is not the planner's (another hash) is said, and a library
# that does not load is an error (exit 1).
"$hmpc" compile "$(dirname "$0")/../../behaviors/stand.yaml" -o "$work/stand.so" > /dev/null
expect 0 "^hmpc view: the planner's behaviors \(hash [0-9a-f]{16}\) are not library 'stand' \(hash [0-9a-f]{16}\)" -- \
  "$hmpc" view --seconds 1 --behaviors "$work/stand.so"
expect 1 "^hmpc view: error: cannot load behavior library" -- "$hmpc" view --seconds 1 --behaviors "$work/missing.so"
# The screenshots: not blank, the robot's orange in the 3D view (right of the panel), and the two differ there.
check_screenshots() {  # A.ppm B.ppm LOG
  /usr/bin/python3 - "$1" "$2" "$(grep '^layout: Planner/Resume' "$3" | head -1 | awk '{print $3 + $5}')" <<'PY'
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
}
check_screenshots "$work/a.ppm" "$work/b.ppm" "$work/view.log" || failures=$((failures + 1))
kill "$up" 2>/dev/null
wait "$up" 2>/dev/null

# On the estimate (hmpc up --estimate): the true state on HMPC_TRUTH is drawn beside the estimate, as a ghost,
# and the window says how far the estimate is from it, pairing the two by robot time.
"$hmpc" up --scenario stand --seconds 40 --lockstep --estimate > "$work/up-estimate.log" 2>&1 &
up=$!
pids+=($up)
"$hmpc" view --size 800x1300 --seconds 12 > "$work/view-estimate.log" 2>&1
check "$work/view-estimate.log" "received [1-9][0-9]* states, [0-9]+ statuses, [0-9]+ policies, [1-9][0-9]* true states" \
  "the view receives the estimate and the true state"
off=$(grep -oE "root off by up to [0-9.]+ cm" "$work/view-estimate.log" | grep -oE "[0-9.]+")
if [ -n "$off" ] && awk -v o="$off" 'BEGIN { exit !(o < 5) }'; then
  echo "ok: the view pairs the estimate with the truth: $(grep -oE 'at [0-9]+ frames.*' "$work/view-estimate.log")"
else
  echo "FAIL: the view paired no estimate with the truth, or finds it ${off:-?} cm off"; cat "$work/view-estimate.log"
  failures=$((failures + 1))
fi
kill "$up" 2>/dev/null
wait "$up" 2>/dev/null

# In process: `hmpc run SCENARIO --view` shows its own closed loop, and the same controls act on it; on the
# estimate, as over LCM, the robot is the estimate and the truth is beside it.
"$hmpc" run reach --estimate --lockstep --seconds 10 --view --view-size 800x1300 --view-print-layout --view-priority normal \
  --view-screenshot "$work/c.ppm@3" --view-screenshot "$work/d.ppm@6" > "$work/run.log" 2>&1 &
run=$!
pids+=($run)
log="$work/run.log"
for _ in $(seq 300); do grep -q "^layout: Cost/stand " "$log" && break; sleep 0.1; done
window=$(xdotool search --name "hmpc run" | head -1)
place_in() {  # NAME
  grep "^layout: $1 " "$log" | head -1 | awk '{print $(NF-3), $(NF-2), $(NF-1), $NF}'
}
wait_in() {  # PATTERN
  for _ in $(seq 300); do grep -qE -- "$1" "$log" && return 0; sleep 0.1; done
  return 1
}
# The menu's row of the running cost: a switch the run's agent applies (and the robot stays up).
read -r x y w h < <(place_in "Cost/stand")
click $((x + w / 2)) $((y + h / 2))
if wait_in "^hmpc run: sent switch stand " && wait_in "^hmpc run: accepted: switched to cost 'stand'"; then
  echo "ok: in process, the menu: $(grep -E "^hmpc run: (sent switch|accepted: switched)" "$log" | tr '\n' ' ' | cut -c1-200)"
else
  echo "FAIL: in process, the menu's switch did not reach the agent"; grep -v "^layout" "$log"; failures=$((failures + 1))
fi
read -r x y w h < <(place_in "Planner/Pause")
click $((x + w / 2)) $((y + h / 2))
if wait_in "^hmpc run: accepted: paused"; then
  read -r x y w h < <(place_in "Planner/Resume")
  click $((x + w / 2)) $((y + h / 2))
fi
if wait_in "^hmpc run: accepted: paused" && wait_in "^hmpc run: accepted: resumed"; then
  echo "ok: in process, pause and resume: $(grep -E '^hmpc run: (sent|accepted)' "$log" | tr '\n' ' ' | cut -c1-200)"
else
  echo "FAIL: in process, pause and resume were not acknowledged"; grep -v "^layout" "$log"; failures=$((failures + 1))
fi
finished "$run" "$log" "hmpc run --view"
# The run printed the agent's answer too (the scenario's own switch at the start, then the menu's).
[ "$(grep -c "^  operator: switched to cost 'stand'" "$log")" -ge 2 ] ||
  { echo "FAIL: the run did not report the menu's switch"; failures=$((failures + 1)); }
check_screenshots "$work/c.ppm" "$work/d.ppm" "$log" || failures=$((failures + 1))
check "$log" "^hmpc run: the estimate against the true state, at [1-9][0-9]* frames where both were of one time" \
  "in process on the estimate, the window pairs the estimate with the truth"
[ "$failures" -eq 0 ] && echo "all view checks passed"
exit $((failures > 0))
