#!/usr/bin/env bash
# The user's configuration and the file lookup from the command line: config.toml under the
# command line, its diagnostics, --print-config, the user's own gaits over the shipped ones, bare
# names for robots and keymaps, a bare --record, --version (issue 15).
# Usage: settings.tests.sh BINARY SOURCE_DIR
set -u
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
bin="$1"
src="$2"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
export HOME="$work/home" XDG_CONFIG_HOME="$work/config" XDG_STATE_HOME="$work/state"
mkdir -p "$HOME" "$work/run"
cd "$work/run"  # an empty folder: nothing may be written here
source "$here/check_lib.sh"
user="$XDG_CONFIG_HOME/snake-console"

run --version
check "--version names the version and the source revision" \
  bash -c '[[ "$0" =~ ^snake-console\ [0-9]+\.[0-9]+\.[0-9]+\ \(revision\ [0-9a-f]{7,}(-dirty)?\)$|\(revision\ unknown\)$ ]]' "$out"

# No config.toml: the defaults, and where files are looked up.
run --print-config
check "--print-config exits 0" test "$status" -eq 0
check "--print-config without config.toml says so" contains "$out" "then no config.toml"
check "--print-config: the default rate" contains "$out" "rate_hz          = 100"
check "--print-config: the robot found in the source tree" contains "$out" "$src/robots/snake16.toml (source)"

# A config.toml: its values are used, and said to be its.
mkdir -p "$user"
cat >"$user/config.toml" <<'TOML'
# the lab laptop
rate_hz = 50
keymap = "vim"
robot = "snake16"
recording_folder = "~/runs"
TOML
run --print-config
check "--print-config: rate from config.toml at its line:col" \
  bash -c 'grep -Eq "^rate_hz += 50 +# $1/config.toml:2:11$" <<<"$0"' "$out" "$user"
check "--print-config: the keymap by name, found" contains "$out" "$src/keymaps/vim.toml (source)"
check "--print-config: the recording folder from config.toml" contains "$out" "recording_folder = \"~/runs\""
run --headless --fast --duration 1
check "a run takes config.toml's rate" contains "$out$err" "at 50 Hz"
run --headless --fast --duration 1 --rate 20
check "the command line overrides config.toml" contains "$out$err" "at 20 Hz"
run --headless --fast --duration 1 --no-config
check "--no-config: the built-in default" contains "$out$err" "at 100 Hz"
printf 'rate_hz = 25\n' >"$work/other.toml"
run --headless --fast --duration 1 --config "$work/other.toml"
check "--config FILE instead of config.toml" contains "$out$err" "at 25 Hz"
run --no-config --config "$work/other.toml" --print-config
check "--no-config with --config is a usage error" test "$status" -eq 2

