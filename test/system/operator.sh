#!/usr/bin/env bash
# The operator console against a running system (inside a network namespace, via scripts/netns-run.sh): every
# command is acknowledged in the planner's status, or refused with the reason. The system runs in lockstep: on
# the wall clock a 2-core machine's planner is too slow for the turn (it can fall within seconds), and a fallen
# robot's cost switches to the get-up, which the status checks below would misread.
# Usage: operator.sh HMPC
set -uo pipefail
hmpc=$1
work=$(mktemp -d)
trap 'kill $(jobs -p) 2>/dev/null; rm -rf "$work"' EXIT
source "$(dirname "$0")/../fixtures/expect.sh"
expect 1 "no answer from the planner" -- "$hmpc" op --timeout 0.5 weight stand_height 90
"$hmpc" up --lockstep --seconds 6 --scenario turn > "$work/up.log" 2>&1 &
up=$!
# Wait for the event the checks need: a planner status with the turn's commands applied (each try waits at
# most 0.5 s for an answer; at most 120 tries, and none once hmpc up has ended).
for try in $(seq 120); do
  "$hmpc" op --timeout 0.5 status 2>/dev/null | grep -qE "face_look_at +1 " && break
  kill -0 "$up" 2>/dev/null || break
  sleep 0.1
done
expect 0 "planner at t=.*cost 'stand'.*regularization [0-9.e+-]+, step [01]\.[0-9]{2}" -- "$hmpc" op status
expect 0 "face_look_at +1 " -- "$hmpc" op status
expect 0 "costs: stand \(active\) l_stance r_stance right_step right_stance" -- "$hmpc" op status
expect 0 "accepted: weight of 'stand.stand_height' set to 90" -- "$hmpc" op weight stand.stand_height 90
expect 0 "stand_height +90 " -- "$hmpc" op status
expect 1 "REFUSED: cost 'stand' has no term 'stand_hieght'" -- "$hmpc" op weight stand_hieght 90
expect 1 "REFUSED: weight .* is outside \[0" -- "$hmpc" op weight stand_height -5
expect 1 "REFUSED: unknown cost 'fly'" -- "$hmpc" op switch fly
expect 0 "accepted: parameter 'look_target' set" -- "$hmpc" op set look_target 0 -5 1.4
expect 1 "REFUSED: parameter 'look_target' has 3 values, got 2" -- "$hmpc" op set look_target 1 2
expect 1 "REFUSED: unknown parameter 'look_targte'" -- "$hmpc" op set look_targte 1 2 3
expect 0 "accepted: paused" -- "$hmpc" op pause
expect 0 "PAUSED" -- "$hmpc" op status
expect 0 "accepted: resumed" -- "$hmpc" op resume
expect 2 "usage: hmpc op" -- "$hmpc" op weight
expect 2 "is not a number" -- "$hmpc" op weight stand_height heavy
wait "$up"
up_status=$?
if [ "$up_status" -eq 0 ] && grep -q "the robot did not fall" "$work/up.log"; then
  echo "ok: hmpc up finished cleanly and the robot did not fall through the commands"
else
  echo "FAIL: hmpc up exited $up_status:"; tail -5 "$work/up.log"; failures=$((failures + 1))
fi
# A user's own behavior library over LCM: hmpc up hands --behaviors and --cost to the planner, which plans with
# it (its status names the library's hash), and refuses a cost the library lacks before anything starts.
# (A copy with another default standing height: its hash is not the built-in library's.)
sed 's/stand_height: {value: 1.25,/stand_height: {value: 1.24,/' "$(dirname "$0")/../../behaviors/stand.yaml" > "$work/stand.yaml"
"$hmpc" compile "$work/stand.yaml" -o "$work/stand.so" > /dev/null
expect 2 "up: --cost: library 'stand' has no cost 'walk' \(valid: stand\)" -- "$hmpc" up --behaviors "$work/stand.so" --cost walk
expect 1 "cannot load behavior library" -- "$hmpc" up --behaviors "$work/missing.so"
hash=$("$hmpc" check --no-compile "$work/stand.yaml" | grep -oE "hash [0-9a-f]{16}" | head -1)
own_status=0
"$hmpc" up --lockstep --seconds 3 --behaviors "$work/stand.so" --cost stand > "$work/own.log" 2>&1 || own_status=$?
if [ "$own_status" -eq 0 ] && grep -q "hmpc plan: behaviors stand ($hash)" "$work/own.log"; then
  echo "ok: hmpc up --behaviors LIB.so --cost stand planned with the library ($hash) and finished cleanly"
else
  echo "FAIL: hmpc up --behaviors exited $own_status, or planned without the library ($hash):"
  grep -E "hmpc plan: behaviors|hmpc up:" "$work/own.log"; failures=$((failures + 1))
fi
echo "$failures failures"
exit $((failures > 0))
