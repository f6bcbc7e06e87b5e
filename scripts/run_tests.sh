#!/usr/bin/env bash
# The test command: install dependencies, build everything with the CI preset (warnings
# are errors), and run the whole GoogleTest suite under ctest. An optional argument names
# another configure/build/test preset (scripts/run_sanitizer_tests.sh passes "sanitize").
set -euo pipefail
cd "$(dirname "$0")/.."
preset="${1:-ci}"
bash scripts/install_deps.sh
cmake --preset "$preset"
cmake --build --preset "$preset" -j "$(nproc)"
ctest --preset "$preset" -j "$(nproc)"
