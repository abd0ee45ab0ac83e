#!/usr/bin/env bash
# --report: a recorded dry run with a fault turned into its HTML page, read back by python's XML
# parser (the fault on the timeline at its time, one path per module and signal, the mark's text
# escaped, nothing from the network); the flight record's page names its reason; --out - for
# standard output; the usage errors, and nothing ever written into the current folder.
# Usage: report.tests.sh BINARY
set -u
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"  # before any cd: check_lib.sh is beside
bin="$1"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
mkdir "$work/cwd" "$work/home" "$work/rec" "$work/pages"
cd "$work/cwd"
export HOME="$work/home"
export XDG_STATE_HOME="$work/state"

source "$here/check_lib.sh"
cwd_empty() { [ -z "$(ls -A "$work/cwd")" ]; }
py() { python3 -c "$@"; }

cat > "$work/mark.toml" <<'SCRIPT'
schema = 1
[[step]]
at_s = 0.0
action = "motion.arm"
[[step]]
at_s = 0.1
action = "motion.start"
[[step]]
at_s = 0.2
action = "record.mark"
args = ["<b>look</b> & \"see\""]
SCRIPT
# A lossy bus with a 10 ms feedback watchdog latches a fault within the first second (seed 2: at
# 0.33 s, after the mark).
run --headless --fast --gait sidewinding --script "$work/mark.toml" --duration 1 \
  --sim-drop 0.05 --seed 2 --stale-timeout 10 --record "$work/rec/run.csv"
check "the recorded run ends in its fault (exit 3)" test "$status" -eq 3
flight="$(find "$work/rec" -name 'flight-*.csv' | head -n 1)"
check "the fault left a flight record beside the recording" test -n "$flight"

run --report "$work/rec/run.csv" --out "$work/pages/run.html"
check "--report exits 0" test "$status" -eq 0
check "--report says where it wrote and how large" \
  contains "$out" "report: $work/pages/run.html ("
check "--report writes the page" test -s "$work/pages/run.html"
echo "the report of the recording: $(stat -c %s "$work/pages/run.html") bytes"
check "the page has the fault on the timeline at its time, every module's series, the mark" py '
import csv, sys, xml.etree.ElementTree as ET
rows = list(csv.DictReader(open(sys.argv[1], newline="")))
kinds = lambda r: [e.split(": ", 1)[0] for e in r["events"].split(" | ") if e]
faults = [float(r["t_s"]) for r in rows if "fault" in kinds(r)]
marks = [float(r["t_s"]) for r in rows if "mark" in kinds(r)]
assert len(faults) == 1 and len(marks) == 1, (faults, marks)
text = open(sys.argv[2], encoding="utf-8").read()
assert "<script" not in text.lower() and "http" not in text.lower()
root = ET.fromstring(text[text.index("<html"):])
cls = lambda e: (e.get("class") or "").split()
timeline = [e for e in root.iter("svg") if "timeline" in cls(e)]
assert len(timeline) == 1
timeline = timeline[0]
axis = [g for g in timeline.iter("g") if g.get("data-axis") == "x"][0]
ticks = [float(l.get("x1")) for l in axis.iter("line") if "tick" in cls(l)]
labels = [float(t.text) for t in axis.iter("text") if "tick-label" in cls(t)]
assert len(ticks) == len(labels) >= 2, (ticks, labels)
def x_of(t):
    return ticks[0] + (t - labels[0]) / (labels[-1] - labels[0]) * (ticks[-1] - ticks[0])
events = [g for g in timeline.iter("g") if "event" in cls(g)]
fault = [g for g in events if g.get("data-kind") == "fault"]
assert len(fault) == 1, len(fault)
fault = fault[0]
assert abs(float(fault.get("data-t_s")) - faults[0]) < 1e-6
assert abs(float(fault.find("line").get("x1")) - x_of(faults[0])) < 0.2
assert "no feedback from servo id" in fault.find("title").text
mark = [g for g in events if g.get("data-kind") == "mark"]
assert len(mark) == 1 and "<b>look</b> & \"see\"" in mark[0].find("title").text
assert abs(float(mark[0].find("line").get("x1")) - x_of(marks[0])) < 0.2
bands = [r for r in timeline.iter("rect") if "band" in cls(r)]
assert [b.get("data-state") for b in bands][-1] == "fault"
for m in range(16):
    for s in ["desired_deg", "present_deg", "current_ma", "temperature_c"]:
        paths = [p for p in root.iter("path")
                 if p.get("data-module") == str(m) and p.get("data-series") == s]
        assert len(paths) == 1 and paths[0].get("d").startswith("M"), (m, s)
