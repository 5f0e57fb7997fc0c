#!/usr/bin/env bash
# Installs every build and run dependency of hmpc from Debian bookworm's packages.
# Idempotent: packages already present are left alone. Works as root or through sudo.
set -euo pipefail

packages=(
  build-essential cmake
  libmujoco-dev libmujoco-samples
  libeigen3-dev libyaml-cpp-dev
  liblcm-dev liblcm-bin
  catch2
  iproute2 util-linux
  # Seeing the robot: MuJoCo's renderer in a headless OpenGL context (EGL with Mesa's software renderer, no X or
  # GPU needed) and ffmpeg to encode videos; videos and their test read frames back with ffprobe.
  libegl-dev libopengl-dev libegl-mesa0 libgl1-mesa-dri ffmpeg
  # scripts/plot.py draws its figures with Debian's matplotlib (/usr/bin/python3).
  python3-matplotlib
  # hmpc view's window (GLFW), and its test: a virtual X display and synthetic clicks.
  libglfw3-dev xvfb xdotool
  # The test that keeps spec/behavior.schema.json true to the loader validates with them.
  python3 python3-yaml python3-jsonschema
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

if [ "$(id -u)" -eq 0 ]; then
  sudo=()
elif command -v sudo >/dev/null 2>&1; then
  sudo=(sudo)
else
  echo "install-deps: need root or sudo to install: ${missing[*]}" >&2
  exit 1
fi

echo "install-deps: installing ${missing[*]}"
"${sudo[@]}" apt-get update -qq
DEBIAN_FRONTEND=noninteractive "${sudo[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
