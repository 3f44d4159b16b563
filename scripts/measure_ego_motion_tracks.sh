#!/usr/bin/env bash
# Lost feature tracks under fast excitation, constant-velocity against ego-motion-aided
# prediction, measured on the real processes: robot sim + camera sim + dot tracker +
# estimator + exciter (no controller), in a private network namespace, recorded with
# lcm-logger and counted from the log by pbvs_track_continuity. The variants differ only in
# the estimator config: config/estimator_paper_pairs.yaml (pose_ekf.ego_motion off) or
# config/estimator_ego_motion.yaml (on, 100x smaller process noise); the tracker, its
# default window settings and the motion are the same.
#
# The default motion is the fastest ellipse the arm follows within the robot sim's limits
# (robot_sim.yaml max_acceleration 5 rad/s^2): period 1.0 s, radii 2 x 1.5 cm needs up to
# 4.2 rad/s^2 at the elbow (0.66 rad/s). excite.yaml's 5 x 3 cm ellipse would need 8 rad/s^2
# at a 1.2 s period: the sim then saturates, the joints fall out of step, and the target
# sweeps out of the image, which measures the arm, not the prediction. The table's last
# column gives the peaks actually reached.
set -euo pipefail

usage() {
  cat <<'TXT'
usage: scripts/measure_ego_motion_tracks.sh [options]

  --duration S      seconds of ellipse per run, after the exciter's approach (default 60)
  --repetitions N   runs per variant (default 2)
  --period S        excitation ellipse period (default 1.0; config/excite.yaml has 4.0)
  --radii RX,RY     ellipse radii in m along x_B, y_B (default 0.02,0.015)
  --from S          count tracks and joint peaks from S s after the first image (default 5:
                    the exciter starts about 1 s in and approaches the ellipse for 3 s)
  --pose-after S    pose errors from S s after the first image (default 10)
  --out DIR         where the runs go (default: a new /tmp/pbvs_ego_tracks.XXXXXX)
  --build-dir DIR   where the binaries are (default: build/)
  -h, --help        this text
TXT
}

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
duration=60; repetitions=2; period=1.0; radii="0.02,0.015"; from=5; pose_after=10; out=""
build_dir="$root/build"
die() { echo "measure_ego_motion_tracks: $*" >&2; exit 2; }
is_number() { [[ "$1" =~ ^[0-9]+([.][0-9]+)?$ ]]; }
while [ $# -gt 0 ]; do
  case "$1" in -h|--help) usage; exit 0 ;; esac
  [ $# -ge 2 ] || die "$1: expected a value, received nothing"
  case "$1" in
    --duration) is_number "$2" || die "--duration: expected seconds, received '$2'"; duration="$2" ;;
    --repetitions) [[ "$2" =~ ^[1-9][0-9]*$ ]] || die "--repetitions: expected a count >= 1, received '$2'"; repetitions="$2" ;;
    --period) is_number "$2" || die "--period: expected seconds, received '$2'"; period="$2" ;;
    --radii) [[ "$2" =~ ^[0-9.]+,[0-9.]+$ ]] || die "--radii: expected RX,RY in m, received '$2'"; radii="$2" ;;
    --from) is_number "$2" || die "--from: expected seconds, received '$2'"; from="$2" ;;
    --pose-after) is_number "$2" || die "--pose-after: expected seconds, received '$2'"; pose_after="$2" ;;
    --out) out="$2" ;;
    --build-dir) build_dir="$2" ;;
    *) die "unknown option '$1' (see --help)" ;;
  esac
  shift 2
done
bin="$build_dir/bin"
for tool in pbvs_robot_sim pbvs_camera_sim pbvs_tracker pbvs_estimator pbvs_excite \
            pbvs_track_continuity; do
  [ -x "$bin/$tool" ] || die "$bin/$tool not found (build first: scripts/build.sh)"
done
out="${out:-$(mktemp -d /tmp/pbvs_ego_tracks.XXXXXX)}"
mkdir -p "$out"
out="$(cd "$out" && pwd)"

