#!/usr/bin/env bash
# The .deb that CPack makes of the test build: its file list (the udev rule under /lib, the man
# pages, the completion, the binaries, every shipped file) and Depends from dpkg-shlibdeps.
# Usage: deb.tests.sh BUILD_DIR SOURCE_DIR VERSION
set -u
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
build="$1"
src="$2"
version="$3"
source "$here/sandbox.sh"
cd "$work" || exit 1

cpack -G DEB --config "$build/CPackConfig.cmake" -B "$work/deb" >"$work/cpack.log" 2>&1
status=$?
check "cpack -G DEB exits 0" test "$status" -eq 0
[ "$status" -eq 0 ] || cat "$work/cpack.log"
debs=("$work"/deb/*.deb)
check "cpack made one .deb" test "${#debs[@]}" -eq 1 -a -f "${debs[0]}"
deb="${debs[0]}"
check "the .deb is named after the package and version" \
  test "$(basename "$deb")" = "snake-console_${version}_$(dpkg --print-architecture).deb"

dpkg-deb -c "$deb" | awk '{print $NF}' >"$work/list"
has() { grep -qxF "$1" "$work/list"; }
check "the udev rule is under ./lib/udev/rules.d" has ./lib/udev/rules.d/60-snake-console.rules
for f in ./usr/bin/snake-console ./usr/bin/snake-servo-sim ./usr/share/man/man1/snake-console.1 \
  ./usr/share/man/man1/snake-servo-sim.1 ./usr/share/bash-completion/completions/snake-console \
  ./usr/share/bash-completion/completions/snake-servo-sim; do
  check "the .deb has $f" has "$f"
done
check "nothing is outside /usr and /lib/udev" \
  test -z "$(grep -vE '^\./(usr/.*|lib/|lib/udev/|lib/udev/rules\.d/.*)?$' "$work/list")"
count=0
while IFS= read -r f; do
  check "the .deb has the shipped $f" has "./usr/share/snake-console/$f"
  count=$((count + 1))
done < <(cd "$src" && find gaits keymaps robots -name '*.toml' | sort)
check "the source tree ships files" test "$count" -gt 10

rule="$(dpkg-deb --fsys-tarfile "$deb" | tar -xOf - ./lib/udev/rules.d/60-snake-console.rules)"
check "the rule sets the FTDI latency timer to 1 ms" contains "$rule" 'ATTR{latency_timer}="1"'
check "the rule is for FTDI adapters" contains "$rule" 'ATTRS{idVendor}=="0403"'
check "the rule gives the tty to dialout" contains "$rule" 'GROUP="dialout", MODE="0660"'

check "the package is snake-console" test "$(dpkg-deb -f "$deb" Package)" = snake-console
check "the package has the project's version" test "$(dpkg-deb -f "$deb" Version)" = "$version"
depends="$(dpkg-deb -f "$deb" Depends)"
check "Depends is not empty" test -n "$depends"
for lib in libserialport0 libncursesw6 libc6; do
  check "Depends names $lib" contains "$depends" "$lib"
done
check "the package has a section" test -n "$(dpkg-deb -f "$deb" Section)"
check "the package has a maintainer" test -n "$(dpkg-deb -f "$deb" Maintainer)"
finish
