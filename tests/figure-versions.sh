#!/bin/sh
# figure-versions.sh — the tools that draw the figures, as Debian packages:
# gnuplot, cairo and the one font.  update-figures records it beside the
# baseline (report/figures/VERSIONS); check-figures warns when this
# machine's differ.
dpkg-query -W -f='${Package} ${Version}\n' gnuplot-nox libcairo2 fonts-dejavu-core 2>/dev/null ||
    echo "(not a Debian machine: the versions are unknown)"
