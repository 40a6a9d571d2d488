#!/bin/sh
# run.sh SECONDS FUZZER... — run each libFuzzer harness of tests/fuzz/ for
# SECONDS seconds on its corpus in build/fuzz/corpus/<name>, seeded from the
# real files (the committed figure definitions and reports, the shared
# records, which are read where they are and copied only into build/).  A
# crash leaves its input in build/fuzz/crash-<name>-* and fails the run:
# make it a regression test.
set -u
secs=$1; shift
records=${RFBI_RECORDS:-../shared/data/records}
mkdir -p build/fuzz/corpus
fail=0
for f in "$@"; do
  name=${f#fuzz_}
  c=build/fuzz/corpus/$name
  mkdir -p "$c"
  case $name in
    config) cp tests/fuzz/seeds/config/* "$c"/ ;;
    figdef) cp figures/*.ini "$c"/ ;;
    record) for r in "$records"/*.AT2; do { printf '\001'; cat "$r"; } > "$c/$(basename "$r")"; done
            for r in "$records"/*.dat "$records"/*.txt; do { printf '\000'; cat "$r"; } > "$c/$(basename "$r")"; done ;;
    tmpl)   cp tests/fuzz/seeds/tmpl/* "$c"/ ;;
    tmplrange) cp tests/fuzz/seeds/tmplrange/* tests/fuzz/seeds/tmpl/* "$c"/ ;;
    number|gnuplot|api) cp tests/fuzz/seeds/"$name"/* "$c"/ ;;
    figdiff) for d in report/figures/fig2.dat report/figures/fig9a.dat; do
               { cat "$d"; printf '\000'; cat "$d"; } > "$c/$(basename "$d")"; done
             cp report/figures/fig1.png "$c"/ ;;
  esac
  # the regression inputs of this harness run first, with the corpus
  for r in tests/fuzz/regress/"$name"-*; do [ -e "$r" ] && cp "$r" "$c"/; done
  echo "fuzz: $f for $secs s"
  if ! ./build/fuzz/"$f" -max_total_time="$secs" -max_len=65536 -timeout=20 -rss_limit_mb=2048 \
        -print_final_stats=1 -artifact_prefix=build/fuzz/crash-"$name"- "$c" \
        > build/fuzz/"$f".log 2>&1; then
    echo "fuzz: $f FOUND A CRASH (build/fuzz/$f.log):"; tail -30 build/fuzz/"$f".log; fail=1
  else
    grep -E '^stat::number_of_executed_units|^stat::peak_rss_mb' build/fuzz/"$f".log | tr '\n' ' '
    echo
  fi
done
exit $fail
