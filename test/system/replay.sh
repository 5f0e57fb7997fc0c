#!/usr/bin/env bash
# Logging and replay (inside a network namespace, via scripts/netns-run.sh): hmpc up --log records every channel
# in lcm-logger's format; hmpc replay re-plans from the logged states and finds the policies the planner logged.
# Usage: replay.sh HMPC
set -uo pipefail
hmpc=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
failures=0
"$hmpc" up --seconds 3 --lockstep --log "$work/run.lcmlog" > "$work/up.log" 2>&1 || { echo "FAIL: hmpc up"; cat "$work/up.log"; exit 1; }
grep -E "recorded [0-9]+ messages|CPU time" "$work/up.log"
out=$("$hmpc" spy --log "$work/run.lcmlog" --json)
for channel in HMPC_STATE HMPC_CONTROL HMPC_POLICY HMPC_STATUS HMPC_HEARTBEAT; do
  if grep -q "\"channel\":\"$channel\",\"type\":\"hmpc.lcmt_" <<<"$out"; then echo "ok: the log has $channel"; else echo "FAIL: no $channel in the log"; failures=$((failures + 1)); fi
done
grep -q '"undecodable":[1-9]' <<<"$out" && { echo "FAIL: undecodable messages in the log"; failures=$((failures + 1)); }
replay=$("$hmpc" replay "$work/run.lcmlog" --json)
echo "$replay"
policies=$(grep -o '"policies":[0-9]*' <<<"$replay" | cut -d: -f2)
if [ "${policies:-0}" -ge 50 ] && grep -q '"differing":0' <<<"$replay"; then
  echo "ok: $policies logged policies re-planned, none differs"
else
  echo "FAIL: replay"; failures=$((failures + 1))
fi
# A scenario with planner settings of its own, and a planner flag on top (2 sweeps for the shuffle's 5): the
# planner's status messages record the scenario and its settings, so replay plans as the run did without being
# told; a flag given to replay overrides them, and then the policies differ.
"$hmpc" up --scenario shuffle --seconds 1 --lockstep --sweeps 2 --log "$work/shuffle.lcmlog" > "$work/up2.log" 2>&1 ||
  { echo "FAIL: hmpc up --scenario shuffle"; cat "$work/up2.log"; exit 1; }
same=$("$hmpc" replay "$work/shuffle.lcmlog" --json)
other=$("$hmpc" replay "$work/shuffle.lcmlog" --scenario shuffle --sweeps 5 --json)
policies=$(grep -o '"policies":[0-9]*' <<<"$same" | cut -d: -f2)
if [ "${policies:-0}" -ge 10 ] && grep -q '"differing":0' <<<"$same" && grep -q '"settings_from_log":true,"scenario":"shuffle","scenario_from_log":true' <<<"$same" &&
   grep -q '"differing":[1-9]' <<<"$other"; then
  echo "ok: the shuffle's $policies policies re-planned with the logged settings: none differs; with --sweeps 5: $(grep -o '"differing":[0-9]*' <<<"$other")"
else
  echo "FAIL: replay of the shuffle: $same / $other"; failures=$((failures + 1))
fi
# The status records the planning contacts too: a run planned with the smooth ones replays with them unasked.
"$hmpc" up --seconds 1 --lockstep --planning-contacts smooth --log "$work/smooth.lcmlog" > "$work/up3.log" 2>&1 ||
  { echo "FAIL: hmpc up --planning-contacts smooth"; cat "$work/up3.log"; exit 1; }
smooth=$("$hmpc" replay "$work/smooth.lcmlog" --json)
policies=$(grep -o '"policies":[0-9]*' <<<"$smooth" | cut -d: -f2)
if [ "${policies:-0}" -ge 10 ] && grep -q '"differing":0' <<<"$smooth"; then
  echo "ok: the smooth-contact run's $policies policies re-planned with its contacts: none differs"
else
  echo "FAIL: replay of a smooth-contact run: $smooth"; failures=$((failures + 1))
fi
# The logged robot states as a video (no re-planning with --video-only): 30 frames a second of the log's time.
video=$("$hmpc" replay "$work/run.lcmlog" --video "$work/run.mp4" --video-size 320x180 --video-only --json)
frames=$(grep -o '"frames":[0-9]*' <<<"$video" | cut -d: -f2)
probed=$(ffprobe -v error -count_frames -select_streams v:0 -show_entries stream=nb_read_frames,width,height -of csv=p=0 "$work/run.mp4")
if [ "${frames:-0}" -ge 85 ] && [ "${frames:-0}" -le 100 ] && [ "$probed" = "320,180,$frames" ] &&
   grep -q '"states_skipped":0' <<<"$video"; then
  echo "ok: the 3 s log's states as $frames frames of 320x180"
else
  echo "FAIL: replay --video: $video / ffprobe $probed"; failures=$((failures + 1))
fi
echo "$failures failures"
exit $((failures > 0))
