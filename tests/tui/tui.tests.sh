#!/usr/bin/env bash
# End to end: the real binary in tmux at 80x24 and 200x50. Select sidewinding, arm, start, raise
# an amplitude, stop with the stop key, quit; assert on the captured screen and the recording.
# Then a resize storm, a tiny terminal and a terminal without colour; then the operator's day:
# overlays that let the stop and `c` through, the picker that only selects, the two-press
# guards, the servo cursor, the log view, typed marks, saving a tuned gait, ASCII on a vt100 (and
# teach-in's capture), and a held `w` with a keyboard's repeat delay.
# Usage: tui.tests.sh BINARY
set -u
bin="$1"
source_root="$(cd "$(dirname "$0")/../.." && pwd)"
work="$(mktemp -d)"
# Flight records of runs without --record go to the state folder: keep it in the temporary one.
export XDG_STATE_HOME="$work/state"
source "$(dirname "${BASH_SOURCE[0]}")/tmux_lib.sh"
trap 'tmux_ kill-server 2>/dev/null; rm -rf "$work"' EXIT
cd "$work"

drive() {  # drive W H: the operator's first session at that size
  local w="$1" h="$2"
  local rec="$work/run_${w}x${h}.csv"
  rm -f "$work/status"
  start "$w" "$h" --record "$rec"
  check "${w}x${h}: the console opens in dry run, disarmed" wait_for "DISARMED"
  check "${w}x${h}: it says DRY RUN" wait_for "DRY RUN"
  # Until the loop's first snapshot the screen shows an empty one (gait 0, corner_bend): a g then
  # opens the picker there. Seen failing 3 times in 8 runs on a loaded machine.
  check "${w}x${h}: sidewinding is selected" wait_for "sidewinding"
  tmux_ send-keys -t console g
  check "${w}x${h}: the gait picker opens" wait_for "rotate_in_place"
  # The picker starts on the selected gait (sidewinding): enter picks it.
  tmux_ send-keys -t console Enter
  tmux_ send-keys -t console a
  check "${w}x${h}: arming shows ARMED" wait_for "ARMED"
  tmux_ send-keys -t console s
  check "${w}x${h}: starting shows RUNNING" wait_for "RUNNING"
  check "${w}x${h}: the gait is sidewinding" wait_for "sidewinding"
  # The cursor to lateral.amplitude_deg (shortened to lat.amplitude_deg on narrow screens), then
  # up by five steps.
  local on_it=1
  for _ in $(seq 1 20); do
    if screen | grep -Eq "(▶|>) *lat(eral)?\.amplitude_deg"; then on_it=0; break; fi
    tmux_ send-keys -t console Down
    sleep 0.1
  done
  check "${w}x${h}: the cursor reaches lateral.amplitude_deg" test "$on_it" -eq 0
  for _ in 1 2 3 4 5; do tmux_ send-keys -t console +; done
  check "${w}x${h}: the raised amplitude ramps to 34" wait_for "34.0"
  tmux_ send-keys -t console Space
  check "${w}x${h}: the stop key shows STOP" wait_for "STOP"
  # The stop holds (torque on): quitting asks for a second press.
  tmux_ send-keys -t console q q
  check "${w}x${h}: quit ends the console" exited
  check "${w}x${h}: the console exits 0" test "$(cat "$work/status" 2>/dev/null)" = "0"
  check "${w}x${h}: the recording exists" test -s "$rec"
  check "${w}x${h}: the recording has the run" grep -q ",running,sidewinding," "$rec"
  check "${w}x${h}: the recording has the stop" grep -q ",stop," "$rec"
  check "${w}x${h}: the recording has the edit" grep -q "lateral.amplitude_deg 29 -> 30" "$rec"
  local ticks rows
  ticks=$(grep -o '[0-9]* ticks;' "$work/stderr" | grep -o '[0-9]*')
  rows=$(($(wc -l < "$rec") - 1))
  check "${w}x${h}: every tick is recorded" test "$rows" -eq "${ticks:-0}"
  # endwin() leaves the alternate screen: the console's screen is gone from the terminal.
  check "${w}x${h}: the terminal is restored" test "$(screen | grep -c 'DRY RUN')" -eq 0
}

