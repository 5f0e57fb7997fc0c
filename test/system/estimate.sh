#!/usr/bin/env bash
# The state estimator in the LCM system, inside a network namespace holding only lo (scripts/netns-run.sh):
# hmpc up --estimate --lockstep. The robot publishes its sensor readings and, apart, its true state; the
# estimator (inside the controller by default) calibrates while the robot hangs in the harness, then the
# planner and the controller run on its states and keep the humanoid standing. Bad sensor messages are refused
# and counted, never passed on. Then the estimator as a process of its own (--estimator process).
# Usage: estimate.sh HMPC INJECT
set -uo pipefail
hmpc=$1
inject=$2
work=$(mktemp -d)
trap 'kill $(jobs -p) 2>/dev/null; rm -rf "$work"' EXIT
source "$(dirname "$0")/../fixtures/expect.sh"  # failures=0, check, refute, expect

"$hmpc" up --estimate --lockstep --seconds 4 --log "$work/run.lcmlog" > "$work/up.log" 2>&1 &
up=$!
# Once the robot is released (the estimator calibrated, the controller follows a policy): bad sensor input.
for _ in $(seq 600); do grep -q "hmpc sim: released" "$work/up.log" && break; sleep 0.1; done
"$inject" bad-sensors
"$inject" garbage
# The robot's sensors fall silent for 1.5 s (its process stopped): said (in lockstep past 1 s, as the robot
# waits for each plan), and said again when they return.
sim=$(grep -oE "started sim \(pid [0-9]+" "$work/up.log" | grep -oE "[0-9]+$")
kill -STOP "$sim"
sleep 1.5
kill -CONT "$sim"
wait "$up"
status=$?
echo "hmpc up exited $status"
[ "$status" -eq 0 ] && echo "ok: the system ran to its end and the robot did not fall" || {
  echo "FAIL: hmpc up exited $status; what its processes said last:"
  grep -E "exited|error|FELL|fell|not keeping up|FALLBACK" "$work/up.log" | tail -n 20
  failures=$((failures + 1))
}
check "$work/up.log" "hmpc sim: .*publishes its sensor readings \(HMPC_SENSORS\)" "the robot publishes its sensors, not its state"
check "$work/up.log" "hmpc estimate: t=[0-9.]+ s  calibrated: accelerometer bias \(.*\) m/s\^2 over 0.50 s still in the harness" "the estimator calibrates in the harness"
check "$work/up.log" "hmpc sim: released: the controller follows a policy" "the controller follows a policy planned on the estimate"
check "$work/up.log" "hmpc estimate: t=[0-9.]+ s  refused a reading: not finite" "a reading that is not finite is refused, with the reason"
check "$work/up.log" "hmpc estimate: t=[0-9.]+ s  refused: sensor message for another robot" "another robot's reading is refused"
check "$work/up.log" "hmpc estimate: t=[0-9.]+ s  refused a malformed sensor message" "undecodable bytes are refused"
check "$work/up.log" "hmpc estimate: [0-9]+ readings, [0-9]+ states published \([0-9]+ not confident\); 1 readings refused, [1-9][0-9]* malformed" "the estimator counts what it refused"
check "$work/up.log" "hmpc sim: did not fall" "the robot stands on the estimate"
check "$work/up.log" "hmpc estimate: no sensor reading for 1000 ms: the robot's sensors are silent" "silent sensors are said"
check "$work/up.log" "hmpc estimate: sensor readings again after [0-9]+ ms of silence" "and their return"
check "$work/up.log" "\| estimate: confident" "hmpc up's status line shows the estimator"
check "$work/up.log" "hmpc control: the state estimator runs here" "the estimator runs inside the controller"
refute "$work/up.log" "started estimate" "no estimate process beside the controller's estimator"
# Every channel of the estimated system, with its type, is in the log.
"$hmpc" spy --log "$work/run.lcmlog" --json > "$work/spy.json" 2>&1
for pair in HMPC_SENSORS:lcmt_sensors HMPC_TRUTH:lcmt_robot_state HMPC_STATE:lcmt_robot_state HMPC_ESTIMATOR:lcmt_estimator_status; do
  check "$work/spy.json" "\"channel\":\"${pair%%:*}\",\"type\":\"hmpc.${pair##*:}\",\"count\":[1-9]" "${pair%%:*} carries ${pair##*:}"
