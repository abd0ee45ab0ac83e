#!/usr/bin/env bash
# End to end: the real binary in tmux at 80x24 and 200x50. Select sidewinding, arm, start, raise
# an amplitude, stop with the stop key, quit; assert on the captured screen and the recording.
# Then a resize storm, a tiny terminal and a terminal without colour.
# Usage: tui.tests.sh BINARY
set -u
bin="$1"
work="$(mktemp -d)"
# Flight records of runs without --record go to the state folder: keep it in the temporary one.
export XDG_STATE_HOME="$work/state"
# Each session gets its own tmux server: a server that is shutting down refuses new sessions.
sessions=0
socket="snake-tui-test-$$-0"
tmux_() { tmux -L "$socket" "$@"; }
trap 'tmux_ kill-server 2>/dev/null; rm -rf "$work"' EXIT
cd "$work"

passed=0
failed=0
check() {
  local name="$1"; shift
  if "$@"; then passed=$((passed + 1)); else failed=$((failed + 1)); echo "FAILED: $name"; fi
}
screen() { tmux_ capture-pane -p -t console; }
contains() { [[ "$1" == *"$2"* ]]; }
# wait_for TEXT [SECONDS]: until the screen shows TEXT.
wait_for() {
  local deadline=$((SECONDS + ${2:-10}))
  while [ $SECONDS -lt $deadline ]; do
    screen 2>/dev/null | grep -qF -- "$1" && return 0
    sleep 0.1
  done
  echo "--- screen while waiting for '$1':"; screen 2>/dev/null
  return 1
}
# start W H ARGS...: the console in a fresh tmux session of that size.
start() {
  local w="$1" h="$2"; shift 2
  tmux_ kill-server 2>/dev/null
  sessions=$((sessions + 1))
  socket="snake-tui-test-$$-$sessions"
  tmux_ -f /dev/null new-session -d -s console -x "$w" -y "$h" \
    "TERM=${TERM_FOR_TEST:-xterm-256color} $bin $* 2>$work/stderr; echo \$? > $work/status; sleep 30"
  tmux_ set-option -t console status off >/dev/null
}
exited() {
  local deadline=$((SECONDS + 10))
  while [ $SECONDS -lt $deadline ]; do [ -s "$work/status" ] && return 0; sleep 0.1; done
  return 1
}

drive() {  # drive W H: the operator's first session at that size
  local w="$1" h="$2"
  local rec="$work/run_${w}x${h}.csv"
  rm -f "$work/status"
  start "$w" "$h" --record "$rec"
  check "${w}x${h}: the console opens in dry run, disarmed" wait_for "DISARMED"
  check "${w}x${h}: it says DRY RUN" wait_for "DRY RUN"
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
  tmux_ send-keys -t console q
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
tmux_ send-keys -t console Space q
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
check "no colour: arms" wait_for "ARMED"
tmux_ send-keys -t console q
check "no colour: exits" exited

echo "tui: $passed passed, $failed failed"
test "$failed" -eq 0
