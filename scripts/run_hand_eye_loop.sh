#!/usr/bin/env bash
# Issue 12's hand-eye acceptance in closed loop: the camera sim's true X_EC is 3 mm and
# 2.5 deg off config/camera.yaml's (as in the calibrate_hand_eye test); pbvs_calibrate_hand_eye
# recovers it from the bus; then the whole loop runs three times against that true camera,
# the estimator and controller given (1) the true X_EC, (2) the calibrated one, (3) the
# uncalibrated camera.yaml, and the evaluation's figures are printed side by side.
#   scripts/run_hand_eye_loop.sh [BUILD_DIR] [DURATION_S]     (about 5 min at 60 s)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="$(cd "${1:-$root/build}" && pwd)"; duration="${2:-60}"
if [ "${PBVS_IN_NETNS:-}" != 1 ]; then exec "$root/scripts/netns_run.sh" "$0" "$build" "$duration"; fi
out="$(mktemp -d /tmp/pbvs_hand_eye_loop.XXXXXX)"
echo "hand-eye loop: calibrating (tests/integration/calibrate_hand_eye_test.sh) ..."
PBVS_HAND_EYE_KEEP="$out" bash "$root/tests/integration/calibrate_hand_eye_test.sh" "$build/bin" \
  > "$out/calibrate.txt" 2>&1 || { tail -n 20 "$out/calibrate.txt"; exit 1; }
grep "written X_EC" "$out/calibrate.txt"
for variant in true calibrated uncalibrated; do
  config="$out/config_$variant"
  cp -r "$root/config" "$config"
  cp "$out/camera_true.yaml" "$config/camera_true.yaml"
  # The sim renders with the true camera; everything else reads camera.yaml.
  sed -i 's#^camera: camera.yaml#camera: camera_true.yaml#' "$config/camera_sim.yaml"
  case "$variant" in
    true) cp "$out/camera_true.yaml" "$config/camera.yaml" ;;
    calibrated) cp "$out/camera_calibrated.yaml" "$config/camera.yaml" ;;
    uncalibrated) ;;
  esac
  echo "hand-eye loop: closed loop, camera.yaml X_EC $variant ($duration s) ..."
  "$root/sim/launch.sh" --build-dir "$build" --config "$config" --headless --duration "$duration" \
    --run-dir "$out/run_$variant" > "$out/run_$variant.txt" 2>&1 || { tail -n 20 "$out/run_$variant.txt"; exit 1; }
done
python3 - "$out" <<'PY'
import json, sys
out = sys.argv[1]
print("| camera.yaml X_EC | CONVERGED at (s) | true final error (mm / deg) | model RMS (mm) |")
print("|---|---|---|---|")
for v in ["true", "calibrated", "uncalibrated"]:
    e = json.load(open(f"{out}/run_{v}/evaluation.json"))
    conv = e.get("time_to_converged_s")
    print(f"| {v} | {conv if conv is not None else ('yes' if e['controller_converged'] else 'no')} | "
          f"{e['servo_final_error_mm']:.3f} / {e['servo_final_error_deg']:.3f} | {e['model_rmse_mm']:.3f} |")
PY
echo "hand-eye loop: runs in $out"
