#!/usr/bin/env bash
# The Raspberry Pi package (`make dist-arm64`) installed on Raspberry Pi OS's own Debian: a bookworm arm64 root
# (debootstrap --foreign, finished under Debian's qemu-user-static), in which the package is installed with
# `apt-get install ./cablebot_…_arm64.deb` (its dependencies from bookworm arm64), then the amd64 install test's
# checks (packaging/test-install.sh) there: the binary's symbol versions against bookworm's libraries, `--help`,
# the unit verified by the root's systemd-analyze, ldd finding libphidget22 in /usr/lib/cablebot, the installed
# server started as its unit would start it (systemd does not run under qemu-user: its user, environment and
# first-start copy of the configuration, as the amd64 test does), a page and a move on the simulated robot, a
# position and a program saved, the Phidget backend with no boards (every coil "motor not detected", no panic),
# upgrade and downgrade keeping the data and an edited /etc file, remove, purge.
#
# The root shares the host's network: the server listens on the host's loopback, curl and python3 check it from
# the host. Every program in the root is arm64, run by qemu-aarch64 through the kernel's binfmt_misc: registered
# for the test (from qemu-user-static's /usr/lib/binfmt.d/qemu-aarch64.conf) when it is not already, and removed
# again afterwards. The root is made once (BUILD/bookworm-root, about 8 min under emulation) and copied for each
# run (BUILD/test-root), so every run starts from a clean bookworm.
#
# Needs root, `make dist-arm64`'s staged build (BUILD/stage) and cargo-deb. Slow (emulation): `make test-slow`.
# Use: scripts/test-install-arm64.sh BUILD     (`make install-test-arm64`)
set -euo pipefail
HERE=$(cd "$(dirname "$0")" && pwd)
ROOT=$(cd "$HERE/.." && pwd)
# shellcheck source=scripts/arm64-common.sh
. "$HERE/arm64-common.sh"
cd "$ROOT"

