#!/usr/bin/env bash
# Does the Raspberry Pi's server run on bookworm (Raspberry Pi OS 12), not only where it was built? From the ELF
# alone (readelf, any machine's): an aarch64 executable for /lib/ld-linux-aarch64.so.1, its RUNPATH the package's
# library folder then its own, and every symbol version it needs (GLIBC_2.xx from libc.so.6, GCC_x from
# libgcc_s.so.1, …) defined by bookworm's library of that name in SYSROOT (the build's sysroot, or a bookworm
# arm64 root), or by LIBPHIDGET22; the same for LIBPHIDGET22. GLIBC_ at most 2.36, bookworm's. Prints what each
# needs. Run by scripts/arm64-build.sh on the staged binary and by scripts/test-install-arm64.sh on the installed one.
# Use: scripts/check-arm64-binary.sh BINARY LIBPHIDGET22 SYSROOT
set -euo pipefail

[ $# -eq 3 ] || { echo "usage: $0 BINARY LIBPHIDGET22 SYSROOT" >&2; exit 2; }
BIN=$1
PHIDGET=$2
SYSROOT=$3
MAX_GLIBC=2.36
fail() {
    echo "arm64 binary check FAILED: $*" >&2
    exit 1
}

readelf -h "$BIN" | grep -q 'Machine: *AArch64' || fail "$BIN is not an aarch64 program"
readelf -l "$BIN" | grep -q '\[Requesting program interpreter: /lib/ld-linux-aarch64.so.1\]' \
    || fail "$BIN does not ask for /lib/ld-linux-aarch64.so.1"
readelf -d "$BIN" | grep -q 'Library runpath: \[/usr/lib/cablebot:\$ORIGIN\]' \
    || fail "$BIN's RUNPATH is not /usr/lib/cablebot:\$ORIGIN (server/build.rs): $(readelf -d "$BIN" | grep -i path)"
readelf -d "$BIN" | grep -q 'Shared library: \[libphidget22.so.0\]' || fail "$BIN does not link libphidget22 (no phidget feature?)"

# "FILE VERSION" for each version an ELF needs; the versions a library defines.
needs() { readelf -V -W "$1" | awk '/File: / { for (i = 1; i <= NF; i++) if ($i == "File:") f = $(i + 1) } /Name: / && f { for (i = 1; i <= NF; i++) if ($i == "Name:") print f, $(i + 1) }'; }
defines() { readelf -V -W "$1" | awk '/Version definition/ { d = 1 } /Version needs/ { d = 0 } d && /Name: / { for (i = 1; i <= NF; i++) if ($i == "Name:") print $(i + 1) }'; }
library() { # FILE: its path, libphidget22's or in bookworm's folders
    local d
    [ "$1" != libphidget22.so.0 ] || { echo "$PHIDGET"; return 0; }
    for d in "$SYSROOT/usr/lib/aarch64-linux-gnu" "$SYSROOT/lib/aarch64-linux-gnu" "$SYSROOT/usr/lib" "$SYSROOT/lib"; do
        [ -e "$d/$1" ] && { echo "$d/$1"; return 0; }
    done
    return 1
}

check() {
    local elf=$1 file version path
    echo "$(basename "$elf") needs:"
    needs "$elf" | sort -k1,1 -k2,2V | awk '{ v[$1] = v[$1] " " $2 } END { for (f in v) printf "  %-22s%s\n", f, v[f] }' | sort
    while read -r file version; do
        path=$(library "$file") || fail "$(basename "$elf") needs $file, which bookworm's arm64 libraries do not have"
        defines "$path" | grep -qx "$version" || fail "$(basename "$elf") needs $version of $file, which bookworm's does not define"
    done < <(needs "$elf")
}
check "$BIN"
check "$PHIDGET"

newest=$( (needs "$BIN"; needs "$PHIDGET") | sed -n 's/^libc\.so\.6 GLIBC_//p' | sort -V | tail -n1)
[ -n "$newest" ] || fail "no GLIBC_ version needed at all (not a glibc program?)"
[ "$(printf '%s\n%s\n' "$newest" "$MAX_GLIBC" | sort -V | tail -n1)" = "$MAX_GLIBC" ] \
    || fail "GLIBC_$newest is needed, bookworm has $MAX_GLIBC"
echo "arm64 binary check: the newest glibc symbol version needed is GLIBC_$newest (bookworm: $MAX_GLIBC); every version needed is bookworm's"
