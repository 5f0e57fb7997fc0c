#!/usr/bin/env bash
# Faults of the LCM system, inside a network namespace holding only lo (run through scripts/netns-run.sh):
# malformed messages on every channel, a NaN policy and a NaN state, a command of an unknown kind, a delayed
# policy, and the planner killed mid-run and restarted. Nothing may crash, nothing may pass silently, and a restarted planner takes over.
# Usage: faults.sh HMPC INJECT
set -uo pipefail
hmpc=$1
inject=$2
work=$(mktemp -d)
trap 'kill $(jobs -p) 2>/dev/null; rm -rf "$work"' EXIT
source "$(dirname "$0")/../fixtures/expect.sh"  # failures=0, check

"$hmpc" control > "$work/control.log" 2>&1 &
control=$!
# The planner runs at the planner's default settings, faster than the stand scenario's 10 ms dynamics: what this
# test reads from its log (the malformed count) comes with its once-a-second heartbeat, after an iteration, and
# the planner is killed 1.3 s after the faults.
fast=(--substep 0 --fd-stride 2)
nice -n 10 "$hmpc" plan "${fast[@]}" > "$work/plan1.log" 2>&1 &
plan=$!
sleep 0.5
"$hmpc" sim --seconds 9 > "$work/sim.log" 2>&1 &
sim=$!
sleep 2.5
"$inject" garbage
"$inject" bad-policy
"$inject" bad-state
"$inject" commands
sleep 0.3
"$inject" delayed-policy
delayed=1
# The planner dies once the controller follows its policies again past the delayed one (so that the death
# gives a fallback of its own) and its heartbeat has reported the malformed messages: a fixed 0.7 s was once
# too short for a planner iteration under CI's load, and the two fallbacks merged into one. 0.7 s to 4 s.
# A planner's policy that reaches the controller before its next state supersedes the delayed one (it is
# newer), so no control tick finds it stale; that is right, and a controller descheduled under CI's load takes
# both from its queue at once (one CI run had no stale fallback before the planner's death). The delayed
# policy is then sent again, every 0.5 s until a tick has found one stale. The controller says a stale fallback
# that ended within the stale bound as a "short fallback" line, a longer one as FALLBACK and then "following".
sleep 0.7
for i in $(seq 33); do
  awk '/policy stale/{f=1} f && /following the policy|short fallback/{found=1} END{exit !found}' "$work/control.log" &&
    grep -qE "[1-9][0-9]* malformed" "$work/plan1.log" && break
  if [ $((i % 5)) -eq 0 ] && ! grep -q "policy stale" "$work/control.log"; then
    "$inject" delayed-policy
    delayed=$((delayed + 1))
  fi
  sleep 0.1
done
echo "delayed policies sent: $delayed"
kill -9 "$plan"
wait "$plan" 2>/dev/null
sleep 0.3
nice -n 10 "$hmpc" plan "${fast[@]}" > "$work/plan2.log" 2>&1 &
plan=$!
wait "$sim"
sim_status=$?
kill -TERM "$control" "$plan"
wait "$control"
control_status=$?
wait "$plan"
plan_status=$?

echo "sim exited $sim_status, control $control_status, restarted plan $plan_status"
[ "$control_status" -eq 0 ] && echo "ok: the controller did not crash" || { echo "FAIL: controller exited $control_status"; failures=$((failures + 1)); }
[ "$plan_status" -eq 0 ] && echo "ok: the restarted planner did not crash" || { echo "FAIL: planner exited $plan_status"; failures=$((failures + 1)); }
# On the wall clock of a loaded 2-core machine the robot may fall (status 3; BENCHMARKS.md); it must not crash.
[ "$sim_status" -eq 0 ] || [ "$sim_status" -eq 3 ] && echo "ok: the sim did not crash (status $sim_status)" || { echo "FAIL: sim exited $sim_status"; failures=$((failures + 1)); }
check "$work/control.log" "refused a malformed policy message" "controller counts a malformed policy"
check "$work/control.log" "refused a malformed state message" "controller counts a malformed state"
check "$work/control.log" "refused policy: policy .* has a value that is not finite" "controller refuses a NaN policy"
check "$work/control.log" "refused state: robot state has a value that is not finite" "controller refuses a NaN state"
check "$work/control.log" "FALLBACK -- policy stale: holding the last policy's final knot" "controller falls back when the planner dies, and says why"
# The delayed policy (planned at time 0, newest sequence) is taken and found stale; the planner's next policy
# is newer, so the controller follows it again (a short fallback, or a long one on a slow planner iteration);
# later the planner's death gives the second fallback. Each line that names the reason counts.
stale=$(grep -c "policy stale" "$work/control.log")
[ "$stale" -ge 2 ] && echo "ok: a delayed policy and the planner's death each give a fallback ($stale)" || { echo "FAIL: $stale stale fallbacks (want 2)"; failures=$((failures + 1)); }
awk '/policy stale/{f=1} f && /following the policy/{print; exit}' "$work/control.log" > "$work/recovered"
check "$work/recovered" "following the policy" "the restarted planner's policies take over"
# The answers to the cost commands (101-104) depend on the planner iterating before it is killed, which a fallen
# robot's contacts can slow to a crawl on the wall clock; operator.sh pins them in lockstep. The unknown kind is
# answered at once, before the planner's next iteration.
check "$work/plan1.log" "command 105 REFUSED: unknown command kind 42" "planner refuses an unknown kind"
check "$work/plan1.log" "[1-9][0-9]* malformed" "planner counts malformed messages"
check "$work/sim.log" "did not fall|FELL" "the sim reports its outcome"
check "$work/sim.log" "\([1-9][0-9]* malformed" "the sim counts malformed controls"
grep -E "torso|FELL" "$work/sim.log"
grep -E "FALLBACK|following|short fallback|refused policy" "$work/control.log"
echo "$failures failures"
exit $((failures > 0))