drive 80 24
drive 200 50

# Resize storm while running: no crash, the loop keeps its rate.
rm -f "$work/status"
start 120 40 --record "$work/storm.csv"
wait_for "DISARMED" >/dev/null
tmux_ send-keys -t console a s
wait_for "RUNNING" >/dev/null
for i in $(seq 1 40); do
  tmux_ resize-window -t console -x $((60 + (i * 37) % 140)) -y $((15 + (i * 13) % 40)) 2>/dev/null
  sleep 0.02
done
tmux_ resize-window -t console -x 100 -y 30
check "resize storm: still running" wait_for "RUNNING"
tmux_ send-keys -t console Space q q
check "resize storm: exits cleanly" exited
check "resize storm: status 0" test "$(cat "$work/status" 2>/dev/null)" = "0"
# Redrawing must not hold up the control thread, but a loaded 2-core machine may delay the odd
# tick whatever the console does: at most 1 tick in 10 late (a stalled loop is far more).
storm_rows=$(($(wc -l < "$work/storm.csv") - 1))
overruns=$(tail -n 1 "$work/storm.csv" | cut -d, -f10)
check "resize storm: the run was recorded" test "$storm_rows" -ge 50
check "resize storm: few control overruns (${overruns:-?} of $storm_rows ticks)" \
  test "$(( ${overruns:-$storm_rows} * 10 ))" -le "$storm_rows"

# Signals while running: the stop frame, every tick recorded, the terminal restored.
for sig in INT TERM HUP; do
  rm -f "$work/status"
  start 100 30 --record "$work/sig_$sig.csv"
  wait_for "DISARMED" >/dev/null
  tmux_ send-keys -t console a s
  wait_for "RUNNING" >/dev/null
  # The console is the pane's shell's child: signal that process only.
  pane=$(tmux_ display-message -p -t console '#{pane_pid}')
  pkill -"$sig" -P "$pane" -x snake-console
  check "SIG$sig: the console exits 0" exited
  check "SIG$sig: status 0" test "$(cat "$work/status" 2>/dev/null)" = "0"
  ticks=$(grep -o '[0-9]* ticks;' "$work/stderr" | grep -o '[0-9]*')
  check "SIG$sig: every tick is recorded" test "$(($(wc -l < "$work/sig_$sig.csv") - 1))" -eq "${ticks:-0}"
  check "SIG$sig: the last tick is the stop" contains "$(tail -n 1 "$work/sig_$sig.csv")" ",stop,"
  check "SIG$sig: the terminal is restored" test "$(screen | grep -c 'DRY RUN')" -eq 0
done

# A tiny terminal gets a clear message, not garbage; growing it brings the console back.
rm -f "$work/status"
start 50 12
check "tiny terminal: says so" wait_for "too small"
tmux_ resize-window -t console -x 100 -y 30
check "tiny terminal: grown back, the console draws" wait_for "DISARMED"
tmux_ send-keys -t console q
exited

# Without colour (NO_COLOR, vt100): the state is still unmistakable.
rm -f "$work/status"
tmux_ kill-server 2>/dev/null
socket="snake-tui-test-$$-nocolour"
tmux_ -f /dev/null new-session -d -s console -x 80 -y 24 \
  "NO_COLOR=1 TERM=vt100 $bin 2>$work/stderr; echo \$? > $work/status; sleep 30"
check "no colour: opens" wait_for "DISARMED"
tmux_ send-keys -t console a
check "no colour: arms" wait_word "ARMED"
tmux_ send-keys -t console q q
check "no colour: exits" exited

