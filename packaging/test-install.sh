#!/usr/bin/env bash
# The Debian package on this machine, as a teacher gets it: install it, run the installed binary with the
# installed configuration exactly as the systemd unit does (its user, its environment, its first-start copy of
# the configuration; no systemd needed), serve a page and a move, save a position and a program, start it with
# the Phidget backend (built in, its libphidget22 from /usr/lib/cablebot; no board here, so every coil says
# "motor not detected"), upgrade and downgrade (the data and an edited /etc file survive both), remove (data
# kept), purge (nothing left but the system user, which Debian keeps). Loopback only. Needs root, the site
# (`make build`: the release site and server, the Phidget backend built in, libphidget22 beside it) and cargo-deb.
# Use: packaging/test-install.sh   (`make install-test`, part of `make test`)
set -euo pipefail

ROOT=$(cd "$(dirname "$0")/.." && pwd)
cd "$ROOT"

skip() {
    echo "install test skipped: $*" >&2
    exit 0
}
fail() {
    echo "install test FAILED: $*" >&2
    [ -s "${WORK:-/nonexistent}/server.log" ] && tail -n 20 "$WORK/server.log" >&2
    exit 1
}
step() { echo "install test: $*"; }

[ "$(id -u)" -eq 0 ] || skip "it installs a package with dpkg, which needs root (CI runs as root)"
command -v dpkg >/dev/null || skip "not a Debian system (no dpkg)"
[ "$(dpkg --print-architecture)" = amd64 ] || skip "the test installs the amd64 package, this is $(dpkg --print-architecture)"
status=$(dpkg-query -W -f='${db:Status-Status}' cablebot 2>/dev/null || true)
if [ -n "$status" ] && [ "$status" != not-installed ]; then
    skip "cablebot is on this machine already ($status): the test would replace it and purge its data"
fi
[ ! -e /var/lib/cablebot ] || skip "/var/lib/cablebot exists: the test would purge a robot's data"
if [ -d /run/systemd/system ]; then
    # systemd runs here: the package's postinst would start the real service, on every address. Debian's way
    # to forbid that during the test is policy-rc.d's "action forbidden" (101), which deb-systemd-invoke obeys.
    if [ ! -e /usr/sbin/policy-rc.d ]; then
        printf '#!/bin/sh\nexit 101\n' >/usr/sbin/policy-rc.d
        chmod 755 /usr/sbin/policy-rc.d
        OUR_POLICY=1
    elif /usr/sbin/policy-rc.d cablebot.service start >/dev/null 2>&1 || [ $? -ne 101 ]; then
        skip "systemd runs and /usr/sbin/policy-rc.d allows starting services: the package would start on 0.0.0.0:8080"
    fi
fi

USER_EXISTED=0
id cablebot >/dev/null 2>&1 && USER_EXISTED=1
WORK=$(mktemp -d)
SERVER_PID=""
cleanup() {
    stop_server
    if [ "$(dpkg-query -W -f='${db:Status-Status}' cablebot 2>/dev/null || true)" != not-installed ]; then
        dpkg --purge cablebot >/dev/null 2>&1 || true
    fi
    if [ "$USER_EXISTED" = 0 ] && id cablebot >/dev/null 2>&1; then
        userdel cablebot 2>/dev/null || true
        getent group cablebot >/dev/null && groupdel cablebot 2>/dev/null || true
    fi
    [ -z "${OUR_POLICY:-}" ] || rm -f /usr/sbin/policy-rc.d
    rm -rf "$WORK"
}
trap cleanup EXIT

PORT=$(python3 end2end/free_ports.py 1)
BASE="http://127.0.0.1:$PORT"

# ---- two builds of the same packaged binary: the "old" one and the "next" one ----
step "building the packages (cargo deb --no-build)"
cargo deb -p cablebot --no-build --fast --deb-revision 1 -o "$WORK/old.deb" >/dev/null 2>"$WORK/deb.log" \
    || { cat "$WORK/deb.log" >&2; fail "cargo deb"; }
