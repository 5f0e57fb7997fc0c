#!/usr/bin/env bash
# Installs the dependencies, builds hmpc (Release) and runs the main job: the MuJoCo humanoid standing under
# closed-loop MPC in simulation, with pushes, printed as it happens. Extra arguments go to `hmpc run stand`.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh
./scripts/build.sh
exec ./build/bin/hmpc run stand "$@"
