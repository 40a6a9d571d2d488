#!/bin/sh
# test-openblas.sh RFBI RFBI_OPENBLAS — the default build holds the reference
# BLAS and LAPACK (linked statically from their own folders) even where
# OpenBLAS is the system's default libblas.so.3 and libblas.a (make openblas
# installs it so), build/openblas/rfbi loads OpenBLAS, and the two agree where the BLAS matters: tall buildings
# (the modal route's dense solve above order 64, the Schur route's dgees and
# dtrsyl3), small ones and the xi_e solve.  Tolerance: 1e-8 relative on every
# sigma; the two builds round their products differently, the outputs formed
# with cancellation (the base's absolute acceleration) magnify that, and the
# largest difference measured is 4.1e-9 (ab, N = 100, Ts = 0.5 s); every
# other output agrees to 1e-10.
set -u
ref=$1; opt=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0
libs() { ldd "$1" | awk '/libblas\.so\.3|liblapack\.so\.3|openblas/ {print $3}'; }
# the default build links the reference archives statically (Makefile,
# RFBI_LIBS): it loads no BLAS or LAPACK at all, holds none of OpenBLAS's own
# symbols, and does hold the reference dgemm_ and dgees_
for l in $(libs "$ref"); do
  echo "test-openblas: $ref loads $l; the default build links the reference BLAS and LAPACK statically"
  fail=1
done
if nm "$ref" | grep -qi 'openblas\|gotoblas'; then
  echo "test-openblas: $ref holds OpenBLAS symbols"; fail=1
fi
for s in dgemm_ dgees_; do
  nm "$ref" | grep -q " T $s\$" || { echo "test-openblas: $ref does not define $s"; fail=1; }
done
for l in $(libs "$opt"); do
  case "$l" in
    */openblas*) ;;
    *) echo "test-openblas: $opt loads $l, not OpenBLAS"; fail=1 ;;
  esac
done
for args in "N=100" "N=60 damping=story" "N=200 Ts=10" "damping=story Ts=2" "mu=0.05" \
            "N=30 mu=0.03" "base=fixed N=80"; do
  # shellcheck disable=SC2086
  "$ref" sigma $args --format csv > "$tmp/a" && "$opt" sigma $args --format csv > "$tmp/b" || {
    echo "test-openblas: rfbi sigma $args failed"; fail=1; continue; }
  if ! awk -F, -v args="$args" 'NR == FNR { if (FNR > 1) want[$1] = $2; next }
      FNR > 1 { d = $2 - want[$1]; if (d < 0) d = -d; w = want[$1] < 0 ? -want[$1] : want[$1];
        if (!($1 in want) || d > 1e-8 * w) { printf "test-openblas: %s: %s is %s, reference %s\n",
          args, $1, $2, want[$1]; bad = 1 } n++ }
      END { if (n < 20) { printf "test-openblas: %s: %d rows\n", args, n; bad = 1 } exit bad }' \
      "$tmp/a" "$tmp/b"; then
    fail=1
  fi
done
[ $fail -eq 0 ] && echo "test-openblas: the default build on the reference BLAS, build/openblas/rfbi on OpenBLAS, agreeing to 1e-8"
exit $fail
