#!/usr/bin/env bash
# The whole GoogleTest suite built with AddressSanitizer and UndefinedBehaviorSanitizer
# (float-cast-overflow included; every report is fatal), as CI runs it after the test
# command. Benchmarks are not built. About 9 minutes on a 2-core machine (7 to build).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_deps.sh
cmake --preset sanitize
cmake --build --preset sanitize -j "$(nproc)"
ctest --preset sanitize -j "$(nproc)"