# A bare --record writes a new file in the recording folder (~ is the home folder).
run --headless --fast --duration 1 --gait rolling --record
check "a bare --record exits 0" test "$status" -eq 0
recorded=$(ls "$HOME/runs"/*-rolling.csv 2>/dev/null | head -n 1)
check "a bare --record writes HOME/runs/TIME-rolling.csv" test -s "$recorded"
check "the summary names the file" contains "$out$err" "recorded to $recorded"

# A port in config.toml: the real servos, unless the run says it is a dry run.
printf 'port = "%s/no-such-adapter"\n' "$work" >"$user/config.toml"
run --headless --duration 1
check "config.toml's port is used: the run fails on the missing adapter" test "$status" -ne 0
check "... naming it" contains "$err$out" "$work/no-such-adapter"
run --headless --fast --duration 1
check "--fast is a dry run even with a port in config.toml" test "$status" -eq 0
run --headless --duration 1 --dry-run
check "--dry-run: simulated servos despite config.toml's port" contains "$out$err" "DRY RUN"
run --print-config --dry-run
check "--print-config says why the port is not used" contains "$out" "not used: --dry-run"
run --dry-run --port /dev/ttyUSB0 --headless
check "--dry-run with --port is a usage error" test "$status" -eq 2

# A config.toml with mistakes: every one at file:line:col, and nothing runs.
cat >"$user/config.toml" <<'TOML'
rate_hz = inf
baud = 1234567
rat_hz = 3
port = 7
TOML
run --headless --fast --duration 1 --record "$work/bad.csv"
check "a bad config.toml exits 2" test "$status" -eq 2
check "... non-finite rate at 1:11" contains "$err" "$user/config.toml:1:11: error:"
check "... unsupported baud at 2:8" contains "$err" "$user/config.toml:2:8: error: 'baud'"
check "... unknown key with a suggestion" contains "$err" "$user/config.toml:3:1: error: unknown key 'rat_hz' in the top level (did you mean 'rate_hz'?)"
check "... a port that is not a string" contains "$err" "$user/config.toml:4:8: error: 'port'"
check "... and the way out" contains "$err" "--no-config"
check "nothing ran: no recording" test ! -e "$work/bad.csv"
run --check "$user/config.toml"
check "--check config.toml: exit 2 with the same diagnostics" contains "$err" "$user/config.toml:2:8: error: 'baud'"
run --no-config --headless --fast --duration 1
check "--no-config runs despite a bad config.toml" test "$status" -eq 0
printf 'keymap = "vim"\n' >"$user/config.toml"
run --check "$user/config.toml"
check "--check config.toml: ok, as a user configuration" contains "$out" "ok (user configuration"
rm "$user/config.toml"

# The user's own gaits: merged with the shipped ones, the user's winning by name.
mkdir -p "$user/gaits"
sed 's/^description = "/description = "MY OWN /' "$src/gaits/sidewinding.toml" >"$user/gaits/sidewinding.toml"
sed 's/^name = .*/name = "lab_wave"/' "$src/gaits/rolling.toml" >"$user/gaits/lab_wave.toml"
run --list-gaits
check "--list-gaits: the user's sidewinding, marked user" bash -c 'grep -Eq "^sidewinding +user +MY OWN" <<<"$0"' "$out"
check "--list-gaits: the user's new gait" bash -c 'grep -Eq "^lab_wave +user " <<<"$0"' "$out"
check "--list-gaits: shipped gaits still there" bash -c 'grep -Eq "^rolling +source " <<<"$0"' "$out"
check "--list-gaits: the folders read" contains "$out" "gaits from: user     $user/gaits"
check "--list-gaits: what was hidden" contains "$out" "overridden: user sidewinding ($user/gaits/sidewinding.toml) hides source"
run --describe-gait sidewinding
check "--describe-gait: the user's file" contains "$out" "$user/gaits/sidewinding.toml"
run --headless --fast --duration 1 --gait lab_wave
check "the user's gait runs" test "$status" -eq 0
run --gaits "$src/gaits" --list-gaits
check "--gaits DIR alone: no user gaits" not_contains "$out" "lab_wave"
printf 'name = \n' >"$user/gaits/broken.toml"
run --list-gaits
check "a broken user gait is an error at its line" contains "$err" "$user/gaits/broken.toml:1:"
check "... exit 2" test "$status" -eq 2
rm "$user/gaits/broken.toml"

# Robots and keymaps by name; the user's own keymap.
run --list-robots
check "--list-robots: snake32" bash -c 'grep -Eq "^snake32 +source +.*robots/snake32.toml$" <<<"$0"' "$out"
mkdir -p "$user/keymaps" && cp "$src/keymaps/vim.toml" "$user/keymaps/lab.toml"
run --list-keymaps
check "--list-keymaps: the user's lab keymap" bash -c 'grep -Eq "^lab +user +" <<<"$0"' "$out"
check "--list-keymaps: the shipped vim" bash -c 'grep -Eq "^vim +source +" <<<"$0"' "$out"
run --robot snake32 --headless --fast --duration 1
check "--robot NAME runs that profile" contains "$out$err" "32 simulated servos"
run --robot snake99 --headless --fast --duration 1
check "--robot with no such profile exits 2" test "$status" -eq 2
check "... listing the known ones" contains "$err" "known: snake16 snake32"

check "nothing was written to the folder the runs started in" test -z "$(ls -A "$work/run")"
finish
