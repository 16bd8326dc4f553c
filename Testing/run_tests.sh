#!/usr/bin/env bash
# The whole test suite: installs what is missing, configures and builds
# (Release, build/ at the repo root) and runs every test with ctest.
set -euo pipefail
cd "$(dirname "$0")/.."
.ci/install-deps
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release
cmake --build build
ctest --test-dir build --output-on-failure "$@"