cargo deb -p cablebot --no-build --fast --deb-revision 2 -o "$WORK/next.deb" >/dev/null 2>>"$WORK/deb.log" \
    || { cat "$WORK/deb.log" >&2; fail "cargo deb"; }

install_deb() {
    # No terminal: a conffile question would fail the test instead of waiting.
    DEBIAN_FRONTEND=noninteractive dpkg -i "$1" </dev/null >"$WORK/dpkg.log" 2>&1 || { cat "$WORK/dpkg.log" >&2; fail "dpkg -i $1"; }
    [ "$(dpkg-query -W -f='${Version}' cablebot)" = "$2" ] || fail "version $2 is not the installed one"
}

# ---- the installed service, started as its unit says ----
UNIT=""
# Arguments: more VAR=value settings, as `systemctl edit cablebot` would add (e.g. CABLEBOT_BACKEND=phidget).
start_server() {
    local environment pre exec
    mapfile -t environment < <(sed -n 's/^Environment=//p' "$UNIT")
    environment+=("$@")
    pre=$(sed -n 's/^ExecStartPre=//p' "$UNIT")
    exec=$(sed -n 's/^ExecStart=//p' "$UNIT")
    # The unit's user, umask and no-new-privileges, its environment alone, from /; only the address differs.
    # It takes the place of the (sub)shell it runs in, so the background job's id is the server's.
    as_service() {
        cd / && umask 0077 && exec env -i PATH=/usr/bin:/bin "${environment[@]}" CABLEBOT_ADDR="127.0.0.1:$PORT" \
            setpriv --reuid=cablebot --regid=cablebot --clear-groups --no-new-privs "$@"
    }
    (as_service sh -c "$pre") || fail "the unit's ExecStartPre failed"
    # shellcheck disable=SC2086 # ExecStart is a command line
    as_service $exec >"$WORK/server.out" 2>"$WORK/server.log" &
    SERVER_PID=$!
    for _ in $(seq 100); do
        grep -q '^cablebot listening on' "$WORK/server.out" && return 0
        kill -0 "$SERVER_PID" 2>/dev/null || fail "the installed server exited at start"
        sleep 0.1
    done
    fail "the installed server did not say where it listens within 10 s"
}
stop_server() {
    if [ -n "$SERVER_PID" ]; then
        kill -TERM "$SERVER_PID" 2>/dev/null || true
        wait "$SERVER_PID" 2>/dev/null || true
        SERVER_PID=""
    fi
}

get() { curl -sS --max-time 10 -o "$WORK/body" -w '%{http_code}' "$BASE$1"; }
post() { curl -sS --max-time 10 -o "$WORK/body" -w '%{http_code}' -H 'Content-Type: application/json' -d "$2" "$BASE$1"; }
# A Python expression on the JSON body `j`, printed.
json() { python3 -c 'import json, sys; j = json.load(open(sys.argv[1])); print(eval(sys.argv[2]))' "$WORK/body" "$1"; }

# What the teacher saved: a position and a program going back to it.
robot_data_kept() {
    [ "$(get /api/positions)" = 200 ] || fail "GET /api/positions"
    [ "$(json "'by the window' in [p['name'] for p in j]")" = True ] || return 1
    [ "$(get /api/programs)" = 200 ] || fail "GET /api/programs"
    [ "$(json "'back to the window' in [p['name'] for p in j]")" = True ]
}

# ---- install ----
step "installing 0.1.0-1"
install_deb "$WORK/old.deb" 0.1.0-1
UNIT=$(dpkg -L cablebot | grep '/systemd/system/cablebot.service$') || fail "the package has no systemd unit"
LIBRARY=/usr/lib/cablebot/libphidget22.so.0
RULE=/usr/lib/udev/rules.d/60-cablebot-phidgets.rules
for path in /usr/bin/cablebot /usr/share/cablebot/hash.txt /usr/share/cablebot/site/pkg /etc/cablebot/cablebot.toml \
    "$LIBRARY" "$RULE"; do
    [ -e "$path" ] || fail "$path is not installed"
