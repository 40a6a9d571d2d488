#!/bin/sh
# test-install.sh — make install into a scratch DESTDIR, then the C example
# built against the installed files alone (pkg-config --cflags --libs rfbi,
# the shared library), run and compared with `rfbi sigma --format csv` to
# the last printed digit; the installed rfbi runs; the Python binding's
# tests pass against the installed files; a record named from / is found
# in the installed share/rfbi/records (make install RECORDS=); make uninstall removes every
# installed file.
set -eu
dest=$(mktemp -d)
trap 'rm -rf "$dest"' EXIT
prefix=/usr/local
records=${RFBI_RECORDS:-../shared/data/records}
make --no-print-directory -s install DESTDIR="$dest" PREFIX="$prefix" RECORDS="$records" >/dev/null
root=$dest$prefix
export PKG_CONFIG_PATH="$root/lib/pkgconfig"
flags=$(pkg-config --define-variable=prefix="$root" --cflags --libs rfbi)
cc -std=c11 -Wall -Wextra -Wpedantic -Werror examples/sigma.c $flags -o "$dest/sigma"
# the shared library is the one linked (not the static one)
readelf -d "$dest/sigma" | grep -q 'librfbi.so.0' || { echo "test-install: not linked to librfbi.so.0"; exit 1; }
for keys in "" "Ts=0.8 mu=0.04" "base=fixed N=3 xi=0.05" "mu_norm=0.9 h=3.5 scale=2"; do
  LD_LIBRARY_PATH="$root/lib" "$dest/sigma" $keys > "$dest/got"
  "$root/bin/rfbi" sigma $keys --format csv > "$dest/want"
  cmp -s "$dest/got" "$dest/want" || { echo "test-install: the example differs for '$keys'"; diff "$dest/want" "$dest/got" | head; exit 1; }
done
"$root/bin/rfbi" --version | grep -q '^rfbi ' || { echo "test-install: the installed rfbi does not run"; exit 1; }
# the installed rfbi finds a record by name from any folder, with no
# environment: in the prefix's share/rfbi/records that RECORDS= filled
(cd / && env -u RFBI_RECORDS "$root/bin/rfbi" timehist record=elcentro-1940-NS.AT2 >/dev/null) ||
  { echo "test-install: the installed rfbi does not find its installed records"; exit 1; }
# the installed rfbi draws Fig. 1 through the rfbi-fig1 installed beside it
"$root/bin/rfbi" fig1 --out "$dest/fig" 2>/dev/null && [ -s "$dest/fig/fig1.png" ] && [ -s "$dest/fig/fig1.pdf" ] ||
  { echo "test-install: the installed rfbi fig1 does not draw"; exit 1; }
# the Python binding against the installed library and program
if command -v python3 >/dev/null 2>&1; then
  RFBI_LIB="$root/lib/librfbi.so.0" RFBI_BIN="$root/bin/rfbi" \
    python3 -m unittest discover -s python -p 'test_*.py' -q 2>&1 | tail -3
  RFBI_LIB="$root/lib/librfbi.so.0" RFBI_BIN="$root/bin/rfbi" \
    python3 -m unittest discover -s python -p 'test_*.py' -q >/dev/null 2>&1 || \
    { echo "test-install: the Python tests fail against the installed files"; exit 1; }
fi
make --no-print-directory -s uninstall DESTDIR="$dest" PREFIX="$prefix" >/dev/null
left=$(find "$root" -type f -o -type l | head -3)
[ -z "$left" ] || { echo "test-install: make uninstall left $left"; exit 1; }
echo "test-install: installed, the example built with pkg-config matches rfbi sigma, uninstalled"
