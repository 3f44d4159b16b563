#!/usr/bin/env bash
# Multi-process test of the simulated sensors and the tracker: robot sim + camera sim +
# tracker + the excitation command source, in a private network namespace, recorded with
# lcm-logger and then checked from the log (rates, drops, encoders vs truth, tracked
# features vs SIM_TRUTH).
#   sim_pipeline_test.sh BIN_DIR [MODE=dots|apriltag] [DURATION_S=20] [OUT_DIR]
set -euo pipefail
bin="$1"; mode="${2:-dots}"; duration="${3:-20}"
out="${4:-$(mktemp -d /tmp/pbvs_sim_pipeline.XXXXXX)}"
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
mkdir -p "$out"

if [ "${PBVS_IN_NETNS:-}" != 1 ]; then
  exec "$root/scripts/netns_run.sh" "$0" "$@"
fi
export LCM_DEFAULT_URL="udpm://239.255.76.67:7667?ttl=0&recv_buf_size=8388608"
"$bin/pbvs_bus_key" "$out/bus.key" 2>/dev/null  # this run's key; the tools find it beside the log
export PBVS_BUS_KEY_FILE="$out/bus.key"
cd "$root"

pids=()
start() {  # name, command...
  local name="$1"; shift
  "$@" > "$out/$name.log" 2>&1 &
  pids+=($!)
  echo "started $name (pid $!)"
}
stop_all() {
  for pid in "${pids[@]}"; do kill -INT "$pid" 2>/dev/null || true; done
  for pid in "${pids[@]}"; do wait "$pid" 2>/dev/null || true; done
}
trap stop_all EXIT

start logger lcm-logger -q -f "$out/sim.lcmlog"
start robot_sim "$bin/pbvs_robot_sim"
start camera_sim "$bin/pbvs_camera_sim" --mode "$mode"
start tracker "$bin/pbvs_tracker" --mode "$mode"
start excite "$bin/pbvs_excite" --duration "$((duration + 5))"
sleep "$((duration + 5))"
for pid in "${pids[@]}"; do
  if ! kill -0 "$pid" 2>/dev/null; then
    echo "a process exited early; its logs:"; tail -n 20 "$out"/*.log
    exit 1
  fi
done
stop_all
trap - EXIT
echo "logs and recording in $out"
# The rates only have to show that every stage streams: on a loaded machine the camera sim
# skips frames whose truth is late and the tracker drops stale images (latest-frame), which
# is by design. Their nominal rates are measured figures (README), not a test; what must
# hold under any load is that nothing published is lost on the way (--max-image-drops 0)
# and that what arrives is right.
"$bin/pbvs_log_check" "$out/sim.lcmlog" --json "$out/check.json" \
  --min-rate ROBOT_STATUS=80,SIM_ROBOT_TRUTH=80,CAMERA_IMAGE=20,SIM_TRUTH=20,IMAGE_FEATURES=20 \
  --max-image-drops 0 --max-encoder-error 0.0005 --max-track-rms 0.3 --max-track-max 1.0
