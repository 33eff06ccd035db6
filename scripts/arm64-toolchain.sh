#!/usr/bin/env bash
# What the Raspberry Pi's server is built with (`make dist-arm64`), made once in BUILD and reused afterwards (each
# part is made in PART.tmp and renamed when complete, so an interrupted run starts that part over):
#
#   BUILD/sid-root      Debian sid (amd64) by debootstrap: sid's rustc and cargo, the arm64 libstd-rust-dev of that
#                       very version (the standard library compiled for aarch64; Debian 12's is Rust 1.63's, and
#                       rustup's server is out of reach here), gcc for the build scripts and Debian's cross linker
#                       aarch64-linux-gnu-gcc. The workspace's rust-version must not be newer than that rustc
#                       (cargo refuses to build it otherwise).
#   BUILD/sysroot       Debian bookworm's arm64 C library, unpacked (libc6, libc6-dev, libgcc-s1, libusb-1.0-0 and
#                       what they need): the server is linked against it, so it needs no symbol newer than
#                       bookworm's glibc 2.36 (Raspberry Pi OS 12), where sid's own C library is 2.4x.
#   BUILD/libphidget22  Phidgets' libphidget22 for aarch64, from their PyPI wheel phidget22 (manylinux_2_28_aarch64),
#                       the version the amd64 package ships (phidget-double/install-real-libphidget22.sh).
#   BUILD/debs          debootstrap's cache of bookworm arm64 packages (the install test's root takes them too).
#
# Needs root, debootstrap (installed when missing) and python3 with pip. Prints the versions it has.
# Use: scripts/arm64-toolchain.sh BUILD
set -euo pipefail
HERE=$(cd "$(dirname "$0")" && pwd)
# shellcheck source=scripts/arm64-common.sh
. "$HERE/arm64-common.sh"