# --- The dry run's body on the ground (issue 12) ---------------------------------------------
# Sidewinding from the console: the status bar gives the speed and heading, W swaps the shape for
# the world view (its scale, the body moving left: y grows), W again brings the shape back.
rm -f "$work/status"
start 120 40 --record "$work/world.csv"
wait_for "DISARMED" >/dev/null
wait_for "sidewinding" >/dev/null
keys a
wait_word "ARMED" >/dev/null
keys s
check "world: sidewinding runs" wait_word "RUNNING"
check "world: the status bar gives the heading" wait_for "hdg "
check "world: and the speed" wait_for "cm/s"
keys W
check "world: W shows the world view with its grid's scale" wait_for "grid "
check "world: it says where the body is" on_screen " x "
sleep 4
y_now() { screen | grep -o ' y -\?[0-9.]* m' | head -1 | tr -dc '0-9.-'; }
y1="$(y_now)"
sleep 3
y2="$(y_now)"
check "world: sidewinding carries the body to its left (y $y1 -> $y2)" \
  python3 -c "import sys; sys.exit(0 if float('$y2') > float('$y1') + 0.05 else 1)"
keys W
check "world: W again shows the shape" wait_for "shape"
keys Space q q
check "world: quits" exited
check "world: the recording has the body's place" grep -q "heading_deg" "$work/world.csv"

# --- The operator's day (issue 9) -------------------------------------------------------------
# Which parts these need beyond the key handling: [view] the log view, notices and the prompt
# drawn; [control] servo.reboot that clears a latched hardware error, the longer first lease.

# Help lets `c` through; the picker only selects; disarm while running and quit while armed ask;
# a typed mark reaches the log and the recording; the log view scrolls back to the start.
rm -f "$work/status"
start 100 30 --record "$work/day.csv"
wait_for "DISARMED" >/dev/null
keys a
wait_word "ARMED" >/dev/null
keys Space
check "day: the stop is latched" wait_for "stop yes"
keys '?'
check "day: help opens" wait_for "? closes"
keys c
check "day: help then c clears the stop (help does not swallow c)" wait_for "stop no"
check "day: and the help is closed" not_on_screen "? closes"
keys g
check "day: the picker opens" wait_for "rotate_in_place"
# The picker starts on sidewinding; one down is slithering; `s` picks it and starts nothing.
keys Down s
check "day: s in the picker selects the gait" wait_for "gait: slithering"
sleep 1
check "day: s in the picker does not start it" word_on_screen "ARMED"
check "day: the picker is closed" not_on_screen "rotate_in_place"
keys s
check "day: s on the main screen starts" wait_word "RUNNING"
keys A
sleep 0.3
check "day: A while running asks [view]" on_screen "press A again within 1 s to disarm"
sleep 1.2
check "day: one A and 1.5 s later, still running" word_on_screen "RUNNING"
check "day: the question is gone after 1 s [view]" not_on_screen "press A again"
keys A A
check "day: a second A within 1 s disarms" wait_for "DISARMED"
keys m
sleep 0.3
check "day: m opens the mark prompt, naming the stop key [view]" on_screen "mark (space = STOP):"
# Space is the stop, so the mark has no space.
keys -l "slip-here"
keys Enter
check "day: the typed mark is in the log" wait_for "slip-here"
# Enough lines that the first ones are off the full-screen log, then back to them.
for _ in $(seq 1 30); do keys M; done
sleep 0.5
keys L
sleep 0.3
check "day: L shows the full-screen log, newest lines [view]" \
  test "$(screen | grep -cE 'mark +mark')" -ge 15
check "day: the start-up lines are above the page" not_on_screen "found 16 of 16 servos"
keys PPage PPage PPage
check "day: page up scrolls back to the start-up lines [view]" wait_for "found 16 of 16 servos"
keys Escape
sleep 0.2  # esc then a key at once reads as alt+key, which no keymap names
keys a
wait_word "ARMED" >/dev/null
keys q
sleep 0.3
check "day: quit while armed asks [view]" on_screen "press q again within 1 s to quit"
check "day: one q does not quit" test ! -s "$work/status"
keys q
check "day: a second q quits" exited
check "day: the mark is in the recording" grep -q "slip-here" "$work/day.csv"

