#!/usr/bin/env bash
# The recording files as a user's tools read them: flight records only on faults and only in the
# state folder (or beside --record), never in the current folder; the header as the first line of
# every CSV (python's csv.DictReader, pandas' defaults); a sidecar JSON beside every recording.
# Usage: recording.tests.sh BINARY
set -u
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"  # before any cd: check_lib.sh is beside
bin="$1"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
mkdir "$work/cwd" "$work/home"
# The current folder is an empty one, watched: nothing may appear in it unasked.
cd "$work/cwd"
export HOME="$work/home"
export XDG_STATE_HOME="$work/state"
state="$XDG_STATE_HOME/snake-console"

source "$here/check_lib.sh"
cwd_empty() { [ -z "$(ls -A "$work/cwd")" ]; }
flights_in() { find "$1" -maxdepth 1 -name 'flight-*.csv' 2>/dev/null | wc -l; }
py() { python3 -c "$@"; }

cat > "$work/estop.toml" <<'SCRIPT'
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
SCRIPT
cat > "$work/quit.toml" <<'SCRIPT'
schema = 1
[[step]]
at_s = 0.0
action = "motion.arm"
[[step]]
at_s = 0.3
action = "app.quit"
SCRIPT
# A lossy bus with a 10 ms feedback watchdog latches a fault within the first second.
fault=(--headless --fast --gait sidewinding --duration 2 --sim-drop 0.15 --seed 2 --stale-timeout 10)

# The operator's stop and a quit while armed are not incidents: no flight record anywhere.
run --headless --fast --script "$work/estop.toml"
check "the stop key ends latched (exit 3)" test "$status" -eq 3
check "the stop key writes no flight record in the state folder" test "$(flights_in "$state")" -eq 0
check "the stop key writes nothing in the current folder" cwd_empty
run --headless --fast --script "$work/quit.toml"
check "a quit while armed exits 0" test "$status" -eq 0
check "a quit while armed writes no flight record" test "$(flights_in "$state")" -eq 0
check "a quit while armed writes nothing in the current folder" cwd_empty
check "runs without a fault leave no state folder behind" test ! -e "$XDG_STATE_HOME"

# A fault: one flight record in the state folder, header first, metadata beside it.
run "${fault[@]}"
check "a fault ends latched (exit 3)" test "$status" -eq 3
check "a fault writes one flight record into \$XDG_STATE_HOME/snake-console" \
  test "$(flights_in "$state")" -eq 1
check "a fault writes nothing in the current folder" cwd_empty
check "the state folder is private (0700)" test "$(stat -c %a "$state")" = 700
check "the run says where the flight record is" contains "$err" "flight record of this fault: $state/flight-*-tick"
flight="$(find "$state" -name 'flight-*.csv' | head -n 1)"
check "the summary names the flight record's file" contains "$err" "1 flight record of faults; the last: $flight"
check "the flight record's first line is the CSV header" \
  test "$(head -c 9 "${flight:-/dev/null}")" = "t_s,tick,"
check "no line of the flight record is a comment" test "$(grep -c '^#' "${flight:-/dev/null}")" -eq 0
check "csv.DictReader reads the flight record" py '
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1], newline="")))
names = rows[0].keys()
assert "voltage_v_15" in names and "lateral.amplitude_deg" in names, names
assert 0 < len(rows) <= 200, len(rows)
assert rows[-1]["state"] == "fault", rows[-1]["state"]
assert all(r["t_s"] and r["tick"] for r in rows)
' "${flight:-/dev/null}"
check "the flight record's sidecar names the fault" py '
import json, sys
m = json.load(open(sys.argv[1]))
assert m["kind"] == "flight", m
assert "no feedback from servo id" in m["flight"]["reason"], m["flight"]
assert m["file"] == sys.argv[2], (m["file"], sys.argv[2])
assert m["robot"]["name"] == "snake16" and m["robot"]["file"].endswith("robots/snake16.toml")
assert m["selected_gait"] == "sidewinding"
assert any(g["name"] == "sidewinding" and g["file"].endswith("gaits/sidewinding.toml")
           for g in m["gaits"])
assert m["command_line"][1:4] == ["--headless", "--fast", "--gait"], m["command_line"]
assert m["version"] and m["started_utc"].endswith("Z") and m["flight"]["written_utc"] >= m["started_utc"]
assert m["flight"]["ticks"] == m["flight"]["last_tick"] - m["flight"]["first_tick"] + 1
' "${flight:-/dev/null}.json" "$(basename "${flight:-x}")"

# Where the state folder is: $XDG_STATE_HOME when absolute, else ~/.local/state.
rm -rf "$work/state"
XDG_STATE_HOME= run "${fault[@]}"
check "without XDG_STATE_HOME the flight record goes to ~/.local/state/snake-console" \
  test "$(flights_in "$HOME/.local/state/snake-console")" -eq 1
XDG_STATE_HOME=relative/state run "${fault[@]}"
check "a relative XDG_STATE_HOME is ignored (the XDG rule)" \
  test "$(flights_in "$HOME/.local/state/snake-console")" -eq 2
