#!/usr/bin/env bash
# Installs graindemd as a systemd service (Debian 12, as root):
#   bash deploy/build.sh                       # or any build folder holding the binaries
#   sudo bash deploy/install-service.sh        # binaries, unit, config, user
#   sudo systemctl enable --now graindemd
#   systemctl status graindemd; journalctl -u graindemd -f
# What it installs (PREFIX=/usr/local):
#   $PREFIX/bin/graindemd, graindem, graindem-health   the server, the client, the health probe
#   /etc/systemd/system/graindemd.service              the unit (deploy/graindemd.service)
#   /etc/graindemd/graindemd.conf                      the configuration; an existing one is kept
#                                                      (the new one goes next to it as .new)
#   $PREFIX/share/graindem/templates/*.h5              the built-in template library (NIST sand)
#   $PREFIX/share/doc/graindem/operations.md           the operations guide
#   system user and group "graindem"; /var/lib/graindemd comes from the unit's StateDirectory
# Options (environment): BUILD_DIR (default build), PREFIX (default /usr/local), DESTDIR (stage
# into a folder instead of /: no user is created and systemctl is not called; used by the tests).
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR=${BUILD_DIR:-build}
PREFIX=${PREFIX:-/usr/local}
DESTDIR=${DESTDIR:-}

for b in graindemd graindem graindem-health; do
  if [ ! -x "$BUILD_DIR/$b" ]; then
    echo "install-service: $BUILD_DIR/$b not found; build first (bash deploy/build.sh)" >&2
    exit 3
  fi
done
if [ -z "$DESTDIR" ] && [ "$(id -u)" -ne 0 ]; then
  echo "install-service: run as root (or set DESTDIR to stage into a folder)" >&2
  exit 1
fi

if ! ls "$BUILD_DIR"/share/graindem/templates/*.h5 > /dev/null 2>&1; then
  echo "install-service: $BUILD_DIR/share/graindem/templates/*.h5 not found; build graindemd first" >&2
  exit 3
fi
install -d "$DESTDIR$PREFIX/bin" "$DESTDIR/etc/systemd/system" "$DESTDIR/etc/graindemd" \
  "$DESTDIR$PREFIX/share/doc/graindem" "$DESTDIR$PREFIX/share/graindem/templates"
install -m 0755 "$BUILD_DIR/graindemd" "$BUILD_DIR/graindem" "$BUILD_DIR/graindem-health" \
  "$DESTDIR$PREFIX/bin/"
sed "s|/usr/local/|$PREFIX/|g" deploy/graindemd.service > "$DESTDIR/etc/systemd/system/graindemd.service.tmp"
chmod 0644 "$DESTDIR/etc/systemd/system/graindemd.service.tmp"
mv "$DESTDIR/etc/systemd/system/graindemd.service.tmp" "$DESTDIR/etc/systemd/system/graindemd.service"
if [ -e "$DESTDIR/etc/graindemd/graindemd.conf" ]; then
  install -m 0644 deploy/graindemd.conf "$DESTDIR/etc/graindemd/graindemd.conf.new"
  echo "install-service: kept /etc/graindemd/graindemd.conf; the shipped one is graindemd.conf.new"
else
  install -m 0644 deploy/graindemd.conf "$DESTDIR/etc/graindemd/graindemd.conf"
fi
install -m 0644 "$BUILD_DIR"/share/graindem/templates/*.h5 "$DESTDIR$PREFIX/share/graindem/templates/"
install -m 0644 docs/operations.md "$DESTDIR$PREFIX/share/doc/graindem/operations.md"

if [ -n "$DESTDIR" ]; then
  echo "install-service: staged into $DESTDIR"
  exit 0
fi
if ! getent passwd graindem > /dev/null; then
  useradd --system --user-group --home-dir /var/lib/graindemd --no-create-home \
    --shell /usr/sbin/nologin graindem
fi
systemctl daemon-reload
echo "install-service: installed; start with: systemctl enable --now graindemd"
