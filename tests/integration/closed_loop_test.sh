#!/usr/bin/env bash
# The whole loop as real processes in a private network namespace, for DURATION s of sim
# (default 60), through sim/launch.sh: then checks the evaluation (model RMS < 1 mm, the
# controller CONVERGED with a true final error <= 1 mm and 0.5 deg, the image-to-command
# latency measured, every image that reached the bus tracked, no process died), the
# operator's view (operator_view_checks.sh) and that `pbvs_estimator --replay` of the
# recording reproduces the live estimates. The latency is printed, not judged: its 5 ms p99
# target is checked on a quiet machine (docs/RESULTS.md), not by a test on a shared one.
#   closed_loop_test.sh BUILD_DIR [DURATION]
set -euo pipefail
build="$1"; duration="${2:-60}"
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
if [ "${PBVS_IN_NETNS:-}" != 1 ]; then exec "$root/scripts/netns_run.sh" "$0" "$@"; fi
run="$(mktemp -d /tmp/pbvs_closed_loop.XXXXXX)"
"$root/sim/launch.sh" --build-dir "$build" --headless --duration "$duration" --run-dir "$run" \
  | tee "$run/launch.out"
python3 - "$run/evaluation.json" <<'PY'
import json, sys
e = json.load(open(sys.argv[1]))
checks = [
    ("model RMS < 1 mm", e["model_rmse_mm"] is not None and e["model_rmse_mm"] < 1.0),
    ("controller CONVERGED", e["controller_converged"]),
    ("true final error <= 1 mm", e["servo_final_error_mm"] is not None and e["servo_final_error_mm"] <= 1.0),
    ("true final error <= 0.5 deg", e["servo_final_error_deg"] is not None and e["servo_final_error_deg"] <= 0.5),
    ("latency measured", e["latency_p99_ms"] is not None),
    # An image lost on the bus for every receiver (the recorder missed it too: a loaded
    # machine dropping a 307 kB datagram) is not the loop's; every other image must have its
    # feature frame.
    ("every image on the bus tracked (no more untracked images than the recording lacks)",
     e["images_not_tracked"] <= (e["dropped"].get("CAMERA_IMAGE") or 0)),
]
for name, ok in checks:
    print(("ok   " if ok else "FAIL ") + name)
if e["latency_p99_ms"] is not None:
    print(f"info latency image on the bus -> command p99 {e['latency_p99_ms']:.2f} ms (target 5 ms)")
print(f"info images missing from the recording (not the loop): {e['dropped'].get('CAMERA_IMAGE')}, "
      f"images without a feature frame: {e['images_not_tracked']}")
sys.exit(0 if all(ok for _, ok in checks) else 1)
PY
# The operator's view: a live status line at least once a second, status.json, every log
# line timed, the report in Markdown and as one HTML page that a real browser renders with
# every image, and the Python example's model error equal to pbvs_evaluate's.
bash "$root/tests/integration/operator_view_checks.sh" "$build" "$run" "$duration"
"$build/bin/pbvs_estimator" --replay "$run/run.lcmlog" --out "$run/replay.lcmlog" --quiet
"$build/bin/pbvs_compare_runs" "$run/run.lcmlog" "$run/replay.lcmlog"
echo "closed loop test passed; run in $run"