if [ "${PBVS_IN_NETNS:-}" != 1 ]; then
  exec "$root/scripts/netns_run.sh" "$0" --duration "$duration" --repetitions "$repetitions" \
    --period "$period" --radii "$radii" --from "$from" --pose-after "$pose_after" --out "$out" \
    --build-dir "$build_dir"
fi
export LCM_DEFAULT_URL="udpm://239.255.76.67:7667?ttl=0&recv_buf_size=8388608"
config="$root/config"

# A copy of a shipped config whose file references (key: relative path) point into config/.
with_absolute_paths() {  # file
  sed -E "s#^(robot|camera|target|estimator): ([^ ]+\.yaml)#\1: $config/\2#" "$1"
}
# Fails if a substitution that the measurement depends on did not happen.
require_line() {  # pattern file
  grep -qE "$1" "$2" || die "$2: expected a line matching '$1' (config layout changed?)"
}

excite="$out/excite_fast.yaml"
with_absolute_paths "$config/excite.yaml" |
  sed -E "s#^(  period:) [0-9.]+#\1 $period#; s#^(  radii:) \[[^]]*\]#\1 [$radii]#" > "$excite"
require_line "^  period: $period\b" "$excite"
require_line "^  radii: \[$radii\]" "$excite"
for variant in cv ego; do
  estimator_config=estimator_paper_pairs.yaml
  [ "$variant" = ego ] && estimator_config=estimator_ego_motion.yaml
  with_absolute_paths "$config/estimator_node.yaml" |
    sed -E "s#^estimator: [^ ]+#estimator: $config/$estimator_config#" > "$out/estimator_node_$variant.yaml"
  require_line "^estimator: $config/$estimator_config" "$out/estimator_node_$variant.yaml"
done

pids=()
start() {  # run_dir name command...
  local dir="$1" name="$2"; shift 2
  "$@" > "$dir/$name.log" 2>&1 &
  pids+=($!)
}
stop_all() {
  for pid in "${pids[@]}"; do kill -INT "$pid" 2>/dev/null || true; done
  for pid in "${pids[@]}"; do wait "$pid" 2>/dev/null || true; done
  pids=()
}
trap stop_all EXIT

# The exciter approaches the ellipse start for approach_time (3 s) first.
run_seconds=$(awk -v d="$duration" 'BEGIN { print d + 5 }')
logs=()
for rep in $(seq 1 "$repetitions"); do
  for variant in cv ego; do
    dir="$out/${variant}_$rep"
    mkdir -p "$dir"
    echo "run $variant $rep: $dir (load: $(cut -d' ' -f1-3 /proc/loadavg))"
    start "$dir" logger lcm-logger -q -f "$dir/run.lcmlog"
    start "$dir" robot_sim "$bin/pbvs_robot_sim"
    start "$dir" camera_sim "$bin/pbvs_camera_sim" --mode dots
    start "$dir" tracker "$bin/pbvs_tracker" --mode dots
    start "$dir" estimator "$bin/pbvs_estimator" --config "$out/estimator_node_$variant.yaml"
    sleep 1  # the estimator subscribes before the motion starts
    start "$dir" excite "$bin/pbvs_excite" --config "$excite" --duration "$run_seconds"
    sleep "$run_seconds"
    for pid in "${pids[@]}"; do
      kill -0 "$pid" 2>/dev/null && continue
      echo "a process exited early; its logs:"; tail -n 20 "$dir"/*.log
      exit 1
    done
    stop_all
    logs+=("${variant}_$rep=$dir/run.lcmlog")
  done
done
trap - EXIT

echo
echo "excitation: period $period s, radii [$radii] m, $duration s per run; load after: $(cut -d' ' -f1-3 /proc/loadavg)"
"$bin/pbvs_track_continuity" --from "$from" --pose-after "$pose_after" --json "$out/track_continuity.json" \
  "${logs[@]}"
echo "runs, configs and $out/track_continuity.json in $out"
