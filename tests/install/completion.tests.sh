#!/usr/bin/env bash
# Bash completion: the file sourced in plain bash (no bash-completion package), its completion
# functions called as bash calls them, COMPREPLY checked: options, gaits, keymaps, robots, ports,
# files, --end.
# Usage: completion.tests.sh SNAKE_CONSOLE SNAKE_SERVO_SIM COMPLETION_FILE SOURCE_DIR
set -u
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
console="$1"
sim="$2"
completion="$3"
src="$4"
source "$here/sandbox.sh"
cd "$work" || exit 1
# shellcheck disable=SC1090
source "$completion"

# complete_line FUNCTION WORD...: COMPREPLY for the command line WORD... with the cursor at the
# end of the last word, one word a line in $reply.
complete_line() {
  local function="$1"
  shift
  COMP_WORDS=("$@")
  COMP_CWORD=$(($# - 1))
  COMP_LINE="$*"
  COMP_POINT=${#COMP_LINE}
  COMPREPLY=()
  "$function"
  reply="$(printf '%s\n' "${COMPREPLY[@]}")"
}
has() { grep -qxF -- "$1" <<<"$reply"; }
only() { [ "$reply" = "$1" ]; }

check "the completion registers snake-console" test "$(complete -p snake-console)" = "complete -F _snake_console snake-console"
check "the completion registers snake-servo-sim" test "$(complete -p snake-servo-sim)" = "complete -F _snake_servo_sim snake-servo-sim"

complete_line _snake_console "$console" --desc
check "--desc completes to --describe-gait" only --describe-gait
complete_line _snake_console "$console" -
check "- offers --headless" has --headless
check "- offers --help" has --help
while IFS= read -r option; do
  has "$option" || echo "missing: $option"
done < <("$console" --help | grep -oE '^  (-[a-zA-Z],)?--[a-z0-9-]+' | sed -E 's/^ +(-[a-zA-Z],)?//') >"$work/missing"
check "- offers every option of --help" test ! -s "$work/missing"
cat "$work/missing"

complete_line _snake_console "$console" --gait side
check "--gait side completes to sidewinding" only sidewinding
complete_line _snake_console "$console" --gait = side  # as bash splits --gait=side
check "--gait=side completes to sidewinding" only sidewinding
complete_line _snake_console "$console" --describe-gait hel
check "--describe-gait hel completes to helix_rolling" only helix_rolling
complete_line _snake_console "$console" --gait ""
check "--gait offers the sequences too" has stairs
check "--gait offers no 'gaits from:' line" not_contains "$reply" "gaits"
complete_line _snake_console "$console" --evaluate ro
check "--evaluate ro completes to rolling and rotate_in_place" only $'rolling\nrotate_in_place'
complete_line _snake_console "$console" --evaluate sidewinding roll
check "--evaluate takes several gaits" only rolling
complete_line _snake_console "$console" --evaluate sidewinding --cs
check "an option after --evaluate's gaits" only --csv

# A gait folder given with --gaits is the one listed.
mkdir -p "$work/mygaits"
sed 's/^name *= *".*"/name = "my_wave"/' "$src/gaits/sidewinding.toml" >"$work/mygaits/my_wave.toml"
complete_line _snake_console "$console" --gaits "$work/mygaits" --gait my
check "--gait after --gaits DIR lists that folder's gaits" only my_wave

complete_line _snake_console "$console" --keymap v
check "--keymap v completes to vim" only vim
complete_line _snake_console "$console" --robot snake3
check "--robot snake3 completes to snake32" only snake32
complete_line _snake_console "$console" --end h
check "--end h completes to hold" only hold
complete_line _snake_console "$console" --end ""
check "--end offers hold and disarm" only $'hold\ndisarm'

complete_line _snake_console "$console" --port ""
expected="$("$console" --list-ports 2>/dev/null | awk '$1 ~ /^\/dev\// {print $1}')"
for p in $expected /dev/ttyUSB* /dev/ttyACM*; do
  [ -e "$p" ] || continue
  check "--port offers $p" has "$p"
done
check "--port offers only /dev paths" test -z "$(grep -v '^/dev/' <<<"$reply" | grep .)"

touch "$work/run.csv" "$work/other.txt"
mkdir -p "$work/recordings"
complete_line _snake_console "$console" --record ru
check "--record ru completes the file run.csv" only run.csv
for option in --script --check --replay --report --play-recording --out --terrain --controller-db \
  --fit --config; do
  complete_line _snake_console "$console" "$option" oth
  check "$option completes file names" only other.txt
done
complete_line _snake_console "$console" --check run.csv ot
check "--check takes several files" only other.txt
complete_line _snake_console "$console" --gaits rec
check "--gaits completes folders" only recordings
complete_line _snake_console "$console" --gaits ru
check "--gaits offers no files" only ""

complete_line _snake_servo_sim "$sim" --li
check "snake-servo-sim --li completes to --link" only --link
complete_line _snake_servo_sim "$sim" -
check "snake-servo-sim - offers --unplug-after" has --unplug-after
check "snake-servo-sim - offers none of snake-console's own" not_contains "$reply" "--headless"
complete_line _snake_servo_sim "$sim" --robot snake1
check "snake-servo-sim --robot snake1 completes to snake16" only snake16
finish