check "a relative XDG_STATE_HOME creates nothing in the current folder" cwd_empty
env -u HOME -u XDG_STATE_HOME "$bin" --headless --fast --duration 0.1 >"$work/out" 2>"$work/err"
status=$?
check "with neither HOME nor XDG_STATE_HOME a run without --record exits 1" test "$status" -eq 1
check "... and says why" contains "$(cat "$work/err")" "no folder for flight records"
# A state folder that can never be made is found at start, before anything moves.
touch "$work/plain"
XDG_STATE_HOME="$work/plain" run --headless --fast --duration 0.1
check "an impossible state folder exits 1" test "$status" -eq 1
check "an impossible state folder is named" contains "$err" "'$work/plain/snake-console'"
mkdir -p "$work/ro"
chmod 500 "$work/ro"
if [ ! -w "$work/ro" ]; then  # root writes anywhere: the check means nothing then
  XDG_STATE_HOME="$work/ro" run --headless --fast --duration 0.1
  check "an unwritable state folder exits 1" test "$status" -eq 1
  check "an unwritable state folder is named" contains "$err" "$work/ro/snake-console"
fi
chmod 700 "$work/ro"

# With --record the flight record goes beside it, and the recording has its own sidecar.
mkdir "$work/rec"
rm -rf "$work/state"
run "${fault[@]}" --record "$work/rec/run.csv"
check "a recorded fault writes its flight record beside the recording" \
  test "$(flights_in "$work/rec")" -eq 1
check "a recorded fault writes no flight record into the state folder" \
  test "$(flights_in "$state")" -eq 0
check "the recording has a sidecar" test -s "$work/rec/run.csv.json"
check "the recording's flight record has a sidecar" \
  test "$(find "$work/rec" -name 'flight-*.csv.json' | wc -l)" -eq 1

# The recording as pandas-style tools read it: one column per parameter path, voltage per module.
run --headless --fast --gait sidewinding --duration 0.5 --record "$work/rec/plain.csv"
check "a plain run exits 0" test "$status" -eq 0
check "csv.DictReader finds every column of the recording" py '
import csv, sys
reader = csv.DictReader(open(sys.argv[1], newline=""))
names = reader.fieldnames
rows = list(reader)
fixed = ["t_s", "tick", "state", "gait", "source_kind", "gait_time_s", "phase_deg", "speed",
         "direction", "on_side", "late_ms", "overruns"]
assert names[:12] == fixed, names[:12]
assert "extra_params" not in names
assert len(names) == len(set(names)), "a column twice"
for group in ["desired_deg", "goal_deg", "present_deg", "current_ma", "voltage_v",
              "temperature_c", "error", "stale", "clamp"]:
    for n in range(16):
        assert f"{group}_{n}" in names, f"{group}_{n}"
assert names[-1] == "events"
params = names[12:names.index("desired_deg_0")]
# Every parameter path of every shipped gait, each once: the base five of both axes among them.
for axis in ["vertical", "lateral"]:
    for key in ["offset_deg", "amplitude_deg", "spatial_freq_deg", "temporal_freq_deg_s",
                "phase_deg"]:
        assert f"{axis}.{key}" in params, f"{axis}.{key}"
assert "corner_bend.angle_deg" in params, params
running = [r for r in rows if r["state"] == "running"]
assert running, "no running rows"
r = running[-1]
assert r["gait"] == "sidewinding"
assert float(r["lateral.amplitude_deg"]) > 0
# Another gait'"'"'s parameter is empty on a sidewinding row.
assert r["corner_bend.angle_deg"] == "", r["corner_bend.angle_deg"]
# The simulated servos report their 12 V supply.
assert all(abs(float(r[f"voltage_v_{n}"]) - 12.0) < 1.0 for n in range(16)), r["voltage_v_0"]
' "$work/rec/plain.csv"
check "a plain run adds no flight record" test "$(flights_in "$work/rec")" -eq 1

# Metadata text survives any file name: quotes, backslashes, line breaks, tabs, a byte that is
# not UTF-8 (JSON readers need valid UTF-8; it becomes U+FFFD).
odd=$'we"ird\\na\nme\t\xff.csv'
run --headless --fast --gait sidewinding --duration 0.1 --record "$work/rec/$odd"
check "a recording with an odd name runs" test "$status" -eq 0
check "the odd name's sidecar parses and keeps the name" py '
import json, sys
m = json.load(open(sys.argv[1], "rb"))
expected = "we\"ird\\na\nme\t\ufffd.csv"
assert m["kind"] == "recording" and m["file"] == expected, repr(m["file"])
assert m["command_line"][-1].endswith("/" + expected), repr(m["command_line"][-1])
assert "flight" not in m
' "$work/rec/$odd.json"
check "a recording's first line is its header" test "$(head -c 9 "$work/rec/$odd")" = "t_s,tick,"
run --headless --fast --gait sidewinding --duration 0.1 --record /dev/null
check "a recording to /dev/null runs without a sidecar" test "$status" -eq 0
rm -rf "$work/state"
in_dev=$(flights_in /dev)
run "${fault[@]}" --record /dev/null
check "a fault recorded to /dev/null puts its flight record in the state folder" \
  test "$(flights_in "$state")" -eq 1
check "... not into /dev" test "$(flights_in /dev)" -eq "$in_dev"
HOME=relative XDG_STATE_HOME= run --headless --fast --duration 0.1
check "a relative HOME is not a state folder either" test "$status" -eq 1
check "... and leaves the current folder empty" cwd_empty

echo "recording: $passed passed, $failed failed"
test "$failed" -eq 0
