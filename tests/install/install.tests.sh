#!/usr/bin/env bash
# An install into a temporary prefix runs from an empty folder with no source tree around: it
# finds its shipped files in PREFIX/share/snake-console, runs a headless dry run, checks every
# shipped file; the udev rule stays inside the prefix.
# Usage: install.tests.sh BUILD_DIR SOURCE_DIR VERSION
set -u
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
build="$1"
src="$2"
version="$3"
source "$here/sandbox.sh"

prefix="$work/prefix"
cmake --install "$build" --prefix "$prefix" >"$work/install.log" 2>&1
status=$?
check "cmake --install exits 0" test "$status" -eq 0
[ "$status" -eq 0 ] || cat "$work/install.log"
check "nothing is installed outside the prefix" \
  test -z "$(grep -E '^-- (Installing|Up-to-date):' "$work/install.log" | grep -v -- "-- [A-Za-z-]*: $prefix/")"
check "the udev rule is inside the prefix" test -f "$prefix/lib/udev/rules.d/60-snake-console.rules"
for f in bin/snake-console bin/snake-servo-sim share/man/man1/snake-console.1 \
  share/man/man1/snake-servo-sim.1 share/bash-completion/completions/snake-console \
  share/bash-completion/completions/snake-servo-sim; do
  check "$f is installed" test -f "$prefix/$f"
done
shipped=()
while IFS= read -r f; do shipped+=("$f"); done < <(cd "$src" && find gaits keymaps robots -name '*.toml' | sort)
check "the source tree ships files" test "${#shipped[@]}" -gt 10
for f in "${shipped[@]}"; do
  check "$f is installed in share/snake-console" cmp -s "$src/$f" "$prefix/share/snake-console/$f"
done

# From an empty folder, far from the source tree.
empty="$work/empty"
mkdir -p "$empty"
cd "$empty" || exit 1
bin="$prefix/bin/snake-console"

run --version
check "--version exits 0" test "$status" -eq 0
check "--version prints the version" contains "$out" "snake-console $version"
check "--version prints the source revision" contains "$out" "(revision "

run --list-gaits
check "--list-gaits exits 0" test "$status" -eq 0
# (The columns are aligned: any run of spaces between the words.)
check "--list-gaits says the gaits come from the installed share folder" \
  contains "$(tr -s ' ' <<<"$out")" "gaits from: shipped $prefix/share/snake-console/gaits"
check "--list-gaits names no source tree" not_contains "$out" "$src"
for f in "$src"/gaits/*.toml; do
  name="$(sed -n 's/^name *= *"\(.*\)".*/\1/p' "$f" | head -n 1)"
  check "--list-gaits lists the shipped $name" grep -qE "^$name +shipped" "$work/out"
done

run --headless --fast --duration 2
check "a headless dry run exits 0" test "$status" -eq 0
[ "$status" -eq 0 ] || echo "$err"
check "the dry run leaves the folder empty" test -z "$(ls -A "$empty")"

installed=()
while IFS= read -r f; do installed+=("$f"); done < <(find "$prefix/share/snake-console" -type f | sort)
run --check "${installed[@]}"
check "--check on every installed shipped file exits 0" test "$status" -eq 0
[ "$status" -eq 0 ] || echo "$out$err"
check "--check checked them all" test "$(grep -c ': ok (' "$work/out")" -eq "${#installed[@]}"

bin="$prefix/bin/snake-servo-sim"
run --help
check "snake-servo-sim --help exits 0" test "$status" -eq 0
check "snake-servo-sim --help shows its options" contains "$out" "--link"
run --version
check "snake-servo-sim --version prints the version and revision" \
  contains "$out" "snake-servo-sim $version (revision "
check "the folder is still empty" test -z "$(ls -A "$empty")"
finish
