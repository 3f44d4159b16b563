#!/usr/bin/env bash
# pbvs_calibrate_hand_eye against a camera sim whose true X_EC is 3.2 mm and 2.5 deg away
# from config/camera.yaml's, all as real processes on real LCM in a private network
# namespace: robot sim, camera sim (chessboard mode, the true X_EC), the calibrator (given
# camera.yaml's intrinsics and X_EC), and the arm moved through pbvs_calibration_poses' views
# by pbvs_send_robot_command. The X_EC written must be the sim's, not camera.yaml's.
#   calibrate_hand_eye_test.sh BIN_DIR
set -euo pipefail
bin="$1"
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
if [ "${PBVS_IN_NETNS:-}" != 1 ]; then exec "$root/scripts/netns_run.sh" "$0" "$@"; fi
source "$root/tests/integration/bus_test_env.sh" calibrate_hand_eye

# The sim's true camera: camera.yaml with X_EC moved by (2, -2, 1.5) mm and (2, 1, -1) deg.
sed -e 's/^  translation: \[0.0, 0.045, 0.03\]/  translation: [0.002, 0.043, 0.0315]/' \
    -e 's/^  rpy_deg: \[90.0, 0.0, 0.0\]/  rpy_deg: [92.0, 1.0, -1.0]/' config/camera.yaml > "$out/camera_true.yaml"
grep -q "translation: \[0.002, 0.043, 0.0315\]" "$out/camera_true.yaml" || fail "could not make the true camera"
cp config/camera.yaml "$out/camera.yaml"
# The shipped camera sim config with the true camera and the chessboard (its other files
# named by absolute path).
sed -E -e "s#^(bus|robot|target): ([^ ]+)#\1: $root/config/\2#" -e 's#^camera: [^ ]+#camera: camera_true.yaml#' \
    -e 's#^mode: .*#mode: chessboard#' config/camera_sim.yaml > "$out/camera_sim.yaml"

"$bin/pbvs_robot_sim" > "$out/robot_sim.log" 2>&1 & robot=$!
"$bin/pbvs_camera_sim" --config "$out/camera_sim.yaml" > "$out/camera_sim.log" 2>&1 & sim=$!
"$bin/pbvs_calibrate_hand_eye" --board chessboard:9x6:0.009 --samples 10 --camera "$out/camera.yaml" \
  --out "$out/camera.yaml" --emc "$out/eMc.yaml" --timeout 30 > "$out/report.txt" 2> "$out/calibrate.log" & calibrate=$!
sleep 1
"$bin/pbvs_calibration_poses" --look-at 0.35,-0.07,0.015 > "$out/poses.txt" 2> "$out/poses.log" ||
  fail "pbvs_calibration_poses"
while read -r pose; do
  kill -0 "$calibrate" 2>/dev/null || break
  "$bin/pbvs_send_robot_command" --joints "$pose" --duration 1.5 > /dev/null 2>&1 || fail "pbvs_send_robot_command"
  # Each pbvs_send_robot_command is a publisher of its own: the robot follows the next only
  # once the last has been silent for stream_takeover_s (1.5 s, bus.yaml); the arm holds.
  sleep 1.6
done < "$out/poses.txt"
set +e; wait "$calibrate"; status=$?; set -e
kill -INT "$sim" "$robot"; wait "$sim" || true; wait "$robot" || true
[ "$status" -eq 0 ] || fail "the calibrator exited $status"
cat "$out/report.txt" | grep -v "^| image"
[ -s "$out/eMc.yaml" ] || fail "no eMc file"
python3 - "$out/camera.yaml" "$out/camera_true.yaml" <<'PY' || fail "X_EC is not the sim's"
import math, re, sys
def xec(path):
    text = open(path).read()
    block = text[text.index('\nX_EC:'):]
    t = [float(v) for v in re.search(r'translation: \[([^\]]+)\]', block).group(1).split(',')]
    r = [math.radians(float(v)) for v in re.search(r'rpy_deg: \[([^\]]+)\]', block).group(1).split(',')]
    return t, r
def rot(rpy):
    (a, b, c) = rpy  # R = Rz(a) Ry(b) Rx(c)
    ca, sa, cb, sb, cc, sc = math.cos(a), math.sin(a), math.cos(b), math.sin(b), math.cos(c), math.sin(c)
    return [[ca*cb, ca*sb*sc - sa*cc, ca*sb*cc + sa*sc], [sa*cb, sa*sb*sc + ca*cc, sa*sb*cc - ca*sc], [-sb, cb*sc, cb*cc]]
(t1, r1), (t2, r2) = xec(sys.argv[1]), xec(sys.argv[2])
R1, R2 = rot(r1), rot(r2)
trace = sum(R1[k][i] * R2[k][i] for i in range(3) for k in range(3))
angle = math.degrees(math.acos(max(-1.0, min(1.0, (trace - 1) / 2))))
dist = 1e3 * math.dist(t1, t2)
print(f'written X_EC against the sim\'s true one: {dist:.3f} mm, {angle:.3f} deg')
assert dist < 1.5 and angle < 0.3
PY
grep -q "pixel_noise_std" "$out/camera.yaml" || fail "the rest of camera.yaml was not kept"
# scripts/run_hand_eye_loop.sh runs the closed loop with what this test calibrated.
if [ -n "${PBVS_HAND_EYE_KEEP:-}" ]; then
  cp "$out/camera.yaml" "$PBVS_HAND_EYE_KEEP/camera_calibrated.yaml"
  cp "$out/camera_true.yaml" "$PBVS_HAND_EYE_KEEP/camera_true.yaml"
fi
rm -rf "$out"
echo "calibrate hand-eye test passed"
