#!/usr/bin/env bash
# Installs the dependencies, builds hmpc (Release) and runs every test through ctest.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh
./scripts/build.sh
ctest --test-dir build --output-on-failure -j 2 "$@"
