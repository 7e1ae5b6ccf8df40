#!/usr/bin/env bash
# systemd-analyze verify passes on deploy/systemd/pemrender.service, with no warning.
#   test_systemd_unit.sh PEMRENDER_BINARY
# verify insists that ExecStart's binary exists, so a temporary copy of the unit points it
# at the built binary instead of /usr/bin/pemrender. verify reports unknown keys and bad
# values as warnings with exit status 0: any output fails the test.
set -euo pipefail
binary=$(realpath "$1")
unit=$(dirname "$0")/../../deploy/systemd/pemrender.service
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

verify() {  # unit file -> its diagnostics; fails when verify fails
  systemd-analyze verify "$1" 2>&1
}

grep -q '^ExecStart=/usr/bin/pemrender serve ' "$unit" || { echo "ExecStart is not /usr/bin/pemrender serve" >&2; exit 1; }
for line in DynamicUser=yes ProtectSystem=strict PrivateTmp=yes NoNewPrivileges=yes CacheDirectory=pemrender \
            Restart=on-failure KillSignal=SIGTERM; do
  grep -qx "$line" "$unit" || { echo "missing: $line" >&2; exit 1; }
done
grep -q -- '--cache-dir ${CACHE_DIRECTORY}' "$unit" || { echo "the cache dir is not CacheDirectory's" >&2; exit 1; }
# Above the deadline: the drain must finish before systemd's SIGKILL.
stop=$(sed -n 's/^TimeoutStopSec=\([0-9]*\)$/\1/p' "$unit")
deadline_ms=$(sed -n 's/^Environment=PEMRENDER_DEADLINE_MS=\([0-9]*\)$/\1/p' "$unit")
[ "$((stop * 1000))" -gt "$deadline_ms" ] || { echo "TimeoutStopSec=$stop is not above the ${deadline_ms} ms deadline" >&2; exit 1; }

sed "s#^ExecStart=/usr/bin/pemrender #ExecStart=$binary #" "$unit" > "$tmp/pemrender.service"
out=$(verify "$tmp/pemrender.service") || { echo "$out" >&2; exit 1; }
[ -z "$out" ] || { echo "systemd-analyze verify warns:" >&2; echo "$out" >&2; exit 1; }

# The check can fail: a misspelt key is reported.
mkdir "$tmp/bad"
sed 's/^ProtectSystem=/ProtectSystm=/' "$tmp/pemrender.service" > "$tmp/bad/pemrender.service"
bad=$(verify "$tmp/bad/pemrender.service" || true)
[ -n "$bad" ] || { echo "a misspelt key went unreported" >&2; exit 1; }
echo "systemd-analyze verify: pemrender.service clean (a misspelt copy is reported: $bad)"
