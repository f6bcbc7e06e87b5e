#!/usr/bin/env bash
# The test command: install dependencies, build everything with the CI preset (warnings
# are errors), and run the whole GoogleTest suite under ctest.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_deps.sh
cmake --preset ci
cmake --build --preset ci -j "$(nproc)"
ctest --preset ci -j "$(nproc)"