# The servo cursor: the overheated servo (id 3, module 2) is rebooted with `b`, then `c` clears.
rm -f "$work/status"
start 100 30 --sim-overheat 3
wait_for "DISARMED" >/dev/null
keys a s
check "overheat: the hot servo faults" wait_word "FAULT" 20
keys ] ]
sleep 0.3
check "overheat: the servo cursor is on its row [view]" bash -c "tmux -L $socket capture-pane -p -t console | grep -Eq '^(▶|>) +2 +3 '"
# The firmware keeps the error until the servo has cooled (the simulated one takes ~10 s): reboot
# and clear until it takes, as the banner tells the operator.
cleared=1
for _ in $(seq 1 16); do
  keys b
  sleep 0.6
  keys c
  sleep 0.9
  if on_screen "stop no"; then cleared=0; break; fi
done
check "overheat: b on its row, then c, clears the fault once it has cooled" \
  test "$cleared" -eq 0
keys Space q q
exited

# gait.save: tune, save into a copy of the gait folder, refuse to overwrite on one press; the
# saved gait replays with the tuned value.
rm -rf "$work/gaits" "$work/status"
cp -r "$source_root/gaits" "$work/gaits"
start 100 30 --gaits "$work/gaits"
wait_for "DISARMED" >/dev/null
keys a s
wait_word "RUNNING" >/dev/null
on_it=1
for _ in $(seq 1 20); do
  if screen | grep -Eq "(▶|>) *lat(eral)?\.amplitude_deg"; then on_it=0; break; fi
  keys Down
  sleep 0.1
done
keys + + +
check "save: the amplitude is tuned to 32" wait_for "32.0"
keys S
check "save: S saves and says so in the log" wait_for "saved tuned gait to"
check "save: the tuned file is in the gait folder" test -s "$work/gaits/sidewinding-tuned.toml"
saved_at=$(stat -c %Y.%s "$work/gaits/sidewinding-tuned.toml" 2>/dev/null; md5sum < "$work/gaits/sidewinding-tuned.toml" 2>/dev/null)
sleep 1.2
keys S
sleep 0.3
check "save: a second S asks before overwriting [view]" on_screen "exists: press S again"
sleep 1
check "save: one S does not overwrite" test "$(stat -c %Y.%s "$work/gaits/sidewinding-tuned.toml" 2>/dev/null; md5sum < "$work/gaits/sidewinding-tuned.toml" 2>/dev/null)" = "$saved_at"
keys Space q q
exited
check "save: the saved gait passes --check" "$bin" --check "$work/gaits/sidewinding-tuned.toml"
# Without --gaits the console saves into the user's own gaits folder (made at the first save),
# never into the shipped files, and the next run finds the saved gait there (issue 15). The
# folder this script runs in has a ./gaits of its own (above): the check runs from elsewhere.
rm -rf "$work/config" "$work/status"
ENV_FOR_TEST="XDG_CONFIG_HOME=$work/config" start 100 30
wait_for "DISARMED" >/dev/null
keys a s
wait_word "RUNNING" >/dev/null
keys S
check "save (no --gaits): S saves" wait_for "saved tuned gait to"
check "save (no --gaits): into the user's gaits folder" test -s "$work/config/snake-console/gaits/sidewinding-tuned.toml"
check "save (no --gaits): not into the shipped gaits" test ! -e "$source_root/gaits/sidewinding-tuned.toml"
keys Space q q
exited
check "save (no --gaits): the next run lists it as the user's" \
  bash -c 'cd / && XDG_CONFIG_HOME="$1" "$2" --list-gaits | grep -Eq "^sidewinding_tuned +user "' _ "$work/config" "$bin"
