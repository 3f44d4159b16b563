#!/usr/bin/env bash
# pbvs_calibrate_camera on footage of the camera sim's chessboard (--mode chessboard), the
# arm moved through the views pbvs_calibration_poses plans by pbvs_send_robot_command, all as
# real processes on real LCM in a private network namespace:
#  1. the frames at rest at home only: refused (one orientation), exit 1, nothing written;
#  2. every 10th frame of the whole footage: PASS, and the XML's intrinsics within 1 % (px,
#     py) and 3 px (u0, v0) of the camera sim's, which its renderer projects with; the XML
#     is read back by a camera.yaml that names it.
#   calibrate_camera_test.sh BIN_DIR
set -euo pipefail
bin="$1"
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
if [ "${PBVS_IN_NETNS:-}" != 1 ]; then exec "$root/scripts/netns_run.sh" "$0" "$@"; fi
source "$root/tests/integration/bus_test_env.sh" calibrate_camera

mkdir -p "$out/frames"
"$bin/pbvs_robot_sim" > "$out/robot_sim.log" 2>&1 & robot=$!
"$bin/pbvs_camera_sim" --mode chessboard --save-frames "$out/frames" > "$out/camera_sim.log" 2>&1 & sim=$!
sleep 2
mkdir -p "$out/home"
cp $(find "$out/frames" -name '*.png' | sort | head -n 20) "$out/home/"
# The views pbvs_calibration_poses plans about the board's centre (camera_sim.yaml's X_BO),
# each held 1.5 s.
"$bin/pbvs_calibration_poses" --look-at 0.35,-0.07,0.015 > "$out/poses.txt" 2> "$out/poses.log" ||
  fail "pbvs_calibration_poses: $(cat "$out/poses.log")"
[ "$(wc -l < "$out/poses.txt")" -ge 10 ] || fail "expected at least 10 planned views: $(cat "$out/poses.log")"
while read -r pose; do
  "$bin/pbvs_send_robot_command" --joints "$pose" --duration 1.5 > /dev/null 2>&1 ||
    fail "pbvs_send_robot_command --joints $pose"
done < "$out/poses.txt"
kill -INT "$sim" "$robot"; wait "$sim" || true; wait "$robot" || true
frames=$(find "$out/frames" -name '*.png' | wc -l)
echo "footage: $frames frames of the chessboard"

# 1. One orientation only.
set +e
"$bin/pbvs_calibrate_camera" --images "$out/home" --board chessboard:9x6:0.009 \
  --out "$out/home.xml" > "$out/home.txt" 2> "$out/home.log"; status=$?
set -e
[ "$status" -eq 1 ] || fail "expected the home views refused (exit 1), got $status"
grep -q "clustered" "$out/home.log" || fail "no clustering reason: $(tail -n 2 "$out/home.log")"
[ ! -e "$out/home.xml" ] || fail "a refused calibration wrote its XML"

# 2. Every 10th frame of the jogged footage.
mkdir -p "$out/every10"
find "$out/frames" -name '*.png' | sort | awk 'NR % 10 == 0' | xargs -I{} cp {} "$out/every10/"
"$bin/pbvs_calibrate_camera" --images "$out/every10" --board chessboard:9x6:0.009 \
  --out "$out/calibrated.xml" --camera-name wrist --report "$out/report.md" \
  > "$out/calibrate.txt" 2> "$out/calibrate.log" || fail "calibration exited $?: $(tail -n 3 "$out/calibrate.log")"
cat "$out/calibrate.txt" | grep -v "^| render\|^| frame" | head -n 8
grep -q "verdict: PASS" "$out/calibrate.txt" || fail "no PASS verdict"
[ -s "$out/calibrated.xml" ] || fail "no XML written"
python3 - "$out/calibrated.xml" "$root/config/camera.yaml" <<'PY' || fail "intrinsics off the camera sim's"
import re, sys
xml = open(sys.argv[1]).read()
got = {k: float(re.search(r'<%s>([^<]+)</%s>' % (k, k), xml).group(1)) for k in ('px', 'py', 'u0', 'v0')}
yaml = open(sys.argv[2]).read()
truth = {k: float(re.search(r'\b%s:\s*([0-9.]+)' % k, yaml).group(1)) for k in ('px', 'py', 'u0', 'v0')}
print('calibrated', got, 'true', truth)
for k in ('px', 'py'):
    assert abs(got[k] - truth[k]) <= 0.01 * truth[k], k
for k in ('u0', 'v0'):
    assert abs(got[k] - truth[k]) <= 3.0, k
PY
rm -rf "$out"
echo "calibrate camera test passed"