[ $# -eq 1 ] || die "usage: $0 BUILD"
BUILD=$(cd "$1" && pwd)
STAGE=$BUILD/stage
fail() {
    echo "arm64 install test FAILED: $*" >&2
    [ -s "${WORK:-/nonexistent}/server.log" ] && tail -n 20 "$WORK/server.log" >&2
    exit 1
}
step() { echo "arm64 install test: $*"; }

need_root "the arm64 install test" install-test-arm64
[ -x "$STAGE/$ARM64_TRIPLE/release/cablebot" ] || fail "no staged arm64 build in $STAGE: run make dist-arm64 first"
need_host_packages debootstrap:debootstrap qemu-aarch64-static:qemu-user-static curl:curl
TEST_START=$(now)

# ---- binfmt_misc: the kernel hands arm64 programs to qemu-aarch64 ----
BINFMT=/proc/sys/fs/binfmt_misc
OUR_BINFMT=""
OUR_BINFMT_MOUNT=""
if [ ! -e "$BINFMT/register" ]; then
    mount -t binfmt_misc binfmt_misc "$BINFMT" || fail "cannot mount binfmt_misc on $BINFMT"
    OUR_BINFMT_MOUNT=1
fi
if [ ! -e "$BINFMT/qemu-aarch64" ]; then
    # Debian's registration: the interpreter opened now (flag F), so it works inside a chroot without a copy.
    cat /usr/lib/binfmt.d/qemu-aarch64.conf >"$BINFMT/register" \
        || fail "cannot register qemu-aarch64 with binfmt_misc (no permission here?)"
    OUR_BINFMT=1
    step "qemu-aarch64 registered with binfmt_misc for the test"
fi
grep -qx enabled "$BINFMT/qemu-aarch64" || fail "binfmt_misc's qemu-aarch64 is registered but disabled"
INTERPRETER=$(sed -n 's/^interpreter //p' "$BINFMT/qemu-aarch64")
# Without F the kernel opens the interpreter inside the chroot: put one there.
fix_binfmt() { grep -q '^flags:.*F' "$BINFMT/qemu-aarch64" || install -D /usr/bin/qemu-aarch64-static "$1$INTERPRETER"; }

WORK=""
SERVER_PID=""
R=$BUILD/test-root
stop_server() {
    if [ -n "$SERVER_PID" ]; then
        kill -TERM "$SERVER_PID" 2>/dev/null || true
        wait "$SERVER_PID" 2>/dev/null || true
        SERVER_PID=""
    fi
}
cleanup() {
    stop_server
    [ -z "$OUR_BINFMT" ] || echo -1 >"$BINFMT/qemu-aarch64" || true
    [ -z "$OUR_BINFMT_MOUNT" ] || umount "$BINFMT" || true
    [ -z "$WORK" ] || rm -rf "$WORK"
}
trap cleanup EXIT

# ---- the bookworm arm64 root, made once ----
PRISTINE=$BUILD/bookworm-root
if [ ! -e "$PRISTINE/.cablebot-ready" ]; then
    start=$(now)
    step "making the bookworm arm64 root in $PRISTINE (debootstrap --foreign, then its second stage under qemu)"
    rm -rf "$PRISTINE.tmp"
    mkdir -p "$PRISTINE.tmp"
    # systemd for systemd-analyze (Raspberry Pi OS has it); the rest is minbase, apt and dpkg among it.
    debootstrap_arm64 "$PRISTINE.tmp" "$BUILD/debs" --include=systemd
    fix_binfmt "$PRISTINE.tmp"
    first=$(since "$start")
    unshare --mount --propagation private chroot "$PRISTINE.tmp" /debootstrap/debootstrap --second-stage \
        >>"$PRISTINE.tmp.log" 2>&1 || { tail -n 20 "$PRISTINE.tmp.log" >&2; fail "the second stage failed (log: $PRISTINE.tmp.log)"; }
    second=$(since "$start")
    cp /etc/resolv.conf "$PRISTINE.tmp/etc/resolv.conf"
    in_root "$PRISTINE.tmp" -- env -i PATH=/usr/sbin:/usr/bin:/sbin:/bin apt-get update -qq \
        || fail "apt-get update in the bookworm root"
    in_root "$PRISTINE.tmp" -- env -i PATH=/usr/sbin:/usr/bin:/sbin:/bin apt-get clean
    echo "first stage $first, second stage (qemu) until $second, apt-get update until $(since "$start")" \
        >"$PRISTINE.tmp/.cablebot-ready"
    mv "$PRISTINE.tmp" "$PRISTINE"
    mv "$PRISTINE.tmp.log" "$PRISTINE.log"
    step "bookworm arm64 root made: $(cat "$PRISTINE/.cablebot-ready")"
fi

step "a fresh copy of the bookworm arm64 root in $R"
rm -rf "$R"
cp -a "$PRISTINE" "$R"
cp /etc/resolv.conf "$R/etc/resolv.conf"
fix_binfmt "$R"
WORK=$R/root/cablebot-test # inside the root: the packages are installed from there
mkdir -p "$WORK"
# A command in the root, its environment alone.
in_r() { in_root "$R" -- env -i PATH=/usr/sbin:/usr/bin:/sbin:/bin DEBIAN_FRONTEND=noninteractive "$@"; }
in_r uname -m | grep -qx aarch64 || fail "the root does not run arm64 programs (binfmt_misc)"
step "the root: $(sed -n 's/^PRETTY_NAME=//p' "$R/etc/os-release"), $(in_r dpkg --print-architecture), glibc $(in_r ldd --version | sed -n '1s/.* //p')"

PORT=$(python3 end2end/free_ports.py 1)
BASE="http://127.0.0.1:$PORT"

# ---- two packages of the same staged build: the "old" one and the "next" one ----
step "building the packages (cargo deb --no-build --target $ARM64_TRIPLE)"
for revision in 1 2; do
    CARGO_TARGET_DIR=$STAGE cargo deb -p cablebot --no-build --no-strip --target "$ARM64_TRIPLE" --fast \
        --deb-revision "$revision" -o "$WORK/cablebot_0.1.0-${revision}_arm64.deb" >/dev/null 2>>"$WORK/deb.log" \
        || { cat "$WORK/deb.log" >&2; fail "cargo deb"; }
done
OLD=cablebot_0.1.0-1_arm64.deb
NEXT=cablebot_0.1.0-2_arm64.deb

# `apt-get install ./cablebot_…_arm64.deb`, as on the Pi: dependencies from bookworm arm64. No terminal: a
# conffile question fails the test instead of waiting.
apt_install() {
    in_r sh -c 'cd /root/cablebot-test && exec apt-get install -y --allow-downgrades "./$1"' apt_install "$1" \
        </dev/null >"$WORK/apt.log" 2>&1 || { cat "$WORK/apt.log" >&2; fail "apt-get install ./$1"; }
    [ "$(in_r dpkg-query -W -f='${Version}' cablebot)" = "$2" ] || fail "version $2 is not the installed one"
}

# ---- the installed service, started as its unit says (as packaging/test-install.sh) ----
UNIT=/usr/lib/systemd/system/cablebot.service
start_server() {
    local environment pre exec
    mapfile -t environment < <(sed -n 's/^Environment=//p' "$R$UNIT")
    environment+=("$@")
    pre=$(sed -n 's/^ExecStartPre=//p' "$R$UNIT")
    exec=$(sed -n 's/^ExecStart=//p' "$R$UNIT")
    # The unit's user, umask and no-new-privileges, its environment alone, from / of the root. It takes the place
    # of the (sub)shell it runs in, so the background job's id is the server's.
    as_service() {
        exec_in_root "$R" -- /bin/sh -c 'umask 0077 && cd / && exec "$@"' as_service env -i PATH=/usr/bin:/bin \
            "${environment[@]}" CABLEBOT_ADDR="127.0.0.1:$PORT" \
            setpriv --reuid=cablebot --regid=cablebot --clear-groups --no-new-privs "$@"
    }
    (as_service sh -c "$pre") || fail "the unit's ExecStartPre failed"
    # shellcheck disable=SC2086 # ExecStart is a command line
    as_service $exec >"$WORK/server.out" 2>"$WORK/server.log" &
    SERVER_PID=$!
    for _ in $(seq 600); do
        grep -q '^cablebot listening on' "$WORK/server.out" && return 0
        kill -0 "$SERVER_PID" 2>/dev/null || fail "the installed server exited at start"
        sleep 0.1
    done
    fail "the installed server did not say where it listens within 60 s"
}

get() { curl -sS --max-time 20 -o "$WORK/body" -w '%{http_code}' "$BASE$1"; }
post() { curl -sS --max-time 20 -o "$WORK/body" -w '%{http_code}' -H 'Content-Type: application/json' -d "$2" "$BASE$1"; }
json() { python3 -c 'import json, sys; j = json.load(open(sys.argv[1])); print(eval(sys.argv[2]))' "$WORK/body" "$1"; }
robot_data_kept() {
    [ "$(get /api/positions)" = 200 ] || fail "GET /api/positions"
    [ "$(json "'by the window' in [p['name'] for p in j]")" = True ] || return 1
    [ "$(get /api/programs)" = 200 ] || fail "GET /api/programs"
    [ "$(json "'back to the window' in [p['name'] for p in j]")" = True ]
}

# ---- install ----
step "apt-get install ./$OLD"
apt_install "$OLD" 0.1.0-1
grep -E '^(Get|Setting up)' "$WORK/apt.log" | sed 's/^/    /'
in_r dpkg -L cablebot | grep -qx "$UNIT" || fail "the package has no systemd unit at $UNIT"
LIBRARY=/usr/lib/cablebot/libphidget22.so.0
RULE=/usr/lib/udev/rules.d/60-cablebot-phidgets.rules
for path in /usr/bin/cablebot /usr/share/cablebot/hash.txt /usr/share/cablebot/site/pkg /etc/cablebot/cablebot.toml \
    "$LIBRARY" "$RULE"; do
    [ -e "$R$path" ] || fail "$path is not installed"
done
in_r dpkg-query -W -f='${Conffiles}' cablebot | grep -q '^ /etc/cablebot/cablebot.toml ' \
    || fail "/etc/cablebot/cablebot.toml is not a conffile"
[ "$(in_r stat -c '%U %a' /var/lib/cablebot)" = "cablebot 700" ] || fail "/var/lib/cablebot is not cablebot's alone"
[ "$(in_r id -u cablebot)" -lt 1000 ] || fail "cablebot is not a system user"

step "the installed binary's symbol versions against the root's own libraries"
"$HERE/check-arm64-binary.sh" "$R/usr/bin/cablebot" "$R$LIBRARY" "$R" | sed 's/^/    /' \
    || fail "the installed binary needs more than bookworm has"

in_r cablebot --help >"$WORK/help.txt" 2>&1 || fail "cablebot --help: $(cat "$WORK/help.txt")"
grep -q -- '--backend' "$WORK/help.txt" || fail "cablebot --help does not list --backend: $(cat "$WORK/help.txt")"
step "cablebot --help runs (under qemu)"

# Its syntax, every key known, its binary there; a warning (an unknown key is one) fails too.
in_r systemd-analyze verify "$UNIT" >"$WORK/verify.log" 2>&1 && [ ! -s "$WORK/verify.log" ] \
    || fail "systemd-analyze verify $UNIT: $(cat "$WORK/verify.log")"
step "systemd-analyze verify (the root's, systemd $(in_r dpkg-query -W -f='${Version}' systemd)): the unit is valid"

step "the installed server links the packaged libphidget22"
in_r ldd /usr/bin/cablebot >"$WORK/ldd.log" 2>&1 || fail "ldd /usr/bin/cablebot: $(cat "$WORK/ldd.log")"
grep -q "^[[:space:]]*libphidget22\.so\.0 => $LIBRARY " "$WORK/ldd.log" \
    || fail "/usr/bin/cablebot does not load $LIBRARY: $(cat "$WORK/ldd.log")"
sed 's/^[[:space:]]*/    /' "$WORK/ldd.log"
in_r ldd "$LIBRARY" >>"$WORK/ldd.log" 2>&1 || fail "ldd $LIBRARY: $(cat "$WORK/ldd.log")"
! grep -q 'not found' "$WORK/ldd.log" || fail "a library is missing (libusb-1.0-0?): $(grep 'not found' "$WORK/ldd.log")"
grep -q '^Files: usr/lib/cablebot/libphidget22.so.0$' "$R/usr/share/doc/cablebot/copyright" \
    && grep -q '^License: BSD-3-Clause$' "$R/usr/share/doc/cablebot/copyright" \
    || fail "/usr/share/doc/cablebot/copyright does not give libphidget22's licence"
grep -q 'ATTR{idVendor}=="06c2", GROUP="cablebot", MODE="0660"' "$R$RULE" || fail "$RULE does not give Phidgets to cablebot"

step "serving a page and a move on $BASE"
start_server
[ -e "$R/var/lib/cablebot/cablebot.toml" ] || fail "the first start did not copy the configuration to /var/lib/cablebot"
[ "$(sed -n 2p "$WORK/server.out")" = "open in a browser: $BASE" ] || fail "the start did not say the address to open"
[ "$(get /api/addresses)" = 200 ] && [ "$(json "j['urls']")" = "['$BASE']" ] || fail "GET /api/addresses"
[ "$(get /)" = 200 ] || fail "GET / did not answer 200"
grep -q '<title>Control · cablebot</title>' "$WORK/body" || fail "GET / is not the Control page"
JS=$(sed -n 's/^js: //p' "$R/usr/share/cablebot/hash.txt")
grep -q "/pkg/cablebot.$JS.js" "$WORK/body" || fail "the page does not name the installed bundle (hash.txt not found)"
[ "$(get "/pkg/cablebot.$JS.js")" = 200 ] || fail "the installed bundle is not served"
[ "$(get /api/state)" = 200 ] && [ "$(json "[c['status'] for c in j['coils']]")" != "[]" ] || fail "GET /api/state"
TARGET="[1.6, 1.4, 1.0]"
move_start=$(now)
[ "$(post /api/move "{\"target\": $TARGET}")" = 200 ] || fail "POST /api/move: $(cat "$WORK/body")"
at_rest_at_target() {
    [ "$(get /api/state)" = 200 ] || fail "GET /api/state"
    [ "$(json "not j['moving'] and j['motion'] is None and j['position'] is not None and \
max(abs(a - b) for a, b in zip(j['position'], $TARGET)) < 1e-3")" = True ]
}
for _ in $(seq 600); do
    at_rest_at_target && break
    sleep 0.1
done
at_rest_at_target || fail "the platform did not come to rest at the target within 60 s: $(cat "$WORK/body")"
step "the move came to rest at $TARGET in $(since "$move_start")"
[ "$(post /api/positions/save '{"name": "by the window"}')" = 200 ] || fail "saving a position: $(cat "$WORK/body")"
[ "$(post /api/programs/save '{"name": "back to the window", "source": "wait 1 s\ngo \"by the window\"\n"}')" = 200 ] \
    || fail "saving a program: $(cat "$WORK/body")"
robot_data_kept || fail "the saved position and program are not listed"
stop_server
[ "$(in_r stat -c '%U %a' /var/lib/cablebot/cablebot.toml)" = "cablebot 600" ] || fail "the live configuration is readable by others"

step "the Phidget backend, without boards"
start_server CABLEBOT_BACKEND=phidget
sed 's/\x1b\[[0-9;]*m//g' "$WORK/server.log" >"$WORK/server.txt"
for coil in A B C D; do
    grep -q "WARN cablebot::backend: motor not detected coil=$coil address=any serial, hub port" "$WORK/server.txt" \
        || fail "the Phidget start did not say that coil $coil's motor is not detected"
done
! grep -qi 'panick' "$WORK/server.txt" || fail "the Phidget backend panicked"
[ "$(get /api/state)" = 200 ] || fail "GET /api/state with the Phidget backend"
[ "$(json "[(c['name'], c['status'], c['message']) for c in j['coils']] == \
[(name, 'error', 'motor not detected') for name in 'ABCD']")" = True ] \
    || fail "the Phidget backend's coils are not all 'motor not detected': $(cat "$WORK/body")"
[ "$(post /api/move "{\"target\": $TARGET}")" = 409 ] && [ "$(json "(j['error'], j['field'])")" = "('not_ready', 'A')" ] \
    || fail "a move without boards was not refused as coil A not ready: $(cat "$WORK/body")"
[ "$(get /)" = 200 ] || fail "GET / with the Phidget backend"
grep 'motor not detected' "$WORK/server.txt" | sed 's/^.*WARN/    WARN/'
stop_server
echo "# kept by the install test" >>"$R/etc/cablebot/cablebot.toml"

# ---- upgrade, then downgrade: the robot's data and the edited conffile stay ----
for next in "$NEXT 0.1.0-2 upgrade" "$OLD 0.1.0-1 downgrade"; do
    read -r deb version what <<<"$next"
    step "$what to $version (apt-get install ./$deb)"
    apt_install "$deb" "$version"
    grep -q '^# kept by the install test$' "$R/etc/cablebot/cablebot.toml" || fail "the $what replaced the edited /etc/cablebot/cablebot.toml"
    start_server
    robot_data_kept || fail "the saved position and program did not survive the $what"
    stop_server
done

# ---- remove keeps the data, purge takes everything but the system user ----
step "apt-get remove, then apt-get purge"
in_r apt-get remove -y cablebot >"$WORK/apt.log" 2>&1 || { cat "$WORK/apt.log" >&2; fail "apt-get remove"; }
for path in /usr/bin/cablebot /usr/lib/cablebot "$RULE"; do
    [ ! -e "$R$path" ] || fail "remove left $path"
done
[ -e "$R/etc/cablebot/cablebot.toml" ] && [ -e "$R/var/lib/cablebot/cablebot.toml" ] || fail "remove deleted the configuration"
in_r apt-get purge -y cablebot >"$WORK/apt.log" 2>&1 || { cat "$WORK/apt.log" >&2; fail "apt-get purge"; }
[ "$(in_r dpkg-query -W -f='${db:Status-Status}' cablebot 2>/dev/null || echo not-installed)" = not-installed ] \
    || fail "dpkg still knows cablebot after the purge"
for path in /usr/bin/cablebot /usr/lib/cablebot "$RULE" /usr/share/cablebot /usr/share/doc/cablebot /etc/cablebot \
    /var/lib/cablebot "$UNIT" /etc/systemd/system/multi-user.target.wants/cablebot.service; do
    [ ! -e "$R$path" ] || fail "the purge left $path"
done
in_r id cablebot >/dev/null 2>&1 || fail "the purge deleted the system user (Debian keeps it)"
step "install, --help, unit, ldd, serve, move, the Phidget backend, upgrade, downgrade, remove and purge all behaved on bookworm arm64 ($(since "$TEST_START"))"