assert len([p for p in root.iter("path") if p.get("data-series") == "trail"]) == 1
' "$work/rec/run.csv" "$work/pages/run.html"

run --report "$flight" --out "$work/pages/flight.html"
check "--report reads a flight record" test "$status" -eq 0
check "... and says it is one" contains "$out" "a flight record"
check "the flight record's page names the fault's reason" py '
import json, sys, xml.etree.ElementTree as ET
reason = json.load(open(sys.argv[1] + ".json"))["flight"]["reason"]
text = open(sys.argv[2], encoding="utf-8").read()
root = ET.fromstring(text[text.index("<html"):])
flight = [p for p in root.iter("p") if p.get("class") == "flight"]
assert len(flight) == 1 and reason in "".join(flight[0].itertext()), reason
' "$flight" "$work/pages/flight.html"

"$bin" --report "$work/rec/run.csv" --out - >"$work/stdout.html" 2>"$work/err"
status=$?
check "--out - writes the page to standard output" test "$status" -eq 0
check "... the page and nothing else" test "$(head -c 15 "$work/stdout.html")" = "<!DOCTYPE html>"
check "... the same page as into a file" cmp -s "$work/stdout.html" "$work/pages/run.html"
check "... and says so on the error stream" contains "$(cat "$work/err")" "report: standard output ("

# Usage errors: exit 2, a reason, nothing written.
run --report "$work/rec/run.csv"
check "--report without --out is a usage error" test "$status" -eq 2
check "... that asks for --out" contains "$err" "--report needs --out"
run --report "$work/rec/run.csv" --fit gaits/head_camera_scan.toml --out "$work/pages/x"
check "--report with --fit is a usage error" test "$status" -eq 2
run --report "$work/rec/run.csv" --replay "$work/rec/run.csv" --out "$work/pages/x"
check "--report with --replay is a usage error" test "$status" -eq 2
check "... that says so" contains "$err" "not with --replay"
sum="$(md5sum < "$work/rec/run.csv")"
run --report "$work/rec/run.csv" --out "$work/rec/run.csv"
check "--out the recording itself is refused (exit 2)" test "$status" -eq 2
check "... saying why" contains "$err" "is the recording"
check "... and the recording is untouched" test "$(md5sum < "$work/rec/run.csv")" = "$sum"
run --report "$work/rec/run.csv" --out "$work/rec/../rec/run.csv.json"
check "--out the recording's sidecar is refused (exit 2)" test "$status" -eq 2
ln -s "$work/rec/run.csv" "$work/pages/link.csv"
run --report "$work/rec/run.csv" --out "$work/pages/link.csv"
check "--out a link to the recording is refused (exit 2)" test "$status" -eq 2
check "... and the recording is untouched" test "$(md5sum < "$work/rec/run.csv")" = "$sum"
{ head -n 1 "$work/rec/run.csv"; sed -n 2p "$work/rec/run.csv"; sed -n 3p "$work/rec/run.csv" | sed 's/^[^,]*,/abc,/'; } >"$work/rec/bad.csv"
run --report "$work/rec/bad.csv" --out "$work/pages/bad.html"
check "a malformed recording exits 2" test "$status" -eq 2
check "... with its file:line:col" contains "$err" "$work/rec/bad.csv:3:1: error: "
check "... and writes no page" test ! -e "$work/pages/bad.html"
run --report "$work/rec/missing.csv" --out "$work/pages/missing.html"
check "a missing recording exits 2" test "$status" -eq 2
check "... naming it" contains "$err" "$work/rec/missing.csv: "
run --report "$work/rec/run.csv" --out "$work/nowhere/run.html"
check "an --out that cannot be written exits 1" test "$status" -eq 1
check "... naming it" contains "$err" "cannot write $work/nowhere/run.html"
check "--report writes nothing in the current folder" cwd_empty
finish
