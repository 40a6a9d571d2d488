#!/bin/sh
# test-mpi.sh RFBI RFBI_MPI — build/rfbi-mpi under mpirun -np 1, 2 and 3
# gives, byte for byte, what the threaded build/rfbi gives: a sweep grid
# (with the linearization's facts), a single configuration, a Monte Carlo
# ensemble in every format; bad input is exit 2 with one line, once; a
# command that is not split (psd) runs once.
set -u
rfbi=$1; mpi=$2
run=${MPIRUN:-mpirun --oversubscribe}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0
check() { # name, then the rfbi arguments
  name=$1; shift
  "$rfbi" "$@" > "$tmp/want" 2>/dev/null; want_rc=$?
  for np in 1 2 3; do
    $run -np $np "$mpi" "$@" > "$tmp/got" 2> "$tmp/err"; rc=$?
    if [ $rc -ne $want_rc ] || ! cmp -s "$tmp/want" "$tmp/got"; then
      echo "test-mpi: $name on $np processes: exit $rc (want $want_rc), output differs"
      head -5 "$tmp/err"; fail=1
    fi
  done
}
check "a sweep grid" sigma Ts=0.1:2:0.05 mu=0.02:0.1:0.04 --format csv
check "a sweep, json" sigma xi_b=0.02:0.4:0.01 Ts=0.5 --format json
check "one configuration" sigma mu=0.05
check "a Monte Carlo ensemble" montecarlo mu=0.05 samples=25 duration=4 --format json
check "a Monte Carlo ensemble, csv" montecarlo base=fixed samples=11 duration=3 --format csv
check "a command not split" psd points=11
check "a numerical failure" montecarlo base=fixed xi=0 samples=10 duration=2
# hostile values (issue #27): the same exit and the same one line as rfbi,
# or the same answer, on 2 processes
hostile() {
  "$rfbi" "$@" > "$tmp/want" 2> "$tmp/wanterr"; want_rc=$?
  $run -np 2 "$mpi" "$@" > "$tmp/got" 2> "$tmp/err"; rc=$?
  want_line=$(grep '^rfbi: ' "$tmp/wanterr" | tail -1)
  if [ $rc -ne $want_rc ] || ! cmp -s "$tmp/want" "$tmp/got" ||
     [ "$(sort -u "$tmp/err" | grep -c '^rfbi: ')" != "$(grep -c '^rfbi: ' "$tmp/wanterr")" ] ||
     { [ -n "$want_line" ] && ! grep -qxF "$want_line" "$tmp/err"; }; then
    echo "test-mpi: hostile '$*': exit $rc (want $want_rc), or another answer or message:"
    cat "$tmp/wanterr" "$tmp/err" | head -6; fail=1
  fi
}
hostile sigma Ts=1e999
hostile sigma mu=5e-324
hostile sigma Tb=3e5
hostile sigma base=fixed mu=0.05
hostile sigma samples=20
hostile sigma xi=1e-12 xi_b=0 xi_e=1e-12
hostile sigma mu=0.1517204 --format csv
hostile sigma mu=1e-300 --format csv
hostile sigma Tb=1:2000:100
hostile montecarlo mu=0.05 samples=10 duration=2 column=3
# bad input: exit 2 and exactly one line of message on 3 processes
$run -np 3 "$mpi" sigma Ts=abc > "$tmp/got" 2> "$tmp/err"; rc=$?
if [ $rc -ne 2 ] || [ "$(grep -c "key 'Ts'" "$tmp/err")" -ne 1 ] || [ -s "$tmp/got" ]; then
  echo "test-mpi: bad input on 3 processes: exit $rc, messages:"; cat "$tmp/err"; fail=1
fi
[ $fail -eq 0 ] && echo "test-mpi: rfbi-mpi on 1, 2 and 3 processes gives build/rfbi's output"
exit $fail