rm -f "$work/status"
start 100 30 --gaits "$work/gaits" --gait sidewinding_tuned --record "$work/replay.csv"
check "save: the saved gait loads" wait_for "sidewinding_tuned"
keys a s
wait_word "RUNNING" >/dev/null
sleep 0.5
keys Space q q
exited
check "save: the replay runs the saved gait" grep -q ",running,sidewinding_tuned," "$work/replay.csv"
check "save: the replay has the tuned amplitude" \
  test "$(csv_column lateral.amplitude_deg "$work/replay.csv" | tail -n 1)" = "32.0000"

# Teach-in end to end: arm, capture the straight pose, jog the head's joint up 10 steps, capture
# again, play it (the teach-in slot runs), save it into the gait folder; the file loads.
rm -f "$work/status"
start 100 30 --gaits "$work/gaits" --record "$work/teach.csv"
wait_for "DISARMED" >/dev/null
keys a
wait_word "ARMED" >/dev/null
keys T
wait_for "teach-in: 0 keyframes" >/dev/null
keys Enter
check "teach: the first pose is captured" wait_for "teach-in: 1 keyframe "
for _ in $(seq 1 10); do keys '}'; sleep 0.05; done
sleep 1
keys Enter
check "teach: the jogged pose is captured" wait_for "teach-in: 2 keyframes"
keys s
check "teach: s plays the taught poses" wait_word "RUNNING"
check "teach: ... and they end holding" wait_word "ARMED" 20
keys S
wait_for "save sequence as:" >/dev/null
keys -l "taught_nod"
keys Enter
check "teach: S saves the sequence [view]" wait_for "saved as taught_nod"
check "teach: ... into the gait folder" test -s "$work/gaits/taught_nod.toml"
keys T
sleep 0.2
keys Space q q
exited
check "teach: the saved sequence passes --check" "$bin" --check "$work/gaits/taught_nod.toml"
check "teach: the recording has the teach-in slot running" grep -q ",running,teach-in," "$work/teach.csv"

# A vt100 with a UTF-8 locale draws ASCII only.
rm -f "$work/status"
TERM_FOR_TEST=vt100 ENV_FOR_TEST="LC_ALL=C.UTF-8" start 100 30
check "vt100: opens" wait_for "DISARMED"
check "vt100: no byte >= 0x80 on screen" test "$(screen | LC_ALL=C grep -c $'[\x80-\xff]')" -eq 0
# Teach-in on the limp dry run: T opens it, enter captures the pose the servos read.
keys T
check "teach: T opens teach-in [view]" wait_for "teach-in: 0 keyframes"
keys Enter
check "teach: enter captures the present pose" wait_for "teach-in: 1 keyframe "
check "teach: ASCII only" test "$(screen | LC_ALL=C grep -c $'[\x80-\xff]')" -eq 0
keys T
sleep 0.2
keys q
exited

# Hold `w` as a keyboard does: one press, the repeat delay (500 ms), then repeats every 40 ms
# for 2 s. One continuous run: no "stopping" until the repeats end.
rm -f "$work/status"
start 100 30 --record "$work/hold.csv"
wait_for "DISARMED" >/dev/null
keys a
wait_word "ARMED" >/dev/null
keys w
sleep 0.5
for _ in $(seq 1 50); do keys w; sleep 0.04; done
check "hold: running while the repeats come [control]" word_on_screen "RUNNING"
check "hold: no stopping while the repeats come [control]" not_on_screen "stopping:"
check "hold: stops soon after the repeats end" wait_for "stopping:" 3
keys Space q q
exited
starts=$(awk -F, 'NR > 1 { if ($3 == "running" && prev != "running") n++; prev = $3 } END { print n + 0 }' "$work/hold.csv")
check "hold: one continuous run, not $starts [control]" test "$starts" -eq 1
check "hold: one start in the log [control]" test "$(grep -o 'action: start ' "$work/hold.csv" | wc -l)" -eq 1

echo "tui: $passed passed, $failed failed"
test "$failed" -eq 0
