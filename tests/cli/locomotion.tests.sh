#!/usr/bin/env bash
# The dry run's body on the ground from the command line: --evaluate's table and CSV (where each
# gait goes, by robust ratios, never exact numbers), its usage errors, terrain files and the
# --sim-* heat knobs at the edge, and the recording's x_m, y_m, heading_deg and contact_N.
# Usage: locomotion.tests.sh BINARY SOURCE_DIR
set -u
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"  # before any cd: check_lib.sh is beside
bin="$1"
src="$2"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
cd "$work"
export XDG_STATE_HOME="$work/state"
cp -r "$src/gaits" gaits
cp -r "$src/robots" robots

source "$here/check_lib.sh"
# py EXPRESSION-FILE CSV: true when the python check over the CSV's rows (a dict per gait, floats
# where they parse) holds; prints the rows when it does not.
ratio() {  # ratio CSV PYTHON-CONDITION (r = the row of the one gait, as floats)
  python3 - "$1" "$2" <<'PY'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
def num(v):
    try: return float(v)
    except ValueError: return v
r = {k: num(v) for k, v in rows[0].items()}
ok = eval(sys.argv[2])
if not ok: print("  ", sys.argv[2], "with", r)
sys.exit(0 if ok else 1)
PY
}
evaluate() {  # evaluate NAME GAIT ARGS...: the CSV of one gait in $work/NAME.csv
  local name="$1"; shift
  "$bin" --evaluate "$@" --csv >"$work/$name.csv" 2>"$work/$name.err"
}

evaluate linear linear_progression
check "--evaluate linear progression: forward" \
  ratio "$work/linear.csv" "r['along_m'] > 0.1 and abs(r['across_m']) < 0.3 * r['along_m']"
evaluate side sidewinding
check "--evaluate sidewinding: sideways, |across| > 3 |along|" \
  ratio "$work/side.csv" "abs(r['across_m']) > 0.2 and abs(r['across_m']) > 3 * abs(r['along_m'])"
evaluate side_minus sidewinding --set lateral.phase_deg=-45
python3 - "$work/side.csv" "$work/side_minus.csv" <<'PY'
import csv, sys
a = float(next(csv.DictReader(open(sys.argv[1])))["across_m"])
b = float(next(csv.DictReader(open(sys.argv[2])))["across_m"])
sys.exit(0 if a * b < 0 and abs(b) > 0.2 else 1)
PY
check "... and the other way when --set flips the lateral phase" test $? -eq 0
evaluate rolling rolling
check "--evaluate rolling: sideways" \
  ratio "$work/rolling.csv" "abs(r['across_m']) > 0.2 and abs(r['across_m']) > 2 * abs(r['along_m'])"
evaluate rotate rotate_in_place
check "--evaluate rotate in place: turns > 90 deg, moves < 0.3 m" \
  ratio "$work/rotate.csv" \
  "abs(r['heading_change_deg']) > 90 and (r['along_m']**2 + r['across_m']**2) ** 0.5 < 0.3"
check "... every run ended running" \
  ratio "$work/rotate.csv" "r['ended'] == 'running'"

# Slithering needs anisotropic friction (Hu et al. 2009): a terrain file gives it.
cat >"$work/scales.toml" <<'TOML'
schema = 1
kind = "terrain"
name = "scales"
description = "directional scales: slides along, grips across"
friction_along = 0.3
friction_across = 0.9
TOML
evaluate slither_iso slithering
evaluate slither_scales slithering --terrain "$work/scales.toml"
python3 - "$work/slither_iso.csv" "$work/slither_scales.csv" <<'PY'
import csv, sys
iso = next(csv.DictReader(open(sys.argv[1])))
ani = next(csv.DictReader(open(sys.argv[2])))
a = float(ani["along_m"]); i = float(iso["along_m"])
ok = a > 0.1 and abs(i) < 0.5 * a
if not ok: print("   isotropic", i, "anisotropic", a)
sys.exit(0 if ok else 1)
PY
check "--evaluate slithering moves forward only with anisotropic friction (--terrain)" test $? -eq 0

