#!/usr/bin/env bash
# The monitor, end to end (inside a network namespace, via scripts/netns-run.sh): a log file read field for
# field, LCM's self-test hidden, undecodable messages counted, a corrupt or cut log refused, echo of a missing
# channel answered with the channels seen, silence explained, a live system's channels, and --count/--timeout
# exit statuses. Usage: spy.sh HMPC INJECT
set -uo pipefail
hmpc=$1
inject=$2
work=$(mktemp -d)
trap 'kill $(jobs -p) 2>/dev/null; rm -rf "$work"' EXIT
source "$(dirname "$0")/../fixtures/expect.sh"
"$inject" write-log "$work/test.lcmlog"
expect 0 '"channel":"HMPC_STATE","type":"hmpc.lcmt_robot_state","count":3' -- "$hmpc" spy --log "$work/test.lcmlog" --json
expect 0 '"channel":"HMPC_CONTROL","type":"\?","count":1,.*"undecodable":1' -- "$hmpc" spy --log "$work/test.lcmlog" --json
if "$hmpc" spy --log "$work/test.lcmlog" --json | grep -q LCM_SELF_TEST; then
  echo "FAIL: LCM_SELF_TEST shown"; failures=$((failures + 1))
else
  echo "ok: LCM's self-test is hidden"
fi
expect 0 '"fields":\{"utime":0,"sequence":3,"time":0.003,"nq":2,"nv":1,"na":0,"qpos":\[0.5,3.5\]' -- \
  "$hmpc" spy echo HMPC_STATE --log "$work/test.lcmlog" --json
expect 0 'HMPC_CONTROL: undecodable \(5 bytes\)' -- "$hmpc" spy echo HMPC_CONTROL --log "$work/test.lcmlog"
expect 1 "5 of 100 messages in the log" -- "$hmpc" spy --log "$work/test.lcmlog" --count 100
expect 1 "cannot read the log" -- "$hmpc" spy --log "$work/missing.lcmlog"
expect 2 "spy: echo needs a CHANNEL" -- "$hmpc" spy echo
# A log that is not read whole is an error naming how much of it was events (garbage after the events, a last
# event cut short, a file that is no log at all), never an empty table with exit 0.
cp "$work/test.lcmlog" "$work/garbage.lcmlog"
printf 'not an event, just bytes' >> "$work/garbage.lcmlog"
expect 1 "the log '.*garbage.lcmlog' is not an lcm-logger log read whole: [0-9]+ of its [0-9]+ bytes are 5 events" -- \
  "$hmpc" spy --log "$work/garbage.lcmlog"
head -c $(($(stat -c %s "$work/test.lcmlog") - 3)) "$work/test.lcmlog" > "$work/cut.lcmlog"
expect 1 "is not an lcm-logger log read whole: [0-9]+ of its [0-9]+ bytes are 5 events" -- "$hmpc" spy --log "$work/cut.lcmlog"
printf 'hello\n' > "$work/text.lcmlog"
expect 1 "0 of its 6 bytes are 0 events" -- "$hmpc" spy echo HMPC_STATE --log "$work/text.lcmlog"
# echo of a channel the log does not have: the channels it has, and the closest.
expect 1 "no message on 'HMPC_STAT'; channels seen: .*HMPC_STATE.* \(did you mean 'HMPC_STATE'\?\)" -- \
  "$hmpc" spy echo HMPC_STAT --log "$work/test.lcmlog"
# Live, with nothing on the bus: after 3 s one line says what it listens on and why it may hear nothing.
expect 0 "nothing received on udpm://239.255.76.67:7667\?ttl=0[^ ]* in 3 s: is the system running on this URL" -- \
  "$hmpc" spy --timeout 3.5
# Without a multicast route LCM cannot start: the error says what to do.
expect 1 "LCM cannot start on udpm://239.255.76.67:7667\?ttl=0.*scripts/netns-run.sh" -- unshare --net "$hmpc" spy --timeout 1

# A live system, and its log recorded by Debian's lcm-logger, decoded whole.
"$hmpc" up --seconds 4 --lockstep > "$work/up.log" 2>&1 &
lcm-logger --quiet "$work/live.lcmlog" > /dev/null 2>&1 &
logger=$!
# Until the planner's first policy is on the bus (its warm-up; the robot waits in its harness meanwhile).
"$hmpc" spy echo HMPC_POLICY --count 1 --timeout 30 > /dev/null || echo "no policy within 30 s"
expect 0 "HMPC_STATE +hmpc.lcmt_robot_state" -- "$hmpc" spy --count 200 --timeout 20
# In lockstep a policy comes once per planned iteration: with stand's 30 ms, about 62 messages apart (30 states,
# 30 controls, a policy and a status). 400 messages hold several.
expect 0 '"channel":"HMPC_POLICY","type":"hmpc.lcmt_policy"' -- "$hmpc" spy --count 400 --timeout 20 --json
expect 1 "of 100000000 messages before the timeout" -- "$hmpc" spy --count 100000000 --timeout 0.5
wait %1
kill -INT "$logger"; wait "$logger" 2>/dev/null
out=$("$hmpc" spy --log "$work/live.lcmlog" --json)
if grep -q '"undecodable":[1-9]' <<<"$out" || ! grep -q '"HMPC_POLICY"' <<<"$out"; then
  echo "FAIL: the recorded log does not decode whole: $out"; failures=$((failures + 1))
else
  echo "ok: lcm-logger's log of the live system decodes whole ($(grep -o '"messages":[0-9]*' <<<"$out"))"
fi
# hmpc up says how to attach: in this namespace (loopback alone), from inside it with nsenter.
if grep -qE "^hmpc up:   nsenter --target [0-9]+ --net .*hmpc spy" "$work/up.log"; then
  echo "ok: hmpc up says how to watch it: $(grep -E '^hmpc up:   nsenter' "$work/up.log")"
else
  echo "FAIL: hmpc up did not say how to attach:"; head -5 "$work/up.log"; failures=$((failures + 1))
fi
# The in-process system on a udpm URL: its threads talk on the bus, so a spy hears them, and it says so.
"$hmpc" up --in-process --url 'udpm://239.255.76.67:7667?ttl=0' --seconds 3 --lockstep > "$work/in_process.log" 2>&1 &
in_process=$!
expect 0 "HMPC_POLICY" -- "$hmpc" spy echo HMPC_POLICY --count 1 --timeout 30
wait "$in_process" || { echo "FAIL: hmpc up --in-process --url exited $?"; failures=$((failures + 1)); }
grep -qE "^hmpc up: on udpm://239.255.76.67:7667\?ttl=0" "$work/in_process.log" ||
  { echo "FAIL: hmpc up --in-process --url did not say where it runs"; failures=$((failures + 1)); }
echo "$failures failures"
exit $((failures > 0))
