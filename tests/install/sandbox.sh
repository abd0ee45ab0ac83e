# What the install tests share, sourced after `here` is set: a temporary folder removed at exit,
# the home and XDG folders inside it (a test never reads or writes the user's own), and the
# counted checks of tests/cli/check_lib.sh.
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
export HOME="$work/home" XDG_CONFIG_HOME="$work/config" XDG_STATE_HOME="$work/state"
mkdir -p "$HOME"
# shellcheck source=../cli/check_lib.sh
source "$here/../cli/check_lib.sh"
