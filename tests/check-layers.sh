#!/bin/sh
# check-layers.sh — the include graph of src/ has no arrow up: a file of a
# layer includes only files of its own layer or of the layers below it.
# The layers, bottom up: core nonlinear input api figures report cli.
set -u
cd "$(dirname "$0")/.."
order="core nonlinear input api figures report cli"
rank() { i=0; for l in $order; do [ "$l" = "$1" ] && { echo $i; return; }; i=$((i+1)); done; echo 99; }
bad=0
for f in src/*/*.[ch]; do
  layer=$(basename "$(dirname "$f")")
  r=$(rank "$layer")
  [ "$r" = 99 ] && { echo "check-layers: $f: folder '$layer' is not a layer"; bad=1; continue; }
  for inc in $(sed -n 's/^#include "\([a-z]*\)\/[^"]*"/\1/p' "$f"); do
    ri=$(rank "$inc")
    if [ "$ri" -gt "$r" ]; then
      echo "check-layers: $f ($layer) includes from $inc, a layer above it"; bad=1
    fi
  done
  if grep -n '^#include "[^/"]*"' "$f" >/dev/null; then
    echo "check-layers: $f: an include without its layer folder"; bad=1
  fi
done
[ -z "$(ls src/*.[ch] 2>/dev/null)" ] || { echo "check-layers: a source outside the layer folders"; bad=1; }
[ $bad -eq 0 ] && echo "check-layers: no include points up ($order)"
exit $bad
