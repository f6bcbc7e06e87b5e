#!/usr/bin/env bash
# The main job: install dependencies, build (release preset), and run the demo —
# the Pendubot design table (paper Table 1) and a CRA-vs-CDM comparison across orders.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_deps.sh
cmake --preset release >/dev/null
cmake --build --preset release --target ctrlsweep
./build/release/ctrlsweep design pendubot
echo
./build/release/ctrlsweep compare cra-cdm --min-order 3 --max-order 10
