#!/usr/bin/env bash
# The Raspberry Pi's server (`make dist-arm64`): cablebot for aarch64-unknown-linux-gnu with the Phidget backend,
# built by Debian sid's rustc in the sid root (scripts/arm64-toolchain.sh makes it, once), linked by Debian's
# aarch64-linux-gnu-gcc against bookworm's arm64 C library (the sysroot) and Phidgets' arm64 libphidget22, then
# staged for cargo-deb with the files `make build` made for every machine:
#
#   BUILD/target/aarch64-unknown-linux-gnu/release/cablebot   cargo's build (its symbols kept)
#   BUILD/stage/aarch64-unknown-linux-gnu/release/            what the package takes (cargo-deb's CARGO_TARGET_DIR):
#       cablebot            stripped as cargo-deb strips the amd64 one (--strip-unneeded, no .comment, no .note)
#       libphidget22.so.0   the arm64 library, where the binary's RUNPATH finds it beside itself (server/build.rs)
#       hash.txt            the bundle's hash list, HASH_TXT (`make build`'s: the site is the same for every machine)
#
# The workspace is mounted read-only in the sid root at its own path (the same paths as on the host); crates come
# from crates.io through the root's cargo (its registry in the root, kept), exactly at Cargo.lock (--locked), over
# the host's network with the host's certificates (/etc/ssl/certs mounted read-only: a machine whose HTTPS goes
# through a proxy of its own trusts that proxy's certificate there, as this build machine does) and its proxy
# variables, if any.
# Then the staged binary's symbol versions are checked against the sysroot (scripts/check-arm64-binary.sh).
# Use: scripts/arm64-build.sh BUILD HASH_TXT
set -euo pipefail
HERE=$(cd "$(dirname "$0")" && pwd)
ROOT=$(cd "$HERE/.." && pwd)
# shellcheck source=scripts/arm64-common.sh
. "$HERE/arm64-common.sh"

[ $# -eq 2 ] || die "usage: $0 BUILD HASH_TXT"
mkdir -p "$1"
BUILD=$(cd "$1" && pwd)
HASH_TXT=$2
[ -s "$HASH_TXT" ] || die "no $HASH_TXT: make build first (the site and its hash list)"
need_root "the arm64 build" dist-arm64

"$HERE/arm64-toolchain.sh" "$BUILD"
SID=$BUILD/sid-root
SYSROOT=$BUILD/sysroot
LIB=$BUILD/libphidget22
TARGET=$BUILD/target
STAGE=$BUILD/stage/$ARM64_TRIPLE/release
mkdir -p "$TARGET" "$STAGE"
cp /etc/resolv.conf "$SID/etc/resolv.conf" # crates.io, by the host's resolver

# The sysroot for the link (rustc passes the flag to the linker, the cross gcc) and for C code built by crates (ring's
# assembly and C, with bookworm's headers). RUSTFLAGS for the target joins .cargo/config.toml's (`erase_components`).
PROXY=()
for name in http_proxy https_proxy no_proxy HTTP_PROXY HTTPS_PROXY NO_PROXY; do
    [ -z "${!name:-}" ] || PROXY+=("$name=${!name}")
done
in_sid() {
    in_root "$SID" --ro "$ROOT" --rw "$TARGET" --ro "$SYSROOT" --ro "$LIB" --ro /etc/ssl/certs -- env -i \
        PATH=/usr/bin:/bin HOME=/root TERM="${TERM:-dumb}" "${PROXY[@]}" \
        CARGO_TARGET_DIR="$TARGET" \
        CARGO_TARGET_AARCH64_UNKNOWN_LINUX_GNU_LINKER=aarch64-linux-gnu-gcc \
        CARGO_TARGET_AARCH64_UNKNOWN_LINUX_GNU_RUSTFLAGS="-Clink-arg=--sysroot=$SYSROOT" \
        CC_aarch64_unknown_linux_gnu=aarch64-linux-gnu-gcc \
        AR_aarch64_unknown_linux_gnu=aarch64-linux-gnu-ar \
        CFLAGS_aarch64_unknown_linux_gnu="--sysroot=$SYSROOT" \
        PHIDGET_ROOT="$LIB" \
        sh -c 'cd "$1" && shift && exec "$@"' in_sid "$ROOT" "$@"
}

start=$(now)
say "cargo build --release --target $ARM64_TRIPLE --features phidget ($(in_sid rustc --version))"
in_sid cargo build --release --locked -p cablebot --bin cablebot --features phidget --target "$ARM64_TRIPLE"
say "built in $(since "$start")"

BIN=$TARGET/$ARM64_TRIPLE/release/cablebot
in_sid aarch64-linux-gnu-strip --strip-unneeded --remove-section=.comment --remove-section=.note \
    -o "$TARGET/cablebot.stripped" "$BIN"
mv "$TARGET/cablebot.stripped" "$STAGE/cablebot"
cp -L "$LIB/libphidget22.so.0" "$STAGE/libphidget22.so.0"
cp "$HASH_TXT" "$STAGE/hash.txt"
say "staged in $STAGE: cablebot $(stat -c %s "$BIN") B, stripped $(stat -c %s "$STAGE/cablebot") B"

"$HERE/check-arm64-binary.sh" "$STAGE/cablebot" "$STAGE/libphidget22.so.0" "$SYSROOT"