run --evaluate sidewinding linear_progression --duration 4
check "--evaluate prints a table for several gaits" test "$status" -eq 0
check "... a header" contains "$out" "along m"
check "... one row each" test "$(grep -c -e '^sidewinding ' -e '^linear_progression ' "$work/out")" -eq 2
check "... the cost of transport and the hottest module" contains "$out" "hottest C"
run --evaluate sidewinding --duration 2 --seed 7 --csv
first="$out"
run --evaluate sidewinding --duration 2 --seed 7 --csv
check "--evaluate is deterministic for a seed" test "$first" = "$out"

run --evaluate no_such_gait
check "--evaluate of an unknown gait is a usage error" test "$status" -eq 2
check "... naming it" contains "$err" "no_such_gait"
run --evaluate stairs
check "--evaluate refuses a sequence (it waits at gates)" test "$status" -eq 2
check "... saying why" contains "$err" "sequence"
run --evaluate sidewinding --set lateral.nonsense=3
check "--evaluate --set with an unknown parameter is a usage error" test "$status" -eq 2
run --csv
check "--csv without --evaluate is a usage error" test "$status" -eq 2
run --evaluate --port /dev/null
check "--evaluate with --port is a usage error" test "$status" -eq 2
for bad in nan inf -1 1001; do
  run --headless --duration 0.1 --fast --sim-heat-scale "$bad"
  check "--sim-heat-scale $bad is a usage error" test "$status" -eq 2
done
run --headless --duration 0.1 --fast --sim-ambient-c nan
check "--sim-ambient-c nan is a usage error" test "$status" -eq 2

# Rehearsing the thermal chain: with the heating sped up, the modules that lift the body warm
# past the console's warning (derating) and stop limits within seconds.
run --headless --fast --gait sidewinding --duration 30 --sim-heat-scale 300
check "--sim-heat-scale: a loaded module warms to the warning: the gait derates" \
  contains "$err" "derating the gait"
check "... and to the stop limit: the console stops before the firmware cuts torque" \
  contains "$err" "stopping before the firmware cuts torque"
run --headless --fast --gait sidewinding --duration 30
check "... at the real heating rate 30 s of sidewinding derates nothing" \
  test -z "$(grep -e derating -e 'stopping before' "$work/err")"

# A terrain file with a mistake: path:line:col, nothing runs.
sed 's/friction_across = 0.9/friction_acros = 0.9/' "$work/scales.toml" >"$work/typo.toml"
run --headless --duration 0.1 --fast --terrain "$work/typo.toml"
check "a bad terrain file stops the run with a usage error" test "$status" -eq 2
check "... at path:line:col" contains "$err" "$work/typo.toml:6:"
run --headless --duration 0.1 --terrain "$work/scales.toml" --port /dev/null
check "--terrain with real servos is a usage error" test "$status" -eq 2

# The recording of a dry run has the body's place; one without the model has not.
run --headless --fast --duration 3 --gait sidewinding --record "$work/side_run.csv"
check "a dry run with --record exits 0" test "$status" -eq 0
python3 - "$work/side_run.csv" <<'PY'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
cols = rows[0].keys()
ok = all(c in cols for c in ("x_m", "y_m", "heading_deg", "contact_0", "contact_15"))
ys = [float(r["y_m"]) for r in rows if r["y_m"]]
ok = ok and len(ys) > 0.9 * len(rows) and abs(ys[-1] - ys[0]) > 0.02
ok = ok and all(r["contact_3"] in ("0", "1") for r in rows)
sys.exit(0 if ok else 1)
PY
check "... with x_m, y_m, heading_deg and contact_N, and the body moves sideways" test $? -eq 0
run --headless --fast --duration 0.5 --sim-no-locomotion --record "$work/bare.csv"
check "--sim-no-locomotion: no world columns" test -z "$(head -1 "$work/bare.csv" | grep x_m)"

check "nothing was written into the folder the runs started from but what was asked" \
  test -z "$(ls -A "$work" | grep -v -e '^gaits$' -e '^robots$' -e '^out$' -e '^err$' -e '^state$' \
    -e '\.csv$' -e '\.err$' -e '\.json$' -e 'scales.toml' -e 'typo.toml')"

finish
