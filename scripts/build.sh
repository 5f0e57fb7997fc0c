#!/usr/bin/env bash
# Configures and builds hmpc in Release into build/ (the program lands in build/bin/hmpc).
set -euo pipefail
cd "$(dirname "$0")/.."
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j "$(nproc)"
