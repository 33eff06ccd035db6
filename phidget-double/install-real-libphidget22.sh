#!/usr/bin/env bash
# Install the real libphidget22 (from the PyPI wheel `phidget22`, manylinux x86_64) into DEST:
#   DEST/libphidget22.so.<ver>, DEST/libphidget22.so.0 -> it, DEST/libphidget22.so -> it.
# Also makes sure Debian's libusb-1.0-0, which it needs, is installed.
# The wheel's version is pinned: the Debian package ships this library (packaging/copyright names the version).
# Idempotent: does nothing when DEST already has the library of that version and libusb is there.
# Use: PHIDGET_ROOT=DEST cargo build ...; LD_LIBRARY_PATH=DEST ./the-binary
set -euo pipefail

if [ $# -ne 1 ]; then
    echo "usage: $0 DEST" >&2
    exit 2
fi
DEST=$1
VERSION=1.26.20260821

have_libusb() {
    dpkg-query -W -f='${Status}' libusb-1.0-0 2>/dev/null | grep -q 'install ok installed'
}

if ! have_libusb; then
    echo "installing libusb-1.0-0 (needed by libphidget22)"
    SUDO=""
    [ "$(id -u)" -eq 0 ] || SUDO=sudo
    $SUDO apt-get update -qq
    $SUDO env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq libusb-1.0-0
fi

if [ -e "$DEST/libphidget22.so.0" ] && [ -e "$DEST/libphidget22.so" ] \
    && [ "$(cat "$DEST/VERSION" 2>/dev/null)" = "$VERSION" ]; then
    exit 0
fi

PY=$(command -v python3 || true)
if [ -z "$PY" ]; then
    echo "python3 with pip is needed to download the phidget22 wheel" >&2
    exit 1
fi

TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
"$PY" -m pip download --quiet --no-deps --only-binary=:all: --dest "$TMP" "phidget22==$VERSION"
WHEEL=$(ls "$TMP"/phidget22-*.whl | head -n1)
"$PY" - "$WHEEL" "$TMP/x" <<'PY'
import sys, zipfile
with zipfile.ZipFile(sys.argv[1]) as z:
    for n in z.namelist():
        if n.startswith("Phidget22/.libs/libphidget22.so"):
            z.extract(n, sys.argv[2])
PY
mkdir -p "$DEST"
# The wheel ships the real file (possibly with a version suffix); copy it once and point both names at it.
REAL=$(ls "$TMP"/x/Phidget22/.libs/libphidget22.so* | sort | tail -n1)
NAME=$(basename "$REAL")
cp "$REAL" "$DEST/$NAME"
[ "$NAME" = libphidget22.so.0 ] || ln -sfn "$NAME" "$DEST/libphidget22.so.0"
[ "$NAME" = libphidget22.so ] || ln -sfn "$NAME" "$DEST/libphidget22.so"
echo "$VERSION" >"$DEST/VERSION"
echo "libphidget22 $VERSION installed in $DEST ($NAME)"
