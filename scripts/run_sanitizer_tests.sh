#!/usr/bin/env bash
# The whole GoogleTest suite built with AddressSanitizer and UndefinedBehaviorSanitizer
# (float-cast-overflow included; every report is fatal), as CI runs it after the test
# command: the test command with the `sanitize` preset (no benchmarks). About 9 minutes
# on a 2-core machine (7 to build).
set -euo pipefail
exec "$(dirname "$0")/run_tests.sh" sanitize
