#!/usr/bin/env bash
# Installs graindemd with deploy/install-service.sh into a temporary root (DESTDIR), checks what
# was installed and the unit's keys, re-installs over an edited config (which must be kept), and
# runs `systemd-analyze verify` on the installed unit inside that root, any warning being an
# error. Without systemd-analyze that one step is skipped with a message.
# Usage: check_systemd.sh SOURCE_DIR BUILD_DIR
set -euo pipefail
src=$1
build=$2
root=$(mktemp -d)
trap 'rm -rf "$root"' EXIT
fail() { echo "check_systemd: $*" >&2; exit 1; }

DESTDIR=$root BUILD_DIR=$build bash "$src/deploy/install-service.sh" > /dev/null
unit=$root/etc/systemd/system/graindemd.service
conf=$root/etc/graindemd/graindemd.conf
for f in usr/local/bin/graindemd usr/local/bin/graindem usr/local/bin/graindem-health; do
  [ -x "$root/$f" ] || fail "/$f not installed as an executable"
done
[ -f "$unit" ] || fail "unit not installed"
[ -f "$conf" ] || fail "config not installed"
[ -f "$root/usr/local/share/doc/graindem/operations.md" ] || fail "operations.md not installed"
# The built-in template library, where an installed graindemd looks for it (../share of bin/).
[ -f "$root/usr/local/share/graindem/templates/nist-sand.h5" ] || fail "built-in template library not installed"
[ "$(stat -c %a "$unit")" = 644 ] || fail "unit mode $(stat -c %a "$unit"), want 644"

# Static checks: the keys the service relies on.
key() { grep -E "^$1=" "$unit" | tail -n 1 | cut -d= -f2-; }
[ "$(key ExecStart)" = "/usr/local/bin/graindemd --config /etc/graindemd/graindemd.conf" ] ||
  fail "ExecStart is '$(key ExecStart)'"
[ "$(key Restart)" = on-failure ] || fail "Restart is '$(key Restart)', want on-failure"
[ "$(key KillSignal)" = SIGTERM ] || fail "KillSignal is '$(key KillSignal)', want SIGTERM (drain)"
[ "$(key KillMode)" = mixed ] || fail "KillMode is '$(key KillMode)', want mixed (SIGTERM to graindemd only)"
stop=$(key TimeoutStopSec)
[ -n "$stop" ] && [ "$stop" -ge 30 ] || fail "TimeoutStopSec '$stop' leaves too little time to checkpoint (>= 30 s)"
user=$(key User)
[ -n "$user" ] && [ "$user" != root ] || fail "User must be set and not root"
[ "$(key StateDirectory)" = graindemd ] || fail "StateDirectory is '$(key StateDirectory)'"
for code in 2 105 109 110; do  # bad configuration: graindemd's own code, CLI11's
  [[ " $(key RestartPreventExitStatus) " == *" $code "* ]] ||
    fail "RestartPreventExitStatus lacks $code (a configuration error)"
done
grep -q '^WantedBy=multi-user.target$' "$unit" || fail "no WantedBy=multi-user.target"
# The config file's data-dir is the unit's state directory.
grep -q '^data-dir = "/var/lib/graindemd"$' "$conf" || fail "config data-dir is not /var/lib/graindemd"

# A second install keeps an edited config and puts the shipped one next to it.
echo 'workers = 7' >> "$conf"
DESTDIR=$root BUILD_DIR=$build bash "$src/deploy/install-service.sh" > /dev/null
grep -q '^workers = 7$' "$conf" || fail "re-install overwrote the edited config"
cmp -s "$src/deploy/graindemd.conf" "$conf.new" || fail "re-install did not write graindemd.conf.new"

# A missing binary is refused before anything is written.
empty=$(mktemp -d)
if DESTDIR=$empty/root BUILD_DIR=$empty bash "$src/deploy/install-service.sh" > /dev/null 2>&1; then
  fail "install-service accepted a build folder without binaries"
fi
[ ! -e "$empty/root" ] || fail "install-service wrote files although the binaries were missing"
rm -rf "$empty"

if ! command -v systemd-analyze > /dev/null; then
  echo "check_systemd: SKIPPED systemd-analyze verify (systemd-analyze not installed); static checks passed"
  exit 0
fi
# The stock units (multi-user.target, sysinit.target, ...) the unit refers to, inside the root.
mkdir -p "$root/usr/lib/systemd"
cp -r /lib/systemd/system "$root/usr/lib/systemd/"
out=$(systemd-analyze verify --root="$root" /etc/systemd/system/graindemd.service 2>&1) ||
  fail "systemd-analyze verify failed: $out"
[ -z "$out" ] || fail "systemd-analyze verify warned: $out"
echo "check_systemd: OK (installed into a temporary root; systemd-analyze verify clean)"
