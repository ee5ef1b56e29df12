#!/usr/bin/env bash
# Make sure the GSL development files are present; install them with apt-get
# when we are root on a Debian-like system, otherwise say what to install.
set -u
if command -v gsl-config >/dev/null 2>&1 || pkg-config --exists gsl 2>/dev/null; then
    exit 0
fi
if [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null 2>&1; then
    echo "expwave: GSL not found; installing libgsl-dev with apt-get" >&2
    if (apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq libgsl-dev) >/dev/null; then
        command -v gsl-config >/dev/null 2>&1 && exit 0
    fi
    echo "expwave: 'apt-get install libgsl-dev' failed; install GSL (>= 2.5) by hand" >&2
    exit 1
fi
echo "expwave: GSL not found. Install it as root: apt-get install libgsl-dev (Debian/Ubuntu)," >&2
echo "         dnf install gsl-devel (Fedora) or brew install gsl (macOS), then run make again." >&2
exit 1
