#!/usr/bin/env bash
# The command line is a contract: names, exit statuses, usage messages, and the recording format.
# Usage: cli.tests.sh BINARY SOURCE_DIR
set -u
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"  # before any cd: check_lib.sh is beside
bin="$1"
src="$2"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
# Flight records of runs without --record go to the state folder: keep it in the temporary one.
export XDG_STATE_HOME="$work/state"
# Run from an unrelated folder: shipped files must be found through the source tree.
cd "$work"

source "$here/check_lib.sh"
# run_on_emulator ARGS...: run, once more if the start-up scan missed servos. The emulator answers
# in real time: on a loaded machine a reply can come after the scan gave up, and the console then
# (rightly) refuses to move; that says nothing about what these runs check.
run_on_emulator() {
  run "$@"
  if [ "$status" -eq 1 ] && contains "$err" "servos answered on"; then
    echo "note: the scan missed servos on a loaded machine; running again: $*"
    run "$@"
  fi
}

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

# Every number on the command line is finite and in its range, or the run does not start: NaN
# passes a range check written as `v < min || v > max`, so each flag is tried with each hostile
# value. A run that starts anyway is cut short by timeout (status 124), which fails the check.
for flag in --rate --duration --stale-timeout --input-lease --input-first-lease --sim-drop --sim-corrupt; do
  for value in nan NaN -nan inf -inf infinity 1e308 -1e308 -5; do
    length=(--duration 0.05)
    [ "$flag" = --duration ] && length=()
    timeout 20 "$bin" --headless --fast "${length[@]}" "$flag" "$value" >"$work/out" 2>"$work/err"
    status=$?
    err="$(cat "$work/err")"
    check "'$flag $value' exits 2" test "$status" -eq 2
    check "'$flag $value' names the flag" contains "$err" "error: $flag"
    check "'$flag $value' prints usage" contains "$err" "Usage:"
  done
done
for value in -1 nan 1.5 18446744073709551616; do
  timeout 20 "$bin" --headless --fast --duration 0.05 --seed "$value" >"$work/out" 2>"$work/err"
  status=$?
  check "'--seed $value' exits 2" test "$status" -eq 2
  check "'--seed $value' names the flag" contains "$(cat "$work/err")" "error: --seed"
done
for value in nan -nan inf -inf 1e308 -1e308; do
  timeout 20 "$bin" --headless --fast --duration 0.05 --gait sidewinding \
    --set "lateral.amplitude_deg=$value" >"$work/out" 2>"$work/err"
  status=$?
  check "'--set lateral.amplitude_deg=$value' exits 2" test "$status" -eq 2
  check "'--set lateral.amplitude_deg=$value' names the flag" contains "$(cat "$work/err")" "--set"
done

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
check "--list-gaits lists 11 gaits" test "$(echo "$out" | grep -v '^gaits from:' | grep -vc '\[sequence\]')" -eq 11
check "--list-gaits says where they come from" contains "$out" "gaits from: source   $src/gaits"

run --describe-gait slithering
check "--describe-gait exits 0" test "$status" -eq 0
check "--describe-gait shows ranges" contains "$out" "lateral.amplitude_deg"
check "--describe-gait runs the pre-flight check" contains "$out" "peak joint speed"

printf 'schema = 1\nname = "x"\n' > bad.toml
run --check "$src/gaits/sidewinding.toml" "$src/robots/snake16.toml" bad.toml
check "--check with a bad file exits 2" test "$status" -eq 2
check "--check reports the good files" contains "$out" "sidewinding.toml: ok (gait)"
check "--check locates the problem" contains "$err" "bad.toml:1:1: error: cannot tell"

# --check validates a script against the run it would drive: gait names in the gait folder, the
# parameter paths and ranges of the gait in effect at each step (following gait.select in order,
# from --gait or the default gait), the servo ids of the robot. The run refuses the same script.
cat > checked.toml <<'SCRIPT'
schema = 1
[[step]]
at_s = 0
action = "gait.select"
args = ["rolling"]
[[step]]
at_s = 1
action = "gait.set"
args = ["lateral.amplitude_deg", 35]
[[step]]
at_s = 2
action = "servo.reboot"
args = [40]
[[step]]
at_s = 3
action = "gait.select"
args = ["sidewinder"]
SCRIPT
run --check checked.toml
check "--check of a script with a value out of its gait's range exits 2" test "$status" -eq 2
check "--check names the gait in effect and its range" contains "$err" \
  "checked.toml:9:8: error: 'gait.set lateral.amplitude_deg' value 35 is outside [0, 30], the range of gait 'rolling'"
