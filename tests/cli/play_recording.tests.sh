#!/usr/bin/env bash
# Replay to the robot (issue 14) on the command line: a short dry run recorded, then played
# again with --play-recording by a script that arms and starts it; the new recording's goals
# track the old one's. Recordings that cannot be played are refused before anything moves.
# Usage: play_recording.tests.sh BINARY
set -u
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
bin="$1"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
cd "$work"
export HOME="$work/home" XDG_STATE_HOME="$work/state"
source "$here/check_lib.sh"
py() { python3 -c "$@"; }

# The run to repeat: sidewinding for 3 s, armed and started at once.
run --headless --fast --gait sidewinding --duration 3 --record "$work/run.csv"
check "the first run is recorded" test "$status" -eq 0 -a -s "$work/run.csv"

cat > "$work/play.toml" <<'SCRIPT'
schema = 1
[[step]]
at_s = 0.0
action = "gait.select"
args = ["replay:run.csv"]
[[step]]
at_s = 0.2
action = "motion.start"
[[step]]
at_s = 0.5
action = "motion.arm"
[[step]]
at_s = 1.0
action = "motion.start"
[[step]]
at_s = 8.0
action = "record.mark"
args = ["done"]
SCRIPT
run --headless --fast --play-recording "$work/run.csv" --script "$work/play.toml" \
  --record "$work/again.csv"
check "the replay run exits 0" test "$status" -eq 0
check "a start before arming is refused" contains "$err" "motion.start ignored: arm first"
check "the replay is started once armed" contains "$err" "start replay:run.csv"
check "the replay ends by itself and holds" contains "$err" "stopping: played to its end"
check "the new recording's goals track the old one's" py '
import bisect, csv, sys
old = list(csv.DictReader(open(sys.argv[1], newline="")))
new = list(csv.DictReader(open(sys.argv[2], newline="")))
n = 16
moving = [r for r in old if r["state"] in ("running", "stopping")]
t0 = float(moving[0]["t_s"])
ot = [float(r["t_s"]) - t0 for r in moving]
og = [[float(r[f"goal_deg_{m}"]) for m in range(n)] for r in moving]
def at(t):
    i = max(0, min(bisect.bisect_right(ot, t) - 1, len(ot) - 1))
    if i + 1 >= len(ot):
        return og[i]
    a = (t - ot[i]) / (ot[i + 1] - ot[i])
    return [og[i][m] + (og[i + 1][m] - og[i][m]) * a for m in range(n)]
# Nothing moved before arming: the goals followed the limp servos, the source never ran.
before = [r for r in new if r["state"] == "disarmed"]
assert before and all(float(r["gait_time_s"]) == 0 for r in before)
# After the blend (the source holds its time at 0 meanwhile), the goals sent are the old ones.
played = [r for r in new if r["state"] == "running" and float(r["gait_time_s"]) > 0]
assert len(played) >= 0.95 * len(moving), (len(played), len(moving))
assert all(r["gait"] == "replay:run.csv" and r["source_kind"] == "replay" for r in played)
worst = max(abs(float(r[f"goal_deg_{m}"]) - at(float(r["gait_time_s"]))[m])
            for r in played for m in range(n))
reach = max(abs(g) for row in og for g in row)
print(f"{len(played)} ticks compared: worst |goal - recorded goal| {worst:.2e} deg (goals up to {reach:.1f} deg)")
assert worst < 0.01, worst
assert all(r[f"goal_deg_{m}"] not in ("", "nan") for r in new for m in range(n))
' "$work/run.csv" "$work/again.csv"
echo "$(grep -c . "$work/again.csv") rows in the replayed run"

# Headless without a script: --play-recording is the gait played, for as long as it lasts.
run --headless --fast --play-recording "$work/run.csv"
check "a replay headless without a script plays it" contains "$err" "start replay:run.csv"
check "... to its end" contains "$err" "played to its end"
check "... and ends holding" contains "$err" "ended armed"
run --play-recording "$work/run.csv" --list-gaits
check "--list-gaits lists the replay" contains "$out" "replay:run.csv  [replay] the recorded run run.csv"
run --headless --fast --play-recording "$work/run.csv" --gait replay:run.csv --set a=1
check "--set on the replay is refused" test "$status" -eq 2
check "... saying it has no parameters" contains "$err" "replay:run.csv has no parameters"

# Refused before anything moves (exit 2, the reason named).
cat > "$work/arm.toml" <<'SCRIPT'
schema = 1
[[step]]
at_s = 0.0
action = "motion.arm"
[[step]]
at_s = 0.3
action = "record.mark"
args = ["held"]
SCRIPT
run --headless --fast --script "$work/arm.toml" --record "$work/idle.csv"
run --headless --fast --play-recording "$work/idle.csv"
check "a recording that never ran is refused" test "$status" -eq 2
check "... saying so" contains "$err" "idle.csv: the recording never ran"
run --headless --fast --robot robots/snake32.toml --play-recording "$work/run.csv"
check "a recording of another robot is refused" test "$status" -eq 2
check "... naming both module counts" contains "$err" "the recording has 16 modules, robot 'snake32' has 32"
python3 - "$work/run.csv" "$work/wild.csv" <<'PY'
import csv, sys
rows = list(csv.reader(open(sys.argv[1], newline="")))
col = rows[0].index("goal_deg_3")
row = next(i for i, r in enumerate(rows) if i > 0 and r[rows[0].index("state")] == "running") + 40
rows[row][col] = "175"
csv.writer(open(sys.argv[2], "w", newline="")).writerows(rows)
PY
run --headless --fast --play-recording "$work/wild.csv"
check "a goal beyond the joint limits is refused" test "$status" -eq 2
check "... with its time and module" contains "$err" "module 3 (servo id 4) goal 175.000 deg is outside its joint limits"
run --headless --fast --play-recording "$work/missing.csv"
check "a missing file is refused" test "$status" -eq 2
run --headless --fast --play-recording "$work/run.csv" --script "$work/play.toml" --gait nosuch
check "the script's check still knows the library" test "$status" -eq 2
sed 's/replay:run.csv/replay:other.csv/' "$work/play.toml" > "$work/other.toml"
run --headless --fast --play-recording "$work/run.csv" --script "$work/other.toml"
check "a script naming another replay is refused at its line" contains "$err" "no gait named 'replay:other.csv'"

finish
