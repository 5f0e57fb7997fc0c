#!/usr/bin/env bash
# Regenerates the README's two pictures in behaviors/figures/: a still of the shuffle from its video, and the
# plot of its centre of mass against the support feet. A lockstep run, so the same commit gives the same
# pictures. Usage: scripts/readme-figures.sh [HMPC] (default build/bin/hmpc).
set -euo pipefail
cd "$(dirname "$0")/.."
hmpc=${1:-build/bin/hmpc}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir -p behaviors/figures
"$hmpc" run shuffle --seed 1 --seconds 4 --trace "$work/shuffle.csv" --video "$work/shuffle.mp4" --video-size 480x270 \
  > "$work/run.log"
tail -1 "$work/run.log"
# A moment of single support: the right foot in the air.
ffmpeg -loglevel error -y -ss 2.9 -i "$work/shuffle.mp4" -frames:v 1 behaviors/figures/shuffle.png
scripts/plot.py --out "$work" "$work/shuffle.csv" > /dev/null
cp "$work/shuffle-balance.png" behaviors/figures/shuffle-balance.png
ls -l behaviors/figures/