check "--check refuses a servo id the robot does not have" contains "$err" \
  "checked.toml:13:8: error: 'servo.reboot 40': robot 'snake16' has no servo with id 40"
check "--check refuses an unknown gait with a suggestion" contains "$err" \
  "checked.toml:17:8: error: no gait named 'sidewinder' (did you mean 'sidewinding'?)"
check "--check does not call a bad script ok" test "$(contains "$out" "checked.toml: ok"; echo $?)" -ne 0
run --headless --fast --script checked.toml
check "the run refuses the script --check refuses" test "$status" -eq 2
check "the run says why, as --check does" contains "$err" "checked.toml:9:8: error:"
printf 'schema = 1\n[[step]]\nat_s = 0\naction = "gait.set"\nargs = ["lateral.amplitude_deg", 45]\n' > wide.toml
run --check wide.toml
check "--check of a script from the default gait (sidewinding) is ok" contains "$out" "wide.toml: ok (script)"
run --check wide.toml --gait rolling
check "--check follows --gait" test "$status" -eq 2
check "--check says the gait came from --gait" contains "$err" "the range of gait 'rolling' (selected by --gait)"
run --check wide.toml --gait rollin
check "--check with an unknown --gait exits 2" test "$status" -eq 2
check "--check with an unknown --gait says so" contains "$err" "no gait named 'rollin'"
run --check "$src/tests/data/sidewinding_script.toml"
check "--check of the example script is ok" contains "$out" "sidewinding_script.toml: ok (script)"
# Actions only the console can do have no place in a script.
printf 'schema = 1\n[[step]]\nat_s = 0\naction = "ui.help"\n' > ui.toml
run --check ui.toml
check "--check of a script with a ui action exits 2" test "$status" -eq 2
check "--check says only the console can do it" contains "$err" \
  "ui.toml:4:10: error: 'ui.help' is the console's own action: a script cannot use it"
printf 'schema = 1\n[[step]]\nat_s = 0\naction = "gait.save"\n' > save.toml
run --check save.toml
check "--check of a script with gait.save exits 2" test "$status" -eq 2
check "--check says gait.save is the console's" contains "$err" \
  "save.toml:4:10: error: 'gait.save' is the console's own action"
# --check of a keymap validates its gait.select names and gait.set paths against the gait folder
# (the first gait.next is the [[bind]] one; the [gamepad] part has another).
sed '0,/action = "gait.next"/s//action = "gait.select"\nargs = ["rolling"]/' "$src/keymaps/default.toml" > select_ok.toml
run --check select_ok.toml
check "--check of a keymap selecting a real gait is ok" contains "$out" "select_ok.toml: ok (keymap)"
sed '0,/action = "gait.next"/s//action = "gait.select"\nargs = ["roling"]/' "$src/keymaps/default.toml" > select_bad.toml
run --check select_bad.toml
check "--check of a keymap selecting a missing gait exits 2" test "$status" -eq 2
check "--check of a keymap names the missing gait at its args" contains "$err" \
  "select_bad.toml:$(grep -n '"roling"' select_bad.toml | cut -d: -f1):8: error: no gait named 'roling'"
