#!/usr/bin/env bash
# The man pages and --help cannot drift: every long option of `PROGRAM --help` is in its page,
# every option a page names exists (an option after "snake-console " or "snake-servo-sim " is
# checked against that program); the pages render without warnings.
# Usage: man.tests.sh SNAKE_CONSOLE SNAKE_SERVO_SIM MAN_DIR
set -u
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
console="$1"
sim="$2"
man_dir="$3"
source "$here/sandbox.sh"
cd "$work" || exit 1

help_options() {  # help_options PROGRAM: its long options, one a line
  "$1" --help | grep -oE '^  (-[a-zA-Z],)?--[a-z0-9-]+' | sed -E 's/^ +(-[a-zA-Z],)?//' | sort -u
}
help_options "$console" >"$work/snake-console.options"
help_options "$sim" >"$work/snake-servo-sim.options"
check "snake-console --help lists options" test "$(wc -l <"$work/snake-console.options")" -gt 40
check "snake-servo-sim --help lists options" test "$(wc -l <"$work/snake-servo-sim.options")" -gt 10

for program in snake-console snake-servo-sim; do
  page="$man_dir/$program.1"
  check "$program.1 was written" test -s "$page"
  [ -s "$page" ] || continue
  # In roff a hyphen is \- : the page's options as the reader sees them.
  sed 's/\\-/-/g' "$page" >"$work/page"
  while IFS= read -r option; do
    check "$program.1 documents $option" grep -qE -- "\\\\fB$option\\\\fR" "$work/page"
  done <"$work/$program.options"
  # Every option the page names, with the program it belongs to when one is named before it.
  grep -oE -- '(snake-console |snake-servo-sim )?--[a-z0-9][a-z0-9-]*' "$work/page" | sort -u |
    while read -r owner option; do
      [ -n "$option" ] || { option="$owner"; owner="$program"; }
      if ! grep -qxF -- "$option" "$work/$owner.options"; then
        echo "$program.1 names $option, which $owner --help does not have"
      fi
    done >"$work/unknown"
  check "every option $program.1 names exists" test ! -s "$work/unknown"
  cat "$work/unknown"
  for section in NAME SYNOPSIS DESCRIPTION OPTIONS FILES "EXIT STATUS"; do
    check "$program.1 has $section" grep -qE "^\\.SH \"?$section\"?$" "$page"
  done
  # Rendered as man renders it on an 80 and a 120 column terminal, and for print.
  for args in "-Tutf8 -rLL=78n" "-Tutf8 -rLL=118n" ""; do
    # shellcheck disable=SC2086
    groff -man -ww -z $args "$page" >"$work/groff" 2>&1
    check "$program.1 renders without warnings (groff $args)" test ! -s "$work/groff"
    cat "$work/groff"
  done
done

page="$man_dir/snake-console.1"
for section in KEYMAP ENVIRONMENT SAFETY; do
  check "snake-console.1 has $section" grep -qE "^\\.SH $section$" "$page"
done
for variable in XDG_CONFIG_HOME XDG_STATE_HOME NO_COLOR SDL_GAMECONTROLLERCONFIG SNAKE_NO_KITTY; do
  check "snake-console.1 explains $variable" grep -qx ".B $variable" "$page"
done
check "snake-console.1 describes config.toml" grep -q 'config.toml' "$page"
for status in 0 1 2 3; do
  check "snake-console.1 explains exit status $status" grep -qx ".B $status" "$page"
done
# The keymap section is the default keymap's: its stop, arm and quit keys with their actions.
check "KEYMAP has the stop on space" grep -qA1 '^.B "space"$' "$page"
check "KEYMAP's space is motion.estop" test "$(grep -A1 '^.B "space"$' "$page" | tail -n 1 | cut -d: -f1)" = 'motion.estop'
check "KEYMAP's a is motion.arm" test "$(grep -A1 '^.B "a"$' "$page" | tail -n 1 | cut -d: -f1)" = 'motion.arm'
check "KEYMAP's q is app.quit" test "$(grep -A1 '^.B "q"$' "$page" | tail -n 1 | cut -d: -f1)" = 'app.quit'
finish
