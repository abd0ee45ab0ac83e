# What the tmux end-to-end scripts share, sourced after they set `bin` and `work`: a tmux server
# per session, the screen, keys, waits, counted checks. The caller sets its own EXIT trap
# (tmux_ kill-server, rm -rf "$work").
# Each session gets its own tmux server: a server that is shutting down refuses new sessions.
sessions=0
socket="snake-tui-test-$$-0"
tmux_() { tmux -L "$socket" "$@"; }

passed=0
failed=0
check() {
  local name="$1"; shift
  if "$@"; then passed=$((passed + 1)); else failed=$((failed + 1)); echo "FAILED: $name"; fi
}
screen() { tmux_ capture-pane -p -t console; }
contains() { [[ "$1" == *"$2"* ]]; }
keys() { tmux_ send-keys -t console "$@"; }
# on_screen TEXT / word_on_screen WORD: now, without waiting (a word: DISARMED is not ARMED).
on_screen() { screen | grep -qF -- "$1"; }
word_on_screen() { screen | grep -qw -- "$1"; }
not_on_screen() { ! screen | grep -qF -- "$1"; }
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
    "TERM=${TERM_FOR_TEST:-xterm-256color} ${ENV_FOR_TEST:-} $bin $* 2>$work/stderr; echo \$? > $work/status; sleep 30"
  tmux_ set-option -t console status off >/dev/null
}
# wait_word WORD [SECONDS]: until the screen shows WORD as a word.
wait_word() {
  local deadline=$((SECONDS + ${2:-10}))
  while [ $SECONDS -lt $deadline ]; do
    screen 2>/dev/null | grep -qw -- "$1" && return 0
    sleep 0.1
  done
  echo "--- screen while waiting for the word '$1':"; screen 2>/dev/null
  return 1
}
# csv_column NAME FILE: that column's values, one a line.
csv_column() {
  awk -F, -v name="$1" 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == name) c = i; next }
                         c { print $c }' "$2"
}
exited() {
  local deadline=$((SECONDS + ${1:-10}))
  while [ $SECONDS -lt $deadline ]; do [ -s "$work/status" ] && return 0; sleep 0.1; done
  return 1
}

