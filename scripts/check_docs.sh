#!/usr/bin/env bash
# The README's numbers that a command reproduces (and docs/spec-format.md's table of the
# shipped specs), reproduced: each check names the document's words (they must still be there, with line breaks read as spaces), runs the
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
# The text the checks read (README.md unless a check says otherwise), line breaks as spaces.
doc=README.md
text_of() { tr -s ' \n' '  ' < "$1"; }
readme="$(text_of README.md)"
failures=0 checks=0

# check WORDS PATTERN COMMAND...: the README says WORDS, and COMMAND's output (stdout and
# stderr, then a last line "exit=STATUS") matches PATTERN.
check() {
  local words="$1" pattern="$2"
  shift 2
  checks=$((checks + 1))
  if [[ "$readme" != *"$words"* ]]; then
    echo "FAIL: $doc no longer says: $words"
    failures=$((failures + 1))
    return
  fi
  local out
  out="$("$@" 2>&1; echo "exit=$?")"
  if grep -qE -- "$pattern" <<<"$(tr '\n' ' ' <<<"$out")"; then
    echo "ok: $words"
  else
    echo "FAIL: $doc says \"$words\", but \`${*#"$ctrlsweep" }\` printed:"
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

# The PLL's capture range on didf_ex1 (w_d from 40 to 200 rad/s, every 20) and its loss of
# lock on didf_ex2 with the Bodson gains.
pll_range() {
  local w out worst=-1000 best=0 off=0
  for w in 40 60 80 100 120 140 160 180 200; do
    out="$("$ctrlsweep" simulate didf_ex1 --set method=adaptive_pll --set w_d=$w --set horizon=3 --json)" || return 1
    read -r a f < <(awk -F': ' '/"attenuation_db"/ {a = $2} /"freq_error"/ {f = $2} END {gsub(",", "", a); gsub(",", "", f); print a, f}' <<<"$out")
    worst=$(awk -v x="$a" -v y="$worst" 'BEGIN {print (x < y ? y : x)}')
    best=$(awk -v x="$a" -v y="$best" 'BEGIN {print (x > y ? y : x)}')
    off=$(awk -v f="$f" -v w="$w" -v o="$off" 'BEGIN {r = (f < 0 ? -f : f) / w * 100; print (r > o ? r : o)}')
  done
  awk -v worst="$worst" -v best="$best" -v off="$off" 'BEGIN {printf "cancels by %.0f-%.0f dB, estimate within %.2f %%\n", -worst, -best, off}'
}
check "locks for every w_d from 40 to 200 rad/s, i.e. 0.4–2 w0 (over a 3 s horizon its final estimate within 0.3 % of w_d, and it cancels by 48–98 dB" \
      "cancels by 48-98 dB, estimate within 0\.([0-2][0-9]|30) %" pll_range
bodson=(--set method=adaptive_pll --set g1=5 --set g2=-23 --set a=1 --set b=55 --json)
check "it loses lock already at w_d = 2.6 and 3.4 rad/s (±8 % of π): its estimate runs off to 7.5 and 10.1 rad/s and nothing is cancelled, where at 2.9 rad/s it locks" \
      "2\.6: 7\.[45][0-9]* 0\.0[0-9]* 3\.4: 10\.1[0-9]* 0\.0[0-9]* 2\.9: 2\.8[0-9]* -[1-9][0-9]" \
      bash -c "for w in 2.6 3.4 2.9; do echo -n \"\$w: \"; \"$ctrlsweep\" simulate didf_ex2 --set w_d=\$w ${bodson[*]} | awk -F': ' '/\"w_hat_final\"/ {h = \$2} /\"attenuation_db\"/ {a = \$2} END {gsub(\",\", \"\", h); gsub(\",\", \"\", a); printf \"%s %s \", h, a}'; done"

# How responses are computed: the adaptive grid on the Butterworth-6 ratio scaling at k = 3.
check "the Butterworth-6 ratio k-scaling at k = 3 has poles from 0.32 to 752 rad/s: 111 samples" \
      "\"step_path\": \"modal\".*\"step_samples\": 111|\"step_samples\": 111.*\"step_path\": \"modal\"" \
      bash -c "\"$ctrlsweep\" analyze step --json --den \"\$(\"$ctrlsweep\" design scale --poly 1,3.8637,7.4641,9.1416,7.4641,3.8637,1 --k 3 --mode ratio --json | tr -d ' \n' | sed -E 's/.*\"scaled\":\{\"polynomial\":\[([^]]*)\].*/\1/')\" | tr -d '\n'"

# The table of shipped specs: each row's point count, as `run --check` counts it.
while IFS='|' read -r _ spec _ points _; do
  spec="$(tr -d ' `' <<<"$spec")" points="$(tr -d ' ,' <<<"$points")"
  check "| \`$spec\` |" ", $points points: OK.*exit=0" "$ctrlsweep" run "sweeps/specs/$spec" --check --no-estimate
done < <(grep -E '^\| `[a-z0-9_]+\.toml` \| .* \| [0-9,]+ \|$' README.md)

# docs/spec-format.md's table of every shipped spec: sweep name, scenario, methods, points.
doc=docs/spec-format.md readme="$(text_of docs/spec-format.md)"
while IFS='|' read -r _ spec name scenario methods points _; do
  spec="$(tr -d ' `' <<<"$spec")" name="$(tr -d ' `' <<<"$name")" scenario="$(tr -d ' ' <<<"$scenario")"
  methods="$(tr -d ' ' <<<"$methods")" points="$(tr -d ' ,' <<<"$points")"
  plural=s
  [[ "$methods" == 1 ]] && plural=
  check "| \`$spec\` | \`$name\` |" "sweep $name \($scenario\), $methods method$plural, $points points: OK.*exit=0" \
        "$ctrlsweep" run "sweeps/specs/$spec" --check --no-estimate
done < <(grep -E '^\| `[a-z0-9_]+\.toml` \| `[a-z0-9-]+` \|' docs/spec-format.md)
doc=README.md readme="$(text_of README.md)"

# The demo (the specs scripts/run_demo.sh runs) and its results file's schema version.
specs="$(sed -n 's/^for spec in \(.*\) \\$/\1/p; s/^ *\([a-z0-9_ ]*\); do$/\1/p' scripts/run_demo.sh)"
for spec in $specs; do
  "$ctrlsweep" run "sweeps/specs/$spec.toml" --db "$work/demo.db" --quiet > /dev/null 2>&1
done
check "The demo runs nine sweeps from \`sweeps/specs/\` into \`out/demo.db\` (404 points" \
      "^9 404 " bash -c "echo $(wc -w <<<"$specs") \$(\"$ctrlsweep\" query --db \"$work/demo.db\" --format csv 'SELECT count(*) FROM v_points' | tail -n 1)"
check "Tables (schema version 7)" "user_version.*[^0-9]7[^0-9]" \
      bash -c "\"$ctrlsweep\" query --db \"$work/demo.db\" 'PRAGMA user_version' | tr '\n' ' '"

echo "check_docs: $((checks - failures)) of $checks claims of README.md and docs/spec-format.md hold"
[[ $failures -eq 0 ]]
