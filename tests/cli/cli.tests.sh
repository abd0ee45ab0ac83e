#!/usr/bin/env bash
# The command line is a contract: names, exit statuses, usage messages, and the recording format.
# Usage: cli.tests.sh BINARY SOURCE_DIR
set -u
bin="$1"
src="$2"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
# Run from an unrelated folder: shipped files must be found through the source tree.
cd "$work"

passed=0
failed=0
check() {  # check NAME CONDITION...
  local name="$1"; shift
  if "$@"; then passed=$((passed + 1)); else failed=$((failed + 1)); echo "FAILED: $name"; fi
}
run() {  # run ARGS...: sets status, out, err
  "$bin" "$@" >"$work/out" 2>"$work/err"
  status=$?
  out="$(cat "$work/out")"
  err="$(cat "$work/err")"
}
contains() { [[ "$1" == *"$2"* ]]; }

run --help
check "--help exits 0" test "$status" -eq 0
check "--help lists the contract's flags" contains "$out" "--describe-gait"

run --version
check "--version prints the version" contains "$out" "snake-console 0."

for bad in "--no-such-flag" "--rate 0" "--rate 5000" "--duration -1" "--rate fast" "--gait"; do
  # shellcheck disable=SC2086
  run $bad
  check "'$bad' exits 2" test "$status" -eq 2
  check "'$bad' prints usage" contains "$err" "Usage:"
done

run --fast
check "--fast without --headless is refused" test "$status" -eq 2

run --headless --gait no_such_gait --duration 0.1 --fast
check "an unknown gait exits 2" test "$status" -eq 2
check "an unknown gait lists the known ones" contains "$err" "sidewinding"

run --headless --gait sidewinding --set lateral.amplitude_deg=500 --duration 0.1 --fast
check "--set out of range exits 2" test "$status" -eq 2
check "--set out of range names the range" contains "$err" "outside [0, 60]"
run --headless --gait sidewinding --set lateral.amplitud_deg=5 --duration 0.1 --fast
check "--set of an unknown parameter exits 2" test "$status" -eq 2
run --headless --gait sidewinding --set lateral.amplitude_deg=abc --duration 0.1 --fast
check "--set of a non-number exits 2" test "$status" -eq 2

run --list-gaits
check "--list-gaits exits 0" test "$status" -eq 0
check "--list-gaits lists 11 gaits" test "$(echo "$out" | wc -l)" -eq 11

run --describe-gait slithering
check "--describe-gait exits 0" test "$status" -eq 0
check "--describe-gait shows ranges" contains "$out" "lateral.amplitude_deg"
check "--describe-gait runs the pre-flight check" contains "$out" "peak joint speed"

printf 'schema = 1\nname = "x"\n' > bad.toml
run --check "$src/gaits/sidewinding.toml" "$src/robots/snake16.toml" bad.toml
check "--check with a bad file exits 2" test "$status" -eq 2
check "--check reports the good files" contains "$out" "sidewinding.toml: ok (gait)"
check "--check locates the problem" contains "$err" "bad.toml:1:1: error: cannot tell"

run --robot bad.toml --list-gaits
check "a bad robot file exits 2" test "$status" -eq 2

# The recording: 10 s at 100 Hz is 1000 ticks, one row each, 4 + 6 x 16 columns.
run --headless --gait sidewinding --duration 10 --record out.csv --fast
check "headless run exits 0" test "$status" -eq 0
check "one row per tick plus the header" test "$(wc -l < out.csv)" -eq 1001
header="$(head -n 1 out.csv)"
expected="t_s,tick,state,gait"
for column in desired_deg goal_deg present_deg current_ma temperature_c error; do
  expected="$expected$(for n in $(seq 0 15); do printf ',%s_%s' "$column" "$n"; done)"
done
check "header names the columns" test "$header" = "$expected"
check "every row has 100 fields" test "$(awk -F, 'NF != 100' out.csv | wc -l)" -eq 0
check "the dry run says so" contains "$err" "DRY RUN: 16 simulated servos"

# A silent servo: its readings are empty (never zeros), and with one missing the run refuses to
# move at all.
run --headless --gait sidewinding --duration 0.5 --record silent.csv --fast --sim-silent 5
check "a missing servo stops the run before it moves" test "$status" -eq 1
check "the missing servo is named" contains "$err" "servo id 5 (module 4) did not answer"

# Replies lost at random: the run goes on; lost readings are empty fields.
run --headless --gait sidewinding --duration 1 --record lossy.csv --fast --sim-drop 0.2 --seed 3
check "a lossy bus still runs" test "$status" -eq 0
check "lost readings are empty, not zero" test "$(cut -d, -f37-52 lossy.csv | grep -c ',,\|^,')" -gt 0
check "the last tick is 999 at 9.99 s" contains "$(tail -n 1 out.csv)" "9.990000,999,running,sidewinding"

# --fast changes the pace, never the result.
run --headless --gait rolling --duration 0.3 --record real.csv
run --headless --gait rolling --duration 0.3 --record fast.csv --fast
check "a real-time run and a --fast run record the same ticks" cmp -s real.csv fast.csv

# On its side, the lateral wave drives the even modules: linear progression then moves module 1.
run --headless --gait linear_progression --duration 0.5 --record up.csv --fast
run --headless --gait linear_progression --duration 0.5 --record side.csv --fast --on-side
check "upright linear progression keeps module 1 still" \
  test "$(cut -d, -f6 up.csv | tail -n +2 | sort -u | wc -l)" -eq 1
check "on its side linear progression moves module 1" \
  test "$(cut -d, -f6 side.csv | tail -n +2 | sort -u | wc -l)" -gt 10

# --set changes what is sent.
run --headless --gait sidewinding --duration 0.5 --record base.csv --fast
run --headless --gait sidewinding --duration 0.5 --record set.csv --fast --set lateral.amplitude_deg=10
check "--set changes the recorded angles" test "$(cmp -s set.csv base.csv; echo $?)" -ne 0
check "--set keeps the tick count" test "$(wc -l < set.csv)" -eq "$(wc -l < base.csv)"

run --headless --gait sidewinding --duration 0.1 --record /no/such/dir/x.csv --fast
check "an unwritable recording exits 1" test "$status" -eq 1

echo "cli: $passed passed, $failed failed"
test "$failed" -eq 0
