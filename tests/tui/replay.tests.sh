#!/usr/bin/env bash
# --replay end to end: a recorded dry run with a fault, replayed in tmux at 80x24: REPLAY in the
# status bar, the time bar, jumping to the fault shows it, a motion key is refused, stepping and
# a typed seek move the tick, quit; the command line's refusals (no terminal, --port, a broken
# or foreign recording) with their messages; nothing written to the current folder.
# Usage: replay.tests.sh BINARY SOURCE_ROOT
set -u
bin="$1"
root="$2"
work="$(mktemp -d)"
export XDG_STATE_HOME="$work/state"
source "$(dirname "${BASH_SOURCE[0]}")/tmux_lib.sh"
trap 'tmux_ kill-server 2>/dev/null; rm -rf "$work"' EXIT
mkdir "$work/cwd"
cd "$work/cwd"
files=(--robot "$root/robots/snake16.toml" --gaits "$root/gaits" --keymap "$root/keymaps/default.toml")

# A run that overheats a servo: a fault, its flight record, a mark.
"$bin" "${files[@]}" --headless --fast --script "$root/tests/data/sidewinding_script.toml" \
  --record "$work/run.csv" --sim-overheat 3 --sim-heat-scale 200 >"$work/rec.out" 2>&1
check "the recorded run faulted" grep -q "ended fault" "$work/rec.out"
check "the recording has its rows" test "$(wc -l <"$work/run.csv")" -gt 500

# The command line.
run() { "$bin" "$@" >"$work/out" 2>"$work/err" </dev/null; status=$?; err="$(cat "$work/err")"; }
run "${files[@]}" --replay "$work/run.csv"
check "no terminal: exit 2" test "$status" -eq 2
check "no terminal: says so" contains "$err" "the replay console needs a terminal"
run "${files[@]}" --replay "$work/run.csv" --port /dev/ttyUSB9
check "--replay with --port: a usage error" test "$status" -eq 2
check "--replay with --port: names it" contains "$err" "it takes no --port"
run "${files[@]}" --replay "$work/run.csv" --headless
check "--replay with --headless: refused" contains "$err" "it takes no --headless"
head -3 "$work/run.csv" > "$work/bad.csv"
sed -i '3s/^[^,]*,[^,]*,[^,]*,/0.02,2,exploded,/' "$work/bad.csv"
run "${files[@]}" --replay "$work/bad.csv"
check "a bad field: exit 2" test "$status" -eq 2
check "a bad field: file:line:col" contains "$err" "$work/bad.csv:3:"
check "a bad field: what is wrong" contains "$err" "unknown state 'exploded'"
run "${files[@]}" --replay "$work/missing.csv"
check "a missing file: cannot open" contains "$err" "missing.csv: cannot open"
run --robot "$root/robots/snake32.toml" --gaits "$root/gaits" --replay "$work/run.csv"
check "another robot: exit 2" test "$status" -eq 2
check "another robot: both module counts" contains "$err" "has 16 modules, the robot"

# The console.
start 80 24 "${files[@]}" --replay "$work/run.csv"
check "80x24: REPLAY in the status bar" wait_for "REPLAY"
check "80x24: paused at the start" wait_for "PAUSE"
check "80x24: the time bar" wait_for "tick 0"
# (the log may quote the recorded run's "DRY RUN: 16 simulated servos"; the header may not)
check "80x24: the header never says DRY RUN" eval '! screen | head -1 | grep -qF "DRY RUN"'
for _ in 1 2 3 4 5 6; do keys e; done
check "80x24: the last event is the fault" wait_word "FAULT"
keys a
check "80x24: arming is refused" wait_for "nothing is sent to servos"
keys /
check "80x24: seek asks for a time" wait_for "go to"
keys 0 . 5 Enter
check "80x24: the seek lands on tick 50" wait_for "tick 50 "
keys .
check "80x24: a step forward" wait_for "tick 51 "
keys z
check "80x24: plays" wait_for "PLAY"
keys Space
check "80x24: the stop key pauses" wait_for "PAUSE"
keys q
check "80x24: quit ends the replay" exited
check "80x24: exit status 0" test "$(cat "$work/status" 2>/dev/null)" = 0
check "nothing was written to the current folder" test -z "$(ls -A "$work/cwd")"

echo "replay: $passed passed, $failed failed"
[ "$failed" -eq 0 ]