done
# The monitor pairs the estimate with the truth by sequence over the last 2 s of the log (in lockstep, a few
# hundred steps).
pairs=$(grep -oE '"estimate_vs_truth":\{"pairs":[0-9]+' "$work/spy.json" | grep -oE '[0-9]+$')
velocity=$(grep -oE '"velocity_rms_m_s":[0-9.e-]+' "$work/spy.json" | grep -oE '[0-9.e-]+$')
echo "spy: ${pairs:-no} pairs of estimate and truth, root velocity error ${velocity:-?} m/s RMS"
if [ "${pairs:-0}" -ge 100 ] && awk -v v="${velocity:-1}" 'BEGIN { exit !(v < 0.05) }'; then
  echo "ok: hmpc spy sets the estimate beside the truth"
else
  echo "FAIL: hmpc spy's estimate_vs_truth: ${pairs:-none} pairs, velocity error ${velocity:-none}"; failures=$((failures + 1))
fi
grep -E "hmpc estimate|released|did not fall|FELL" "$work/up.log"

# This build's estimator on the log's readings, against its true states: the same figures as the estimates the
# system published (one stream of readings, one estimator), within what the recorder may have missed.
"$hmpc" bench estimate "$work/run.lcmlog" --json > "$work/bench.json" 2> "$work/bench.err"
status=$?
replayed=$(grep -oE '"estimation":\{"calibrated":true,"velocity_rms_m_s":[0-9.e-]+' "$work/bench.json" | grep -oE '[0-9.e-]+$')
logged=$(grep -oE '"logged_estimation":\{"calibrated":true,"velocity_rms_m_s":[0-9.e-]+' "$work/bench.json" | grep -oE '[0-9.e-]+$')
echo "bench estimate: exit $status, velocity error ${replayed:-?} m/s RMS replayed, ${logged:-?} as logged"
if [ "$status" -eq 0 ] && awk -v r="${replayed:-1}" -v l="${logged:-0}" 'BEGIN { exit !(r < 0.05 && r <= 1.2 * l + 1e-4 && l <= 1.2 * r + 1e-4) }'; then
  echo "ok: hmpc bench estimate replays the log's readings to the system's own figures"
else
  echo "FAIL: hmpc bench estimate"; cat "$work/bench.json" "$work/bench.err"; failures=$((failures + 1))
fi
expect 1 "has no true state \(HMPC_TRUTH\)" -- "$hmpc" bench estimate "$work/up.log"
expect 1 "cannot read the log" -- "$hmpc" bench estimate "$work/missing.lcmlog"
expect 2 "bench estimate: unknown argument '--silence-ms'" -- "$hmpc" bench estimate "$work/run.lcmlog" --silence-ms 5

# The estimator as a process of its own; the planner's flags still reach the planner (not the process beside
# it in hmpc up's list).
expect 2 "up: --estimator: 'gpu' is not a place for the estimator \(valid: control, process\)" -- \
  "$hmpc" up --estimate --estimator gpu
"$hmpc" up --estimate --estimator process --lockstep --seconds 2 --sweeps 1 > "$work/process.log" 2>&1
status=$?
[ "$status" -eq 0 ] && echo "ok: hmpc up --estimator process ran to its end" ||
  { echo "FAIL: hmpc up --estimator process exited $status"; tail -20 "$work/process.log"; failures=$((failures + 1)); }
check "$work/process.log" "hmpc up: started estimate \(pid [0-9]+\)" "the estimator runs as a process of its own"
check "$work/process.log" "hmpc estimate: t=[0-9.]+ s  calibrated" "it calibrates"
check "$work/process.log" "hmpc sim: did not fall" "the robot stands on its estimate"
refute "$work/process.log" "hmpc control: the state estimator runs here" "the controller answers the estimate process's states"
echo "$failures failures"
exit $((failures > 0))
