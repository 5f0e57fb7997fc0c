#!/usr/bin/env bash
# Videos, headless: hmpc run --video renders a lockstep run at 30 frames a second of sim time through an
# offscreen OpenGL context and ffmpeg; ffprobe reads the file back; mistakes are refused before the run.
# Usage: video.sh HMPC
set -uo pipefail
hmpc=$1
source "$(dirname "$0")/../fixtures/expect.sh"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

out=$("$hmpc" run stand --seconds 2 --video "$work/stand.mp4" --video-size 320x240 --json 2>"$work/run.err")
status=$?
grep -E "^video:" "$work/run.err"
if [ $status -eq 0 ] && grep -q '"video":{"file":"'"$work"'/stand.mp4","written":true,"frames":60,"width":320,"height":240,"camera":"track"' <<<"$out"; then
  echo "ok: the run reports its video"
else
  echo "FAIL: hmpc run --video (status $status): $out"; cat "$work/run.err"; failures=$((failures + 1))
fi
probe=$(ffprobe -v error -count_frames -select_streams v:0 -show_entries stream=nb_read_frames,width,height,r_frame_rate \
        -of csv=p=0 "$work/stand.mp4")
if [ "$probe" = "320,240,30/1,60" ]; then
  echo "ok: ffprobe reads 60 frames of 320x240 at 30/s"
else
  echo "FAIL: ffprobe: '$probe', wanted 320,240,30/1,60"; failures=$((failures + 1))
fi
# Each frame differs from the next (the robot sways, the clock in the corner runs); the first and the last
# differ in the robot's pixels too, which the renderer's own test pins without the overlay.
distinct=$(ffmpeg -loglevel error -i "$work/stand.mp4" -f framemd5 - | grep -v '^#' | awk -F, '{print $NF}' | sort -u | wc -l)
if [ "$distinct" -eq 60 ]; then echo "ok: 60 distinct frames"; else echo "FAIL: $distinct distinct frames of 60"; failures=$((failures + 1)); fi

# A named camera of the model, and the refusals: each before the run, exit status 2, with the valid choices.
expect 0 "video: .*side.mp4, 15 frames of 160x120 .* camera side" -- "$hmpc" run stand --seconds 0.5 --video "$work/side.mp4" --video-size 160x120 --video-camera side
expect 2 "no camera 'overhead' \(valid: track, back, side, egocentric\)" -- "$hmpc" run stand --video "$work/x.mp4" --video-camera overhead
expect 2 "needs one of the extensions .mp4, .mkv, .mov" -- "$hmpc" run stand --video "$work/x.gif"
expect 2 "expects WIDTHxHEIGHT" -- "$hmpc" run stand --video "$work/x.mp4" --video-size 641x480
# Without ffmpeg the run does not start: it says what is missing (exit status 1).
mkdir -p "$work/bin"
expect 1 "^hmpc run: error: --video: no ffmpeg on the PATH; videos need Debian.s ffmpeg package$" -- env PATH="$work/bin" "$hmpc" run stand --seconds 0.2 --video "$work/none.mp4"
[ -e "$work/none.mp4" ] && { echo "FAIL: a video file without ffmpeg"; failures=$((failures + 1)); }

[ "$failures" -eq 0 ] && echo "all video checks passed"
exit $((failures > 0))
