#!/usr/bin/env bash
# The README's numbers that a command reproduces, reproduced: each check names the
# README's words (they must still be there, with line breaks read as spaces), runs the
# command and matches its output (an extended regular expression). A number that drifts
# in the program or in the text fails here, naming both. The suite runs this script
# (ctest label `docs`), so CI does.
#   usage: scripts/check_docs.sh [CTRLSWEEP]   (default: build/release/ctrlsweep)
set -uo pipefail
cd "$(dirname "$0")/.."
ctrlsweep="${1:-./build/release/ctrlsweep}"
[[ -x "$ctrlsweep" ]] || { echo "check_docs: no ctrlsweep at $ctrlsweep (build it first)" >&2; exit 2; }
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
readme="$(tr -s ' \n' '  ' < README.md)"
failures=0 checks=0

# check WORDS PATTERN COMMAND...: the README says WORDS, and COMMAND's output (stdout and
# stderr, then a last line "exit=STATUS") matches PATTERN.
check() {
  local words="$1" pattern="$2"
  shift 2
  checks=$((checks + 1))
  if [[ "$readme" != *"$words"* ]]; then
    echo "FAIL: README.md no longer says: $words"
    failures=$((failures + 1))
    return
  fi
  local out
  out="$("$@" 2>&1; echo "exit=$?")"
  if grep -qE -- "$pattern" <<<"$(tr '\n' ' ' <<<"$out")"; then
    echo "ok: $words"
  else
    echo "FAIL: README.md says \"$words\", but \`${*#"$ctrlsweep" }\` printed:"
    sed 's/^/    /' <<<"$out" | tail -n 8
    failures=$((failures + 1))
  fi
}

# Disturbance cancellation: the --check-l fits against the predicted roots.
add=("$ctrlsweep" design didf --scenario didf_ex1 --injection add --check-l 1.02)
check "with \`--injection add\` (the loop crosses at l = 1)" \
      "real shifter l = 1 at 100 rad/s" "${add[@]}"
check "at l = 1.02, 6.066 1/s at 97.82 rad/s" \
      "l = 1.02: simulated 6\.066 1/s at 97\.82[0-9]* rad/s \(fit reliable" "${add[@]}"
check "against the root's 6.06 ± 97.77j" "real-shifter root 6\.06 [-+] 97\.77" "${add[@]}"
subtract=("$ctrlsweep" design didf --scenario didf_ex1 --check-l 1.02)
check "whose rightmost root lies at −54 1/s" "real-shifter root -54\.[0-9]+ \+ 0j" "${subtract[@]}"
check "periodic ripple seen at its alias (116.8 rad/s), and the fit says \"unreliable\"" \
      "at 116\.8[0-9]* rad/s \(fit unreliable" "${subtract[@]}"
check "on didf_ex2 it predicts instability from l = 0.894 where the real loop stays stable up to l = 2.007" \
      "ideal j l = 0\.89(3[5-9]|4)[0-9]* at [0-9.]+ rad/s; real shifter l = 2\.00(6[5-9]|7)" \
      "$ctrlsweep" design didf --scenario didf_ex2
check "nominal loop unstable (poles 2.466 ± 11.21j): \`simulate\` reports \`unstable_nominal\` with the poles and exits 2" \
      "unstable_nominal: .*poles 2\.466-11\.21j 2\.466\+11\.21j.*exit=2" "$ctrlsweep" simulate didf_ex2 --set kc=50

# How responses are computed: the adaptive grid on the Butterworth-6 ratio scaling at k = 3.
check "the Butterworth-6 ratio k-scaling at k = 3 has poles from 0.32 to 752 rad/s: 111 samples" \
      "\"step_path\": \"modal\".*\"step_samples\": 111|\"step_samples\": 111.*\"step_path\": \"modal\"" \
      bash -c "\"$ctrlsweep\" analyze step --json --den \"\$(\"$ctrlsweep\" design scale --poly 1,3.8637,7.4641,9.1416,7.4641,3.8637,1 --k 3 --mode ratio --json | tr -d ' \n' | sed -E 's/.*\"scaled\":\{\"polynomial\":\[([^]]*)\].*/\1/')\" | tr -d '\n'"

# The demo (the specs scripts/run_demo.sh runs) and its results file's schema version.
specs="$(sed -n 's/^for spec in \(.*\) \\$/\1/p; s/^ *\([a-z0-9_ ]*\); do$/\1/p' scripts/run_demo.sh)"
for spec in $specs; do
  "$ctrlsweep" run "sweeps/specs/$spec.toml" --db "$work/demo.db" --quiet > /dev/null 2>&1
done
check "The demo runs nine sweeps from \`sweeps/specs/\` into \`out/demo.db\` (404 points" \
      "^9 404 " bash -c "echo $(wc -w <<<"$specs") \$(\"$ctrlsweep\" query --db \"$work/demo.db\" --format csv 'SELECT count(*) FROM v_points' | tail -n 1)"
check "Tables (schema version 7)" "user_version.*[^0-9]7[^0-9]" \
      bash -c "\"$ctrlsweep\" query --db \"$work/demo.db\" 'PRAGMA user_version' | tr '\n' ' '"

echo "check_docs: $((checks - failures)) of $checks README claims hold"
[[ $failures -eq 0 ]]
