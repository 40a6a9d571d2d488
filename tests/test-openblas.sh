#!/bin/sh
# test-openblas.sh RFBI RFBI_OPENBLAS — the default build loads the reference
# BLAS and LAPACK from their own folders even where OpenBLAS is the system's
# default libblas.so.3 (make openblas installs it so), build/openblas/rfbi
# loads OpenBLAS, and the two agree where the BLAS matters: tall buildings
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
libs() { ldd "$1" | awk '/libblas\.so\.3|liblapack\.so\.3/ {print $3}'; }
for l in $(libs "$ref"); do
  case "$l" in
    */blas/libblas.so.3|*/lapack/liblapack.so.3) ;;
    *) echo "test-openblas: $ref loads $l, not the reference library"; fail=1 ;;
  esac
done
[ "$(libs "$ref" | wc -l)" -eq 2 ] || { echo "test-openblas: $ref: no BLAS and LAPACK found"; fail=1; }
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
