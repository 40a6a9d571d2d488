#!/bin/sh
# Install the Debian packages rfbi needs that this machine lacks.
# As root: apt-get installs them.  Otherwise: print the exact command, exit 1.
# Usage: .ci/deps.sh PACKAGE...   (the Makefile passes its package list)
# Fast path: when DEPS_PKGCONFIG (pkg-config modules), DEPS_TOOLS (commands)
# and DEPS_FILES (files) are all present, nothing is queried.
set -eu
if [ -n "${DEPS_PKGCONFIG:-}${DEPS_TOOLS:-}" ]; then
    ok=1
    command -v pkg-config >/dev/null 2>&1 && pkg-config --exists ${DEPS_PKGCONFIG:-} 2>/dev/null || ok=0
    for t in ${DEPS_TOOLS:-}; do command -v "$t" >/dev/null 2>&1 || { ok=0; break; }; done
    for f in ${DEPS_FILES:-}; do [ -e "$f" ] || { ok=0; break; }; done
    [ "$ok" -eq 1 ] && exit 0
fi
missing=""
for p in "$@"; do
    if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
        missing="$missing $p"
    fi
done
[ -z "$missing" ] && exit 0
if [ "$(id -u)" -eq 0 ]; then
    echo "deps: installing$missing" >&2
    export DEBIAN_FRONTEND=noninteractive
    apt-get update -qq >&2
    apt-get install -y -qq --no-install-recommends $missing >&2
else
    echo "deps: missing Debian packages:$missing" >&2
    echo "deps: run:  sudo apt-get install -y$missing" >&2
    exit 1
fi
