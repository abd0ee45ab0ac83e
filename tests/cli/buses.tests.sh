#!/usr/bin/env bash
# Robots over several buses and Protocol 1.0 servos from the command line (issue 13): the dry run
# of robots/snake32.toml (two buses), the same robot on two snake-servo-sim links (--bus N), one
# link unplugged mid-run (the robot stops, the other bus's rows stay fresh), the usage errors, and
# an AX-12A robot on the emulator's Protocol 1.0.
# Usage: buses.tests.sh BINARY SOURCE_DIR
set -u
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"  # before any cd: check_lib.sh is beside
bin="$1"
src="$2"
sim="$(dirname "$bin")/snake-servo-sim"
work="$(mktemp -d)"
pids=()
trap 'for p in "${pids[@]}"; do kill "$p" 2>/dev/null; done; rm -rf "$work"' EXIT
cd "$work"
export XDG_STATE_HOME="$work/state"
cp -r "$src/gaits" gaits
cp -r "$src/robots" robots
cp "$src/tests/data/ax12_snake.toml" robots/

source "$here/check_lib.sh"
# emulate NAME ARGS...: snake-servo-sim behind $work/NAME, waited for; its pid in pids.
emulate() {
  local name="$1"; shift
  "$sim" --link "$work/$name" "$@" >"$work/$name.out" 2>"$work/$name.err" &
  pids+=($!)
  for _ in $(seq 1 500); do [ -L "$work/$name" ] && break; sleep 0.01; done
}
# column CSV NAME: the 1-based index of a column.
column() { head -n 1 "$1" | tr ',' '\n' | grep -nx "$2" | cut -d: -f1; }
# fresh_share CSV FIRST LAST FROM_S: the share (percent) of modules FIRST..LAST whose reading
# was fresh (stale_N is 0), over the rows after FROM_S seconds.
fresh_share() {
  local c
  c=$(column "$1" "stale_$2")
  awk -F, -v c="$c" -v n=$(($3 - $2 + 1)) -v from="$4" '
    NR > 1 && $1 + 0 >= from { for (m = 0; m < n; m++) { all++; if ($(c + m) == "0") fresh++ } }
    END { print (all ? int(100 * fresh / all) : -1) }' "$1"
}

# ---- The dry run of a split robot goes through the split ----
run --robot robots/snake32.toml --headless --fast --duration 2 --record dry.csv
check "a dry run of snake32 exits 0" test "$status" -eq 0
check "the dry run finds both buses' servos" contains "$err" "bus 2 (DRY RUN: 16 simulated servos): found 16 of 16"
check "16-module sequences are skipped for 32 modules, not an error" \
  contains "$err" "gaits/stairs.toml: keyframes for 16 modules, the robot has 32: not loaded"
check "the dry run's recording has 32 modules" test -n "$(column dry.csv present_deg_31)"

# ---- Usage errors ----
run --robot robots/snake32.toml --headless --duration 1 --port a --port b --port c
check "three --port for two buses is a usage error" test "$status" -eq 2
check "... that says how many buses there are" contains "$err" "3 --port given, but snake32 has 2 buses"
"$sim" --robot robots/snake32.toml --link "$work/none" >"$work/nobus.out" 2>"$work/nobus.err"
check "snake-servo-sim of a two-bus profile needs --bus" test "$?" -eq 2
check "... and says so" contains "$(cat "$work/nobus.err")" "serve each with its own snake-servo-sim and --bus N"

# ---- Two links: both buses driven, then one unplugged ----
emulate head --robot robots/snake32.toml --bus 1 --log-torque "$work/head.torque"
emulate tail --robot robots/snake32.toml --bus 2 --log-torque "$work/tail.torque"
check "bus 1's emulator serves ids 1-16" contains "$(cat "$work/head.out")" "16 servos (ids 1-16"
check "bus 2's emulator serves ids 17-32" contains "$(cat "$work/tail.out")" "16 servos (ids 17-32"
run --robot robots/snake32.toml --headless --duration 1.5 --end disarm \
  --port "$work/head" --port "$work/tail" --record two.csv
check "a run on two links exits 0 ($status)" test "$status" -eq 0
check "it logs what each bus's cycle reads" contains "$err" "bus 2 ("
check "... compact feedback on both" contains "$err" "FAST_SYNC_READ of 8 bytes per servo"
check "bus 1's servos were armed" grep -q " 1 1$" "$work/head.torque"
check "bus 2's servos were armed" grep -q " 32 1$" "$work/tail.torque"
share_head=$(fresh_share two.csv 0 15 0.3)
share_tail=$(fresh_share two.csv 16 31 0.3)
check "both buses' rows are fresh ($share_head %, $share_tail %)" \
  test "$share_head" -ge 90 -a "$share_tail" -ge 90

for p in "${pids[@]}"; do kill "$p" 2>/dev/null; wait "$p" 2>/dev/null; done
pids=()
emulate head --robot robots/snake32.toml --bus 1
emulate tail --robot robots/snake32.toml --bus 2 --unplug-after 2.0 --unplug-for 30
run --robot robots/snake32.toml --headless --duration 4 --end disarm \
  --port "$work/head" --port "$work/tail" --record unplugged.csv
check "the unplugged bus makes the run fail ($status)" test "$status" -ne 0
check "... with the bus named" contains "$err" "$work/tail"
share_head=$(fresh_share unplugged.csv 0 15 3.0)
share_tail=$(fresh_share unplugged.csv 16 31 3.0)
check "after the unplug bus 1's rows stay fresh ($share_head %)" test "$share_head" -ge 90
check "... and bus 2's go stale ($share_tail %)" test "$share_tail" -le 10
state=$(column unplugged.csv state)
running_after=$(awk -F, -v s="$state" 'NR > 1 && $1 + 0 >= 3.0 && $s == "running"' unplugged.csv | wc -l)
check "the robot stops: nothing runs a second after the unplug ($running_after rows)" \
  test "$running_after" -eq 0
for p in "${pids[@]}"; do kill "$p" 2>/dev/null; wait "$p" 2>/dev/null; done
pids=()

# ---- Protocol 1.0: AX-12A servos ----
run --robot robots/ax12_snake.toml --headless --fast --duration 1
check "a dry run of AX-12A servos exits 0 ($status)" test "$status" -eq 0
check "... and warns that Protocol 1.0 has no Bus Watchdog" contains "$err" "no Bus Watchdog"
emulate ax --robot robots/ax12_snake.toml
check "the emulator speaks Protocol 1.0 for AX-12A servos" contains "$(cat "$work/ax.out")" "ax-12a"
run --robot robots/ax12_snake.toml --headless --duration 1 --end disarm --port "$work/ax" \
  --record ax.csv
check "a run on emulated AX-12A servos exits 0 ($status)" test "$status" -eq 0
check "... finds them all" contains "$err" "found 8 of 8 servos"
share=$(fresh_share ax.csv 0 7 0.3)
check "... and reads them every tick ($share %)" test "$share" -ge 90

finish