[ $# -eq 1 ] || die "usage: $0 BUILD"
mkdir -p "$1"
BUILD=$(cd "$1" && pwd)
need_root "the arm64 toolchain" dist-arm64
need_host_packages debootstrap:debootstrap

# ---- the sid root: the compiler ----
SID=$BUILD/sid-root
if [ ! -e "$SID/.cablebot-ready" ]; then
    start=$(now)
    say "making the Debian sid root (rustc, cargo, libstd-rust-dev:arm64, the cross gcc) in $SID"
    rm -rf "$SID.tmp"
    mkdir -p "$SID.tmp"
    debootstrap --variant=minbase --include=ca-certificates sid "$SID.tmp" "$DEBIAN_MIRROR" >"$SID.log" 2>&1 \
        || { tail -n 20 "$SID.log" >&2; die "debootstrap of sid failed (log: $SID.log)"; }
    sid() { in_root "$SID.tmp" -- env -i PATH=/usr/sbin:/usr/bin:/sbin:/bin DEBIAN_FRONTEND=noninteractive "$@"; }
    cp /etc/resolv.conf "$SID.tmp/etc/resolv.conf"
    sid dpkg --add-architecture arm64
    if ! sid apt-get update -qq 2>>"$SID.log"; then
        # A mirror that serves a frozen copy of the archive (this build machine's does) has a Release file past
        # its Valid-Until date: apt refuses it, debootstrap did not. Taken once, for this root only, saying so.
        say "apt-get update refused the mirror's sid Release file (expired: $(grep -o 'invalid since [^)]*' "$SID.log" | tail -n1)); taking it with Acquire::Check-Valid-Until=false in this root"
        echo 'Acquire::Check-Valid-Until "false";' >"$SID.tmp/etc/apt/apt.conf.d/99cablebot-frozen-mirror"
        sid apt-get update -qq
    fi
    sid apt-get install -y -qq --no-install-recommends rustc cargo libstd-rust-dev:arm64 gcc gcc-aarch64-linux-gnu \
        >>"$SID.log" 2>&1 || { tail -n 20 "$SID.log" >&2; die "apt-get install in the sid root failed (log: $SID.log)"; }
    sid apt-get clean
    # What it holds, for the log and for arm64-build.sh's report.
    sid dpkg-query -W -f='${binary:Package} ${Version}\n' rustc cargo libstd-rust-dev:arm64 gcc-aarch64-linux-gnu \
        >"$SID.tmp/.cablebot-ready"
    mv "$SID.tmp" "$SID"
    say "sid root made in $(since "$start")"
fi

# ---- bookworm's arm64 C library: what the server links against ----
SYSROOT=$BUILD/sysroot
if [ ! -e "$SYSROOT/.cablebot-ready" ]; then
    start=$(now)
    say "unpacking bookworm's arm64 C library (the sysroot) in $SYSROOT"
    rm -rf "$SYSROOT.tmp"
    mkdir -p "$SYSROOT.tmp"
    debootstrap_arm64 "$SYSROOT.tmp" "$BUILD/debs" --include=libc6-dev,libusb-1.0-0
    # The first stage unpacked only the essential packages: every package it downloaded, unpacked (no script runs:
    # only the files are wanted).
    while read -r _ deb; do
        dpkg-deb -x "$SYSROOT.tmp$deb" "$SYSROOT.tmp"
    done <"$SYSROOT.tmp/debootstrap/debpaths"
    for package in libc6 libc6-dev libgcc-s1 libusb-1.0-0; do
        deb=$(sed -n "s|^$package ||p" "$SYSROOT.tmp/debootstrap/debpaths")
        echo "$package $(dpkg-deb -f "$SYSROOT.tmp$deb" Version)"
    done >"$SYSROOT.tmp/.cablebot-ready"
    rm -f "$SYSROOT.tmp"/var/cache/apt/archives/*.deb
    mv "$SYSROOT.tmp" "$SYSROOT"
    mv "$SYSROOT.tmp.log" "$SYSROOT.log"
    say "sysroot made in $(since "$start")"
fi

# ---- libphidget22 for aarch64 ----
LIB=$BUILD/libphidget22
VERSION=$(sed -n 's/^VERSION=//p' "$HERE/../phidget-double/install-real-libphidget22.sh")
[ -n "$VERSION" ] || die "no VERSION= in phidget-double/install-real-libphidget22.sh"
if [ "$(cat "$LIB/VERSION" 2>/dev/null)" != "$VERSION" ] || [ ! -e "$LIB/libphidget22.so.0" ]; then
    say "libphidget22 $VERSION for aarch64 from PyPI's phidget22 wheel"
    TMP=$(mktemp -d)
    trap 'rm -rf "$TMP"' EXIT
    python3 -m pip download --quiet --disable-pip-version-check --no-deps --only-binary=:all: \
        --platform manylinux_2_28_aarch64 --dest "$TMP" "phidget22==$VERSION"
    python3 - "$TMP"/phidget22-*-manylinux_2_28_aarch64.whl "$TMP/x" <<'PY'
import sys, zipfile
with zipfile.ZipFile(sys.argv[1]) as z:
    z.extract("Phidget22/.libs/libphidget22.so", sys.argv[2])
PY
    readelf -h "$TMP/x/Phidget22/.libs/libphidget22.so" | grep -q 'Machine: *AArch64' || die "the wheel's library is not aarch64"
    rm -rf "$LIB"
    mkdir -p "$LIB"
    cp "$TMP/x/Phidget22/.libs/libphidget22.so" "$LIB/libphidget22.so"
    ln -s libphidget22.so "$LIB/libphidget22.so.0"
    echo "$VERSION" >"$LIB/VERSION"
fi

say "toolchain: $(tr '\n' ' ' <"$SID/.cablebot-ready")"
say "sysroot: $(tr '\n' ' ' <"$SYSROOT/.cablebot-ready")"
say "libphidget22 $(cat "$LIB/VERSION") (aarch64)"
