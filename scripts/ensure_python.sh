#!/usr/bin/env bash
# Make sure that the base Python ($1, default python3) can create a virtual
# environment and build a C extension (venv + ensurepip, Python.h), and that
# there is a C compiler. When something is missing and we are root on a
# Debian-like system, install it with apt-get; otherwise say what to install.
set -u
PY=${1:-python3}
missing() {
    local m=""
    command -v "$PY" >/dev/null 2>&1 || { echo "python3 python3-venv python3-dev"; return; }
    "$PY" -c 'import ensurepip, venv' >/dev/null 2>&1 || m="$m python3-venv"
    "$PY" -c 'import os, sys, sysconfig; sys.exit(not os.path.exists(os.path.join(sysconfig.get_paths()["include"], "Python.h")))' \
        >/dev/null 2>&1 || m="$m python3-dev"
    command -v "${CC:-cc}" >/dev/null 2>&1 || m="$m gcc"
    echo $m
}
need=$(missing)
[ -z "$need" ] && exit 0
if [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null 2>&1; then
    echo "expwave: installing $need with apt-get" >&2
    (apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq $need) >/dev/null
    need=$(missing)
    [ -z "$need" ] && exit 0
    echo "expwave: still missing after apt-get: $need (is $PY Debian's python3?)" >&2
    exit 1
fi
echo "expwave: $PY cannot create a virtual environment and build the extension." >&2
echo "         Install as root: apt-get install $need   (Debian/Ubuntu; on Fedora:" >&2
echo "         python3-devel gcc), or activate a virtual environment of your own." >&2
exit 1