done
dpkg-query -W -f='${Conffiles}' cablebot | grep -q '^ /etc/cablebot/cablebot.toml ' \
    || fail "/etc/cablebot/cablebot.toml is not a conffile"
[ "$(stat -c '%U %a' /var/lib/cablebot)" = "cablebot 700" ] || fail "/var/lib/cablebot is not cablebot's alone"
[ "$(id -u cablebot)" -lt 1000 ] || fail "cablebot is not a system user"
if command -v systemd-analyze >/dev/null; then
    # Its syntax, every key known, its binary there; a warning (an unknown key is one) fails too.
    systemd-analyze verify "$UNIT" >"$WORK/verify.log" 2>&1 && [ ! -s "$WORK/verify.log" ] \
        || fail "systemd-analyze verify $UNIT: $(cat "$WORK/verify.log")"
    step "systemd-analyze verify: the unit is valid"
else
    step "systemd-analyze not available: the unit is not verified"
fi


# ---- the Phidget backend is in the package: the binary takes libphidget22 from the package's own folder ----
step "the installed server links the packaged libphidget22"
ldd /usr/bin/cablebot >"$WORK/ldd.log" 2>&1 || fail "ldd /usr/bin/cablebot: $(cat "$WORK/ldd.log")"
grep -q "^[[:space:]]*libphidget22\.so\.0 => $LIBRARY " "$WORK/ldd.log" \
    || fail "/usr/bin/cablebot does not load $LIBRARY: $(cat "$WORK/ldd.log")"
ldd "$LIBRARY" >>"$WORK/ldd.log" 2>&1 || fail "ldd $LIBRARY: $(cat "$WORK/ldd.log")"
! grep -q 'not found' "$WORK/ldd.log" || fail "a library is missing (libusb-1.0-0?): $(grep 'not found' "$WORK/ldd.log")"
grep -q '^Files: usr/lib/cablebot/libphidget22.so.0$' /usr/share/doc/cablebot/copyright \
    && grep -q '^License: BSD-3-Clause$' /usr/share/doc/cablebot/copyright \
    || fail "/usr/share/doc/cablebot/copyright does not give libphidget22's licence"
grep -q 'ATTR{idVendor}=="06c2", GROUP="cablebot", MODE="0660"' "$RULE" || fail "$RULE does not give Phidgets to cablebot"
if command -v udevadm >/dev/null && udevadm verify --help >/dev/null 2>&1; then
    udevadm verify --resolve-names=never "$RULE" >"$WORK/udev.log" 2>&1 || fail "udevadm verify $RULE: $(cat "$WORK/udev.log")"
    step "udevadm verify: the udev rule is valid"
else
    step "udevadm verify not available: the udev rule is not verified"
fi