run --check "$src"/keymaps/*.toml
check "--check of the shipped keymaps is ok" test "$status" -eq 0

# Only regular files of at most 1 MiB are read: a device, a FIFO or a folder is refused at once
# (reading /dev/zero used to end in std::bad_alloc, a FIFO blocked for ever).
mkfifo "$work/pipe.toml"
head -c 1048577 /dev/zero | tr '\0' '#' > big.toml
for file in /dev/zero "$work/pipe.toml" "$work" big.toml; do
  timeout 20 "$bin" --check "$file" >"$work/out" 2>"$work/err"
  status=$?
  check "--check $file exits 2" test "$status" -eq 2
  check "--check $file says why" contains "$(cat "$work/err")" "$file: error: "
done
check "--check of a file over 1 MiB names the limit" contains "$(cat "$work/err")" "1 MiB"
timeout 20 "$bin" --robot /dev/zero --list-gaits >"$work/out" 2>"$work/err"
check "--robot /dev/zero exits 2" test "$?" -eq 2
timeout 20 "$bin" --headless --fast --duration 0.1 --script "$work/pipe.toml" >"$work/out" 2>"$work/err"
check "--script FIFO exits 2" test "$?" -eq 2

run --robot bad.toml --list-gaits
check "a bad robot file exits 2" test "$status" -eq 2

# column NAME FILE: the values of one column (by its header name). Module columns come before the
# only field that may hold commas (events, last), so cut is safe for them.
column() {
  local index
  index=$(head -n 1 "$2" | tr ',' '\n' | grep -nx "$1" | cut -d: -f1)
  [ -n "$index" ] && tail -n +2 "$2" | cut -d, -f"$index"
}

# The recording: 10 s at 100 Hz is ticks 0..999 of the gait, then the stop ramp and the disarm.
run --headless --gait sidewinding --duration 10 --record out.csv --fast
check "headless run exits 0" test "$status" -eq 0
rows=$(($(wc -l < out.csv) - 1))
check "every tick has a row" contains "$err" "$rows ticks recorded"
check "the run's ticks come first" test "$rows" -ge 1000
header="$(head -n 1 out.csv)"
check "the header starts with time, tick, state and gait" \
  contains "$header" "t_s,tick,state,gait,source_kind,gait_time_s,phase_deg,speed,direction"
for column in desired_deg goal_deg present_deg current_ma temperature_c error stale clamp; do
  check "the header has ${column}_0 to ${column}_15" contains "$header" "${column}_0,"
  check "the header has ${column}_15" contains "$header" "${column}_15,"
done
check "the header ends with the events" test "${header##*,}" = "events"
check "tick 999 is at 9.99 s and running" contains "$(sed -n 1001p out.csv)" "9.990000,999,running,sidewinding"
check "the run ends armed: holding, torque on" contains "$(tail -n 1 out.csv)" ",armed,"
check "operator actions are in the events column" contains "$(cat out.csv)" "action: armed"
check "the dry run says so" contains "$err" "DRY RUN: 16 simulated servos"

# The end of a run (--end): by default the robot is left holding its last pose with torque on (a
# robot wrapped around a pole must not drop because a run ended), and the summary says so and how
# to release it; --end disarm ends limp, as runs used to.
summary="$(tail -n 1 "$work/err")"
check "the summary says the robot is left holding with torque on" contains "$summary" \
  "left holding: torque on"
check "the summary says how to release it" contains "$summary" "--end disarm"
run --headless --gait sidewinding --duration 1 --record limp.csv --fast --end disarm
check "--end disarm exits 0" test "$status" -eq 0
check "--end disarm ends disarmed" contains "$(tail -n 1 limp.csv)" ",disarmed,"
check "--end disarm does not claim to hold" test "$(contains "$err" "left holding"; echo $?)" -ne 0
check "--end disarm says it ended disarmed" contains "$(tail -n 1 "$work/err")" "ended disarmed"
run --headless --gait sidewinding --duration 1 --record hold.csv --fast --end hold
check "--end hold ends armed" contains "$(tail -n 1 hold.csv)" ",armed,"
check "--end hold records the same run as the default" cmp -s <(head -n 101 hold.csv) \
  <(head -n 101 limp.csv)
run --headless --script "$src/tests/data/sidewinding_script.toml" --record script.csv --fast
check "a script that ends with motion.stop exits 0" test "$status" -eq 0
check "a script's end leaves the robot holding" contains "$(tail -n 1 script.csv)" ",armed,"
check "a script's end says it holds" contains "$err" "left holding: torque on"
for bad in "--end limp" "--end" "--end HOLD,disarm"; do
  # shellcheck disable=SC2086
  run --headless --gait sidewinding --duration 0.1 --fast $bad
  check "'$bad' exits 2" test "$status" -eq 2
  check "'$bad' names the flag" contains "$err" "--end"
  check "'$bad' prints usage" contains "$err" "Usage:"
done
run --end disarm --gait sidewinding
check "--end without --headless is refused: the operator ends a console run" test "$status" -eq 2
check "--end without --headless says why" contains "$err" "--end needs --headless"

# A gait of 58 parameters (ten extra sine components) in the library: every run still works, and
# its own recording holds every parameter (the recorder used to refuse more than 48, failing every
# run of every gait).
mkdir "$work/gaits58"
cp "$src"/gaits/*.toml "$src/tests/data/ten_components.toml" "$work/gaits58/"
run --gaits "$work/gaits58" --headless --gait sidewinding --duration 0.2 --record side58.csv --fast
check "a 58-parameter gait in the library does not stop another gait's run" test "$status" -eq 0
run --gaits "$work/gaits58" --headless --gait ten_components --duration 0.5 --record ten.csv --fast
check "a 58-parameter gait runs and records" test "$status" -eq 0
for c in 1 5 10; do
  check "component $c is recorded" test -n "$(column "lateral.component$c.amplitude_deg" ten.csv | sed -n 19p)"
done
check "component 10's last parameter is recorded" \
  test "$(column lateral.component10.phase_deg ten.csv | sed -n 19p)" = "10.0000"

# A silent servo: with one missing the run refuses to move at all.
run --headless --gait sidewinding --duration 0.5 --record silent.csv --fast --sim-silent 5
check "a missing servo stops the run before it moves" test "$status" -eq 1
check "the missing servo is named" contains "$err" "servo id 5 (module 4) did not answer"

# Replies lost at random: the run goes on; lost readings keep their last value, marked stale.
run --headless --gait sidewinding --duration 1 --record lossy.csv --fast --sim-drop 0.05 --seed 3
check "a lossy bus still runs" test "$status" -eq 0
check "lost readings are marked stale" test "$(column stale_4 lossy.csv | grep -c 1)" -gt 0
# A stale row repeats the last good reading (never a zero, never a made-up number).
stale_rows_changed=$(paste -d' ' <(column stale_4 lossy.csv) <(column present_deg_4 lossy.csv) |
  awk '$1 == 1 && $2 != previous { changed++ } { previous = $2 } END { print changed + 0 }')
check "stale readings keep the last good value" test "$stale_rows_changed" -eq 0

# The feedback watchdog is configurable: on a lossy bus a 10 ms limit trips where 100 ms does not.
run --headless --gait sidewinding --duration 2 --fast --sim-drop 0.15 --seed 2
check "a lossy bus within the default watchdog ends normally" test "$status" -eq 0
run --headless --gait sidewinding --duration 2 --fast --sim-drop 0.15 --seed 2 --stale-timeout 10
check "a 10 ms watchdog on the same bus ends latched in fault (status 3)" test "$status" -eq 3
check "the fault names the servo" contains "$err" "no feedback from servo id"

# --fast changes the pace, never the result.
run --headless --gait rolling --duration 0.3 --record real.csv
run --headless --gait rolling --duration 0.3 --record fast.csv --fast
check "a real-time run and a --fast run record the same ticks" cmp -s real.csv fast.csv

# On its side, the lateral wave drives the even modules: linear progression then moves module 1.
run --headless --gait linear_progression --duration 2 --record up.csv --fast
run --headless --gait linear_progression --duration 2 --record side.csv --fast --on-side
check "upright linear progression keeps module 1 still once blended in" \
  test "$(column desired_deg_1 up.csv | sed -n 160,200p | sort -u | wc -l)" -eq 1
check "on its side linear progression moves module 1" \
  test "$(column desired_deg_1 side.csv | sed -n 160,200p | sort -u | wc -l)" -gt 10

# Recording integrity under signals: every executed tick is recorded, up to and including the
# stop frame sent on the signal.
for sig in INT TERM HUP; do
  "$bin" --headless --gait sidewinding --duration 60 --record "sig_$sig.csv" >/dev/null 2>"sig_$sig.err" &
  pid=$!
  sleep 1
  kill -s "$sig" "$pid"
  wait "$pid"
  sig_status=$?
  summary="$(tail -n 1 "sig_$sig.err")"
  executed="${summary%% ticks at*}"
  rows=$(($(wc -l < "sig_$sig.csv") - 1))
  check "SIG$sig: the run exits 0" test "$sig_status" -eq 0
  check "SIG$sig: it says why it ended" contains "$summary" "after a signal"
  check "SIG$sig: it ran for a while" test "$executed" -gt 50
  check "SIG$sig: recorded ticks equal executed ticks" test "$rows" -eq "$executed"
  check "SIG$sig: the last row is the stop" contains "$(tail -n 1 "sig_$sig.csv")" ",stop,"
done

# One exit rule: a run that ends latched by its own stop (here a script's stop key) exits 3; the
# same stop asked for by a signal exits 0 (above).
cat > estop_script.toml <<'SCRIPT'
schema = 1
[[step]]
at_s = 0.0
action = "motion.arm"
[[step]]
at_s = 0.1
action = "motion.start"
[[step]]
at_s = 0.5
action = "motion.estop"
[[step]]
at_s = 0.6
action = "record.mark"
args = ["after the stop"]
SCRIPT
run --headless --script estop_script.toml --fast
check "a script's stop key ends the run latched: exit 3" test "$status" -eq 3
check "a run ended latched says so" contains "$err" "ended stop (stop key)"

# --set changes what is sent.
run --headless --gait sidewinding --duration 0.5 --record base.csv --fast
run --headless --gait sidewinding --duration 0.5 --record set.csv --fast --set lateral.amplitude_deg=10
check "--set changes the recorded angles" test "$(cmp -s set.csv base.csv; echo $?)" -ne 0
check "--set keeps the tick count" test "$(wc -l < set.csv)" -eq "$(wc -l < base.csv)"

run --headless --gait sidewinding --duration 0.1 --record /no/such/dir/x.csv --fast
check "an unwritable recording exits 1" test "$status" -eq 1

# The disk fills during a run (a file size limit stands in for it): the recording ends at a whole
# row, the gait stops, and the run says so and exits 1.
(trap '' XFSZ; ulimit -f 40; exec "$bin" --headless --gait sidewinding --duration 5 --fast \
  --record "$work/full.csv" >"$work/out" 2>"$work/err")
status=$?
err="$(cat "$work/err")"
check "a recording that fills the disk exits 1" test "$status" -eq 1
check "a recording that fills the disk says so" contains "$err" "the recording failed"
check "a recording that fills the disk stops the gait" contains "$err" "stopping the gait, holding"
check "a recording that fills the disk ends at a whole row" \
  test "$(tail -c 1 "$work/full.csv" | od -An -c | tr -d ' ')" = '\n'

# The real serial path: the servo emulator on a pseudo-terminal behind a link, driven in real time.
sim="$(dirname "$bin")/snake-servo-sim"
link="$work/servos"
"$sim" --link "$link" >"$work/sim.out" 2>"$work/sim.err" &
sim_pid=$!
trap 'kill "$sim_pid" 2>/dev/null; rm -rf "$work"' EXIT
for _ in $(seq 1 500); do [ -L "$link" ] && break; sleep 0.01; done
check "the emulator links its pseudo-terminal" test -L "$link"
check "the emulator names its servos" contains "$(cat "$work/sim.out")" "16 servos (ids 1-16, xm430-w350)"
run_on_emulator --headless --port "$link" --gait sidewinding --duration 1 --record port.csv
check "a run on the emulator exits 0" test "$status" -eq 0
check "a run on the emulator names the port" contains "$err" "found 16 of 16 servos on $link"
# 1 s at 100 Hz in real time: about 100 rows of the running gait (state is the third field). A
# loaded machine may stretch or cut the run by a few ticks, so the count has a margin.
running_rows=$(awk -F, 'NR > 1 && $3 == "running"' port.csv | wc -l)
check "a run on the emulator records about 100 running ticks ($running_rows)" \
  test "$running_rows" -ge 80 -a "$running_rows" -le 120
# present_deg_0..15 and goal_deg_0..15, found by name. The emulated servos follow their goals, so
# a present position is a real angle near the goal sent (within 20 degrees: the servos lag the
# goal by a few ticks) and changes as the gait plays. A reply made late by a loaded machine may
# leave the odd field empty or old: at most 10 % of them.
first=$(head -n 1 port.csv | tr ',' '\n' | grep -nx present_deg_0 | cut -d: -f1)
goal=$(head -n 1 port.csv | tr ',' '\n' | grep -nx goal_deg_0 | cut -d: -f1)
check "the recording has present positions" test -n "$first" -a -n "$goal"
read -r fields near moving <<<"$(awk -F, -v first="${first:-0}" -v goal="${goal:-0}" '
  NR > 1 && $3 == "running" && first > 0 && goal > 0 {
    for (m = 0; m < 16; m++) {
      p = $(first + m); g = $(goal + m); fields++
      if (p != "" && p + 0 >= -180 && p + 0 <= 180 && (p - g) * (p - g) <= 400) near++
      if (p != "" && m in last && p != last[m]) changes[m]++
      if (p != "") last[m] = p
    }
  }
  END { for (m = 0; m < 16; m++) if (changes[m] >= 20) moving++; print fields + 0, near + 0, moving + 0 }' port.csv)"
check "present positions are real angles near their goals ($near of $fields)" \
  test "$fields" -gt 0 -a $((near * 10)) -ge $((fields * 9))
check "every module's present position moves with the gait ($moving of 16)" test "$moving" -eq 16
kill "$sim_pid"
wait "$sim_pid"
check "the emulator exits 0 on SIGTERM" test "$?" -eq 0
check "the emulator removes its link" test ! -e "$link" -a ! -L "$link"

# A run that ends holding (--end hold) and the next run on the same servos: the robot wrapped
# around a pole never drops in between. The emulator keeps its servos' state between consoles and
# logs every change of their Torque Enable (seconds, id, 0 or 1).
"$sim" --link "$link" --log-torque "$work/torque.log" >"$work/sim.out" 2>"$work/sim.err" &
sim_pid=$!
trap 'kill "$sim_pid" 2>/dev/null; rm -rf "$work"' EXIT
for _ in $(seq 1 500); do [ -L "$link" ] && break; sleep 0.01; done
# A generous feedback timeout: on a loaded machine a late reply must not turn these runs, which
# are about how a run ends, into faults.
run_on_emulator --headless --port "$link" --gait sidewinding --duration 0.5 --end hold --stale-timeout 1000
check "a first run on the emulator ends holding" test "$status" -eq 0
check "the first run says it left the robot holding" contains "$err" "left holding"
run_on_emulator --headless --port "$link" --gait sidewinding --duration 0.5 --end hold --stale-timeout 1000
check "the next run on servos left holding exits 0" test "$status" -eq 0
# (A reply lost on a loaded machine may leave one servo's torque unknown: the run then starts
# disarmed with the others shown holding, which the control tests cover; the servos' torque
# below is what must hold either way.)
check "the next run says it found them holding" contains "$err" "found holding with torque on"
kill "$sim_pid"
wait "$sim_pid"
# Per servo, its torque as logged: off at power on, on with the first run, never off again.
histories="$(awk '{ h[$2] = h[$2] $3 } END { for (id in h) print id, h[id] }' "$work/torque.log" | sort -n)"
check "the emulator logged the torque of 16 servos" test "$(printf '%s\n' "$histories" | wc -l)" -eq 16
check "no servo lost its torque between the two runs ($(printf '%s' "$histories" | tr '\n' ' '))" \
  test "$(printf '%s\n' "$histories" | awk '$2 != "01"' | wc -l)" -eq 0

# The gamepad's command line: SDL starts without a pad (CI has none) and says so; a controller
# database with a bad line is located (path:line) and is a usage error; a missing one is refused.
run --list-joysticks
check "--list-joysticks without a pad exits 0" test "$status" -eq 0
check "--list-joysticks says there is none" contains "$out" "no joysticks or game controllers found"
printf '# a comment\nnot,a,mapping\n' >"$work/pads.txt"
run --list-joysticks --controller-db "$work/pads.txt"
check "a bad controller database exits 2" test "$status" -eq 2
check "a bad controller database is located" contains "$err" "$work/pads.txt:2: error:"
run --controller-db "$work/no-such-file.txt" --list-joysticks
check "a missing controller database is a usage error" test "$status" -eq 2
run --no-joystick --headless --fast --duration 0.1
check "--no-joystick is accepted" test "$status" -eq 0

echo "cli: $passed passed, $failed failed"
test "$failed" -eq 0
