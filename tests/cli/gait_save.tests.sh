#!/usr/bin/env bash
# A tuned gait, saved as gait.save saves it, passes --check and replays the tuned run: the
# recording of a headless run with --set and the recording of a run of the saved file have the
# same goal angles, tick by tick.
# Usage: gait_save.tests.sh BINARY SAVE_DRIVER SOURCE_DIR
set -u
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"  # before any cd: check_lib.sh is beside
bin="$1"
driver="$2"
src="$3"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
cd "$work"
cp -r "$src/gaits" gaits

source "$here/check_lib.sh"

# same_goals A.csv B.csv: both have rows, as many, and every goal_deg_N equal to 4 decimals.
same_goals() {
  awk -F, '
    FNR == 1 { file++; for (i = 1; i <= NF; i++) if ($i ~ /^goal_deg_/) cols[file, ++n[file]] = i; next }
    file == 1 { rows1++; for (k = 1; k <= n[1]; k++) a[FNR, k] = $(cols[1, k]); next }
    { rows2++
      for (k = 1; k <= n[2]; k++) {
        d = a[FNR, k] - $(cols[2, k]); if (d < 0) d = -d
        if (d >= 0.00005) { print "tick row " FNR " goal " k ": " a[FNR, k] " vs " $(cols[2, k]); bad++ }
        if (a[FNR, k] > 1 || a[FNR, k] < -1) moved++
      } }
    END { exit !(n[1] == 16 && n[2] == 16 && rows1 > 100 && rows1 == rows2 && bad == 0 && moved > 0) }
  ' "$1" "$2"
}

# try GAIT PATH=VALUE...: the tuned run, the save, --check, the replay, the comparison.
try() {
  local gait="$1"; shift
  local sets=()
  for s in "$@"; do sets+=(--set "$s"); done
  "$bin" --gaits gaits --headless --fast --gait "$gait" "${sets[@]}" --duration 4 \
    --record "$gait-A.csv" >/dev/null 2>"$gait-A.err"
  check "$gait: the tuned run exits 0" test $? -eq 0
  "$driver" "gaits/$gait.toml" "$@" >"$gait-save.out"
  check "$gait: the save succeeds" test $? -eq 0
  check "$gait: the save lists the changes" test "$(grep -c -- ' -> ' "$gait-save.out")" -eq $#
  check "$gait: the file is NAME-tuned.toml" test -f "gaits/$gait-tuned.toml"
  local out
  out="$("$bin" --gaits gaits --check "gaits/$gait-tuned.toml" 2>&1)"
  check "$gait: --check passes the saved file" test $? -eq 0
  check "$gait: --check says it is a gait" contains "$out" "ok (gait)"
  "$bin" --gaits gaits --headless --fast --gait "${gait}_tuned" --duration 4 \
    --record "$gait-B.csv" >/dev/null 2>"$gait-B.err"
  check "$gait: the saved gait runs" test $? -eq 0
  check "$gait: the saved gait reproduces the tuned angles" same_goals "$gait-A.csv" "$gait-B.csv"
  check "$gait: the original is unchanged" cmp -s "gaits/$gait.toml" "$src/gaits/$gait.toml"
}

try sidewinding lateral.amplitude_deg=35.3 lateral.phase_deg=52.5 vertical.amplitude_deg=27
try slithering lateral.amplitude_deg=33.1 lateral.amplitude_scale_head=0.55 vertical.phase_deg=12.5
try corner_bend corner_bend.angle_deg=45 corner_bend.modules_per_cycle=1.15 vertical.amplitude_deg=30.7
try rotate_in_place lateral.phase_deg=40 lateral.offset_scale_tail=0.3

list="$("$bin" --gaits gaits --list-gaits 2>&1)"
check "the folder lists the original and the tuned gait" contains "$list" "sidewinding_tuned"

# Never overwritten without the second press.
cp gaits/sidewinding-tuned.toml before.toml
"$driver" gaits/sidewinding.toml lateral.amplitude_deg=20 >exists.out
check "a second save without overwrite says Exists" test $? -eq 1
check "the message says so" contains "$(cat exists.out)" "exists"
check "the existing file is unchanged" cmp -s before.toml gaits/sidewinding-tuned.toml
"$driver" gaits/sidewinding.toml --overwrite lateral.amplitude_deg=20 >/dev/null
check "with overwrite it is replaced" test $? -eq 0
check "the replaced file has the new value" grep -qx "amplitude_deg = 20.0" gaits/sidewinding-tuned.toml
check "no temporary file is left" test -z "$(find gaits -name '.*')"

echo "gait save: $passed passed, $failed failed"
test "$failed" -eq 0
