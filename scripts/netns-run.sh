#!/usr/bin/env bash
# Runs a command in a new network namespace that holds only the loopback interface, with a multicast route on
# it, so that LCM's UDP multicast can never leave this machine (and works where the host has no such route).
# Needs root (or unprivileged user namespaces: it then also maps the user to root inside).
# Usage: scripts/netns-run.sh COMMAND [ARGS...]
set -euo pipefail
if [ $# -eq 0 ]; then
  echo "usage: scripts/netns-run.sh COMMAND [ARGS...]" >&2
  exit 2
fi
setup='ip link set lo up && ip link set lo multicast on && ip route add 224.0.0.0/4 dev lo && exec "$@"'
if [ "$(id -u)" -eq 0 ]; then
  exec unshare --net sh -c "$setup" sh "$@"
else
  exec unshare --user --map-root-user --net sh -c "$setup" sh "$@"
fi
