#!/usr/bin/env bash
# Bad input on the tracker's bus: images whose byte count does not match width x height are
# rejected and counted (and produce no IMAGE_FEATURES), good ones are still answered, and
# the tracker keeps running.   tracker_bad_image_test.sh BIN_DIR
set -euo pipefail
bin="$1"
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
if [ "${PBVS_IN_NETNS:-}" != 1 ]; then exec "$root/scripts/netns_run.sh" "$0" "$@"; fi
export LCM_DEFAULT_URL="udpm://239.255.76.67:7667?ttl=0&recv_buf_size=8388608"
out="$(mktemp -d)"; trap 'rm -rf "$out"' EXIT
"$bin/pbvs_bus_key" "$out/bus.key" 2>/dev/null  # this run's key; the tools find it beside the log
export PBVS_BUS_KEY_FILE="$out/bus.key"
cd "$root"
lcm-logger -q -f "$out/bus.lcmlog" & logger=$!
"$bin/pbvs_tracker" > "$out/tracker.log" 2>&1 & tracker=$!
sleep 1
"$bin/pbvs_send_image" --bad-size --count 4
"$bin/pbvs_send_image" --count 2
sleep 1
kill -0 "$tracker" || { echo "FAIL: the tracker died"; cat "$out/tracker.log"; exit 1; }
kill -INT "$tracker"; wait "$tracker"
kill -INT "$logger"; wait "$logger" || true
cat "$out/tracker.log"
grep -q "rejected a CAMERA_IMAGE: .*expected" "$out/tracker.log" || { echo "FAIL: no rejection logged"; exit 1; }
grep -q "rejected images 4" "$out/tracker.log" || { echo "FAIL: expected 4 rejected images"; exit 1; }
"$bin/pbvs_log_check" "$out/bus.lcmlog" > "$out/check.txt" || true
cat "$out/check.txt"
grep -q "| IMAGE_FEATURES | 2 | 0 |" "$out/check.txt" || { echo "FAIL: expected 2 IMAGE_FEATURES (the good images only)"; exit 1; }
grep -q "| CAMERA_IMAGE | 6 | 4 |" "$out/check.txt" || { echo "FAIL: expected 6 images, 4 invalid, in the log"; exit 1; }
echo "tracker bad-image test passed"