step "serving a page and a move on $BASE"
start_server
[ -e /var/lib/cablebot/cablebot.toml ] || fail "the first start did not copy the configuration to /var/lib/cablebot"
[ "$(sed -n 2p "$WORK/server.out")" = "open in a browser: $BASE" ] || fail "the start did not say the address to open"
[ "$(get /api/addresses)" = 200 ] && [ "$(json "j['urls']")" = "['$BASE']" ] || fail "GET /api/addresses"
[ "$(get /)" = 200 ] || fail "GET / did not answer 200"
grep -q '<title>Control · cablebot</title>' "$WORK/body" || fail "GET / is not the Control page"
JS=$(sed -n 's/^js: //p' /usr/share/cablebot/hash.txt)
grep -q "/pkg/cablebot.$JS.js" "$WORK/body" || fail "the page does not name the installed bundle (hash.txt not found)"
[ "$(get "/pkg/cablebot.$JS.js")" = 200 ] || fail "the installed bundle is not served"
TARGET="[1.6, 1.4, 1.0]"
[ "$(post /api/move "{\"target\": $TARGET}")" = 200 ] || fail "POST /api/move: $(cat "$WORK/body")"
at_rest_at_target() {
    [ "$(get /api/state)" = 200 ] || fail "GET /api/state"
    [ "$(json "not j['moving'] and j['motion'] is None and j['position'] is not None and \
max(abs(a - b) for a, b in zip(j['position'], $TARGET)) < 1e-3")" = True ]
}
for _ in $(seq 300); do
    at_rest_at_target && break
    sleep 0.1
done
at_rest_at_target || fail "the platform did not come to rest at the target within 30 s: $(cat "$WORK/body")"
[ "$(post /api/positions/save '{"name": "by the window"}')" = 200 ] || fail "saving a position: $(cat "$WORK/body")"
[ "$(post /api/programs/save '{"name": "back to the window", "source": "wait 1 s\ngo \"by the window\"\n"}')" = 200 ] \
    || fail "saving a program: $(cat "$WORK/body")"
robot_data_kept || fail "the saved position and program are not listed"
stop_server
[ "$(stat -c '%U %a' /var/lib/cablebot/cablebot.toml)" = "cablebot 600" ] || fail "the live configuration is readable by others"

# No board on this machine: the server still starts, waits for each board (phidget.open_timeout_ms), says which
# coil's motor it did not find and refuses to move it. A build without the backend would exit instead, saying
# so; a library that does not load would not start at all.
step "the Phidget backend, without boards"
start_server CABLEBOT_BACKEND=phidget
# The log's colours out, for grep.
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
stop_server
echo "# kept by the install test" >>/etc/cablebot/cablebot.toml

# ---- upgrade, then downgrade: the robot's data and the edited conffile stay ----
for next in "next.deb 0.1.0-2 upgrade" "old.deb 0.1.0-1 downgrade"; do
    read -r deb version what <<<"$next"
    step "$what to $version"
    install_deb "$WORK/$deb" "$version"
    grep -q '^# kept by the install test$' /etc/cablebot/cablebot.toml || fail "the $what replaced the edited /etc/cablebot/cablebot.toml"
    start_server
    robot_data_kept || fail "the saved position and program did not survive the $what"
    stop_server
done

# ---- remove keeps the data, purge takes everything but the system user ----
step "remove, then purge"
dpkg --remove cablebot >"$WORK/dpkg.log" 2>&1 || { cat "$WORK/dpkg.log" >&2; fail "dpkg --remove"; }
for path in /usr/bin/cablebot /usr/lib/cablebot "$RULE"; do
    [ ! -e "$path" ] || fail "remove left $path"
done
[ -e /etc/cablebot/cablebot.toml ] && [ -e /var/lib/cablebot/cablebot.toml ] || fail "remove deleted the configuration"
dpkg --purge cablebot >"$WORK/dpkg.log" 2>&1 || { cat "$WORK/dpkg.log" >&2; fail "dpkg --purge"; }
[ "$(dpkg-query -W -f='${db:Status-Status}' cablebot 2>/dev/null || echo not-installed)" = not-installed ] \
    || fail "dpkg still knows cablebot after the purge"
for path in /usr/bin/cablebot /usr/lib/cablebot "$RULE" /usr/share/cablebot /usr/share/doc/cablebot /etc/cablebot \
    /var/lib/cablebot "$UNIT" /etc/systemd/system/multi-user.target.wants/cablebot.service; do
    [ ! -e "$path" ] || fail "the purge left $path"
done
id cablebot >/dev/null 2>&1 || fail "the purge deleted the system user (Debian keeps it)"
step "install, serve, the Phidget backend, upgrade, downgrade, remove and purge all behaved"
