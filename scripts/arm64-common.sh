# shellcheck shell=bash
# What the Raspberry Pi (arm64) scripts share: sourced by arm64-toolchain.sh, arm64-build.sh and
# test-install-arm64.sh, never run. Everything they make lives in one build folder (BUILD, `make`'s
# $(CARGO_TARGET_DIR)/arm64), nothing of the host's own toolchain changes.

# shellcheck disable=SC2034 # used by the scripts that source this one
ARM64_TRIPLE=aarch64-unknown-linux-gnu
# Debian's archive, for the sid root (the compiler) and bookworm's arm64 packages (the C library linked against,
# the test's root).
DEBIAN_MIRROR=${DEBIAN_MIRROR:-http://deb.debian.org/debian}

say() { echo "arm64: $*"; }
die() {
    echo "arm64: $*" >&2
    exit 1
}

need_root() {
    [ "$(id -u)" -eq 0 ] || die "$1 needs root (debootstrap and chroot): run it as root, e.g. sudo make $2"
}

# Debian's tools the scripts run on the host, installed when missing (bookworm has them all).
need_host_packages() {
    local missing=() pair
    for pair in "$@"; do # command:package
        command -v "${pair%%:*}" >/dev/null || missing+=("${pair#*:}")
    done
    [ ${#missing[@]} -eq 0 ] && return 0
    say "installing ${missing[*]} (apt-get)"
    apt-get update -qq
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${missing[@]}"
}

# in_root ROOT [--rw DIR | --ro DIR]... -- COMMAND [ARG]...
# COMMAND run in ROOT (chroot) with /proc, /sys (read-only), /dev and each DIR mounted at its own path, in a mount
# namespace of its own: every mount goes with the command, also when it is killed. The environment is the
# caller's: pass `env -i ...`. exec_in_root does the same in place of the calling (sub)shell (everything execs
# after it), so that `exec_in_root ... &` in a function gives the command's own pid.
IN_ROOT_SCRIPT='
    root=$1
    shift
    mount -t proc proc "$root/proc"
    mount -t sysfs -o ro sysfs "$root/sys"
    mount --rbind /dev "$root/dev"
    while [ "$1" != -- ]; do
        mkdir -p "$root$2"
        mount --bind "$2" "$root$2"
        [ "$1" = --rw ] || mount -o remount,bind,ro "$root$2"
        shift 2
    done
    shift
    exec chroot "$root" "$@"'
in_root() { unshare --mount --propagation private -- bash -euc "$IN_ROOT_SCRIPT" in_root "$@"; }
exec_in_root() { exec unshare --mount --propagation private -- bash -euc "$IN_ROOT_SCRIPT" in_root "$@"; }

# debootstrap_arm64 DIR CACHE [OPTION]...: the first stage of a bookworm arm64 root (packages downloaded and
# the essential ones unpacked, nothing run: the host cannot run arm64 programs without qemu), in DIR, the
# downloads kept in CACHE for the next root.
debootstrap_arm64() {
    local dir=$1 cache=$2
    shift 2
    mkdir -p "$cache"
    debootstrap --foreign --arch=arm64 --variant=minbase --cache-dir="$cache" "$@" bookworm "$dir" "$DEBIAN_MIRROR" \
        >"$dir.log" 2>&1 || { tail -n 20 "$dir.log" >&2; die "debootstrap of bookworm arm64 into $dir failed (log: $dir.log)"; }
}

# Seconds since the epoch, and the time since one as "1 min 23 s".
now() { date +%s; }
since() {
    local s=$(($(now) - $1))
    if [ "$s" -ge 60 ]; then echo "$((s / 60)) min $((s % 60)) s"; else echo "$s s"; fi
}
