#!/usr/bin/env bash
# Keyframe sequences from the command line: listed, described with their pre-flight, checked
# (path:line:col for a bad file, a keyframe that would tip), re-targeted with --set, played
# headless through every gate of the stair climb by a script, and fitted with --fit.
# Usage: sequence.tests.sh BINARY SOURCE_DIR
set -u
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"  # before any cd: check_lib.sh is beside
bin="$1"
src="$2"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
cd "$work"
export XDG_STATE_HOME="$work/state"
cp -r "$src/gaits" gaits
cp -r "$src/robots" robots

source "$here/check_lib.sh"

run --list-gaits
check "--list-gaits lists the shipped sequences" \
  bash -c 'grep -Eq "^stairs +here +\[sequence\] " <<<"$0"' "$out"
check "... all three" test "$(grep -c '\[sequence\]' "$work/out")" -eq 3

run --describe-gait stairs
check "--describe-gait of a sequence exits 0 when its pre-flight passes" test "$status" -eq 0
check "... lists its phases and gates" \
  contains "$out" "phase 1: approach                 gait linear_progression until you press next"
check "... and its parameter" contains "$out" "stair_height_mm     80.000  [      50,      110]"
check "... and the pre-flight's result" contains "$out" "result: ok"

run --check gaits/stairs.toml gaits/gap_crossing.toml gaits/head_camera_scan.toml
check "--check passes the shipped sequences" test "$status" -eq 0
check "... as sequences" test "$(grep -c 'ok (sequence)' "$work/out")" -eq 3

# A typo in an expression: located at its character.
sed 's|asin((stair_height_mm + 30) / 228)|asin((stair_heigth_mm + 30) / 228)|' gaits/stairs.toml \
  >"$work/typo.toml"
run --check "$work/typo.toml"
check "a bad expression fails --check" test "$status" -eq 2
line="$(grep -n 'stair_heigth_mm' "$work/typo.toml" | head -1 | cut -d: -f1)"
check "... with path:line:col and the unknown name" \
  contains "$err" "$work/typo.toml:$line:"
check "... naming it" contains "$err" "unknown parameter 'stair_heigth_mm'"

# A keyframe that stands on the last three modules with the rest of the body raised 60 degrees.
cat >"$work/tips.toml" <<'TOML'
kind = "sequence"
name = "tips"
description = "a pose that cannot stand"
[[phase]]
name = "rear up"
  [[phase.keyframe]]
  name = "straight"
  move_s = 1.0
  base = [0, 15]
  angles = [0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0]
  [[phase.keyframe]]
  name = "rear"
  move_s = 3.0
  base = [13, 15]
  angles = [0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 60, 0, 0, 0]
TOML
run --check "$work/tips.toml"
check "a keyframe whose centre of mass leaves its base fails --check" test "$status" -eq 2
check "... saying it would tip, where" contains "$err" \
  "$work/tips.toml:11:3: error: keyframe 'rear' of phase 'rear up': the centre of mass is"
check "... not the straight body lying on the ground" not_contains "$err" "keyframe 'straight'"

run --headless --fast --gait stairs --set stair_height_mm=200 --duration 1
check "--set outside a sequence parameter's range is refused" test "$status" -eq 2
check "... with its range" contains "$err" "200 is outside [50, 110]"
run --headless --fast --gait stairs --set stair_height=90 --duration 1
check "--set of a parameter the sequence lacks is refused" contains "$err" \
  "sequence 'stairs' has no parameter 'stair_height'"

# The stair climb, headless, through every gate (tests/data/stairs_script.toml).
script="$src/tests/data/stairs_script.toml"
run --check "$script"
check "the stair script passes --check" test "$status" -eq 0
run --headless --fast --script "$script" --gait stairs --set stair_height_mm=95
out="$out$err"  # the run's log
check "the scripted stair climb exits 0" test "$status" -eq 0
for phase in "1/8 approach" "2/8 wide base" "3/8 reach up" "4/8 onto the step" "5/8 push" \
  "6/8 pull up" "7/8 lift the tail" "8/8 coil onto the step"; do
  check "... plays phase $phase" contains "$out" "info: stairs: phase $phase"
done
check "... waits at each of its six gates" test "$(grep -c 'waiting for you at phase' <<<"$out")" -eq 6
check "... every sequence.next came at a gate" test "$(grep -c 'refused' <<<"$out")" -eq 0
check "... and it loops to the next step" test "$(grep -c 'info: stairs: phase 1/8 approach' <<<"$out")" -eq 2
check "... ends holding after sequence.abort" contains "$out" "stopping: sequence.abort"

# A script that uses a gate on a gait is caught before it runs.
cat >"$work/bad_script.toml" <<'TOML'
schema = 1
[[step]]
at_s = 0.0
action = "gait.select"
args = ["sidewinding"]
[[step]]
at_s = 1.0
action = "sequence.next"
TOML
run --check "$work/bad_script.toml"
check "--check refuses sequence.next on a gait" test "$status" -eq 2
check "... saying so at its line" contains "$err" \
  "bad_script.toml:8:10: error: sequence.next: gait 'sidewinding' (selected at line 5) is not a sequence"

# --fit: a gait file that loads, never over an existing one.
run --fit gaits/head_camera_scan.toml --out "$work/scan_fit.toml"
check "--fit exits 0" test "$status" -eq 0
check "... reports the error per module" contains "$out" "worst:"
check "... and the K used" contains "$out" "sine(s) per axis"
run --check "$work/scan_fit.toml"
check "... the fitted gait passes --check" test "$status" -eq 0
run --fit gaits/head_camera_scan.toml --out "$work/scan_fit.toml"
check "--fit never overwrites" test "$status" -eq 2
check "... and says so" contains "$err" "exists: not overwritten"
run --fit gaits/head_camera_scan.toml
check "--fit without --out is a usage error" test "$status" -eq 2
run --fit gaits/head_camera_scan.toml --out "$work/k2.toml" --harmonics 2
check "--harmonics sets K" contains "$out" "fitted with 2 sine(s) per axis"

check "nothing was written into the folder the runs started from but what was asked" \
  test -z "$(ls -A "$work" | grep -v -e '^gaits$' -e '^robots$' -e '^out$' -e '^err$' \
    -e 'typo.toml' -e 'tips.toml' -e 'bad_script.toml' -e 'scan_fit.toml' -e 'k2.toml')"

finish
