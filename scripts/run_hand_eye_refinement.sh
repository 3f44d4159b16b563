#!/usr/bin/env bash
# Issue 22's acceptance of the online hand-eye refinement on REAL PROCESSES: the whole loop
# (sim/launch.sh --headless inside scripts/netns_run.sh, as run_demo.sh runs it; one log per
# process in each run directory) with camera.yaml's X_EC told wrong to the estimator and the
# controller only, by --translation m and --rotation-deg deg in random directions drawn from
# each seed (scripts/hand_eye_refinement.py perturb: X_EC_told = X_EC_true * X_CC', the
# error in C, as the in-process study's scenario option hand_eye_error puts it); the camera
# sim renders with the true X_EC (camera_true.yaml), as scripts/run_hand_eye_loop.sh does.
# Per run it prints, and writes to RUN_DIR/summary.txt (figures in summary.json), one line:
# the told error, whether and when CONVERGED came and the true final error (pbvs_evaluate's
# evaluation.json), when TARGET_MODEL's hand_eye_state became REFINED and the refined X_EC's
# error against the true one (run.lcmlog through tools/pbvs_log.py), the last
# hand_eye_message. At the end, the table of every run (OUT/summary.md).
#
#   scripts/run_hand_eye_refinement.sh [--translation M] [--rotation-deg D] [--seeds 1,2,3]
#       [--duration S] [--out DIR] [--build-dir DIR] [--estimator-config FILE]
#       [--controller-config FILE] [-- EXTRA sim/launch.sh ARGS]
#   --estimator-config / --controller-config: another file of config/ for the scenario's
#       estimator or controller (e.g. estimator_node_fixed_hand_eye.yaml and
#       controller_plain_cone.yaml: the loop as it was before the online refinement)
#
# e.g. the acceptance (3 runs each, about 65 s a run at 60 s):
#   scripts/run_hand_eye_refinement.sh --translation 0.002 --rotation-deg 0.4 --seeds 1,2,3
#   scripts/run_hand_eye_refinement.sh --translation 0.005 --rotation-deg 2 --seeds 1,2,3
#   scripts/run_hand_eye_refinement.sh --translation 0.010 --rotation-deg 5 --seeds 1,2,3
#   scripts/run_hand_eye_refinement.sh --seeds 1,2        # the true X_EC: no regression
# Exit status: 0 if every run's launcher succeeded and every run ended CONVERGED, 1 if not,
# 2 for bad arguments.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
me="run_hand_eye_refinement"

usage() { awk 'NR > 1 && !/^#/ { exit } NR > 1 { sub(/^# ?/, ""); print }' "$0"; }
die() { echo "$me: $*" >&2; exit 2; }
is_number() { [[ "$1" =~ ^[0-9]+([.][0-9]+)?([eE][-+]?[0-9]+)?$ ]]; }
need_value() { [ $# -ge 2 ] && [ -n "$2" ] || die "$1: expected a value, received nothing"; }

translation=0; rotation_deg=0; seeds="1"; duration=60; out=""; build="$root/build"; extra=()
estimator_config=""; controller_config=""
original_args=("$@")
while [ $# -gt 0 ]; do
  case "$1" in
    --translation) need_value "$@"; is_number "$2" || die "--translation: expected metres >= 0 (e.g. 0.005), received '$2'"
      awk -v t="$2" 'BEGIN { exit !(t <= 0.1) }' || die "--translation: expected at most 0.1 m (is '$2' in mm? the unit is m)"
      translation="$2"; shift 2 ;;
    --rotation-deg) need_value "$@"; is_number "$2" || die "--rotation-deg: expected degrees >= 0 (e.g. 2), received '$2'"
      awk -v r="$2" 'BEGIN { exit !(r < 180) }' || die "--rotation-deg: expected less than 180 deg, received '$2'"
      rotation_deg="$2"; shift 2 ;;
    --seeds|--seed) need_value "$@"; [[ "$2" =~ ^[0-9]+(,[0-9]+)*$ ]] || die "$1: expected a seed or a list like 1,2,3, received '$2'"
      seeds="$2"; shift 2 ;;
    --duration) need_value "$@"; is_number "$2" || die "--duration: expected seconds, received '$2'"
      awk -v d="$2" 'BEGIN { exit !(d >= 5) }' || die "--duration: expected at least 5 s, received '$2'"
      duration="$2"; shift 2 ;;
    --out) need_value "$@"; out="$2"; shift 2 ;;
    --build-dir) need_value "$@"; build="$2"; shift 2 ;;
    --estimator-config|--controller-config) need_value "$@"
      [[ "$2" =~ ^[A-Za-z0-9_.-]+\.yaml$ ]] && [ -f "$root/config/$2" ] \
        || die "$1: expected the name of a YAML file in config/ (e.g. estimator_node_fixed_hand_eye.yaml), received '$2'"
      if [ "$1" = --estimator-config ]; then estimator_config="$2"; else controller_config="$2"; fi; shift 2 ;;
    --) shift; extra=("$@"); break ;;
    -h|--help) usage; exit 0 ;;
    *) usage >&2; die "unknown option '$1'" ;;
  esac
done
[ -d "$build" ] || die "--build-dir: expected the build directory, received '$build' (not found)"
build="$(cd "$build" && pwd)"
for tool in pbvs_estimator pbvs_controller pbvs_camera_sim pbvs_evaluate; do
  [ -x "$build/bin/$tool" ] || die "expected $build/bin/$tool: build first (scripts/build.sh)"
done
[ -f "$build/lcm_types/python/pbvs/__init__.py" ] || die "expected the generated Python types in $build/lcm_types/python (build first)"
python3 -c 'import yaml' 2>/dev/null || die "expected PyYAML for python3 (Debian: python3-yaml)"

# Everything below runs in one private network namespace (each run's LCM traffic stays here).
if [ "${PBVS_IN_NETNS:-}" != 1 ]; then
  exec "$root/scripts/netns_run.sh" "$0" "${original_args[@]}"
fi

if [ -z "$out" ]; then out="$(mktemp -d /tmp/pbvs_hand_eye_refinement.XXXXXX)"; fi
mkdir -p "$out" || die "--out: cannot create '$out'"
out="$(cd "$out" && pwd)"
case "$out/" in "$root"/*) die "--out: expected a directory outside the repository (runs are large), received '$out'" ;; esac

helper="$root/scripts/hand_eye_refinement.py"
tag="t$(awk -v t="$translation" 'BEGIN { printf "%g", 1e3 * t }')mm_r${rotation_deg}deg"
[ -n "$estimator_config" ] && tag="${tag}_${estimator_config%.yaml}"
[ -n "$controller_config" ] && tag="${tag}_${controller_config%.yaml}"
IFS=, read -r -a seed_list <<< "$seeds"
echo "$me: X_EC told wrong by $translation m / $rotation_deg deg, seeds ${seeds}, $duration s a run; runs in $out"
failures=0; run_dirs=()
for seed in "${seed_list[@]}"; do
  label="${tag}_s${seed}"
  run="$out/$label"
  [ -e "$run" ] && die "$run exists: pass another --out (a run directory is never overwritten)"
  config="$run/config"
  mkdir -p "$run"
  cp -r "$root/config" "$config"
  # The sim renders with the true camera; the estimator and controller read camera.yaml.
  cp "$root/config/camera.yaml" "$config/camera_true.yaml"
  sed -i 's#^camera: camera.yaml#camera: camera_true.yaml#' "$config/camera_sim.yaml"
  grep -q '^camera: camera_true.yaml' "$config/camera_sim.yaml" \
    || die "$config/camera_sim.yaml: expected a line 'camera: camera.yaml' to point at camera_true.yaml"
  for f in estimator_node.yaml controller.yaml; do
    grep -q '^camera: camera.yaml' "$config/$f" || die "$config/$f: expected it to read camera.yaml"
  done
  scenario="$config/scenarios/closed_loop.yaml"
  if [ -n "$estimator_config" ]; then
    sed -i "s#^estimator: ../estimator_node.yaml#estimator: ../$estimator_config#" "$scenario"
    grep -q "^estimator: ../$estimator_config" "$scenario" || die "$scenario: expected a line 'estimator: ../estimator_node.yaml' to replace"
  fi
  if [ -n "$controller_config" ]; then
    sed -i "s#^controller: ../controller.yaml#controller: ../$controller_config#" "$scenario"
    grep -q "^controller: ../$controller_config" "$scenario" || die "$scenario: expected a line 'controller: ../controller.yaml' to replace"
  fi
  if [ "$translation" = 0 ] && [ "$rotation_deg" = 0 ]; then
    echo "$me: [$label] camera.yaml X_EC: the true one"
  else
    python3 "$helper" perturb "$config/camera_true.yaml" "$config/camera.yaml" \
      --translation "$translation" --rotation-deg "$rotation_deg" --seed "$seed" | sed "s/^/$me: [$label] /"
  fi
  echo "$me: [$label] launching (sim/launch.sh --headless --duration $duration ${extra[*]:-}); launcher output in $run/launch.txt"
  set +e
  "$root/sim/launch.sh" --build-dir "$build" --config "$config" --headless --duration "$duration" \
    --run-dir "$run" "${extra[@]}" > "$run/launch.txt" 2>&1 &
  launch_pid=$!
  # Progress: the status line every 10 s (status.json, the launcher's pbvs_status).
  elapsed=0
  while kill -0 "$launch_pid" 2>/dev/null; do
    sleep 1; elapsed=$((elapsed + 1))
    if [ $((elapsed % 10)) = 0 ] && [ -s "$run/status.json" ]; then
      python3 - "$run/status.json" <<'PY' | sed "s/^/$me: [$label] /" || true
import json, sys
try:
    s = json.load(open(sys.argv[1]))
except Exception:
    sys.exit(0)
c, e, m = s.get("controller", {}), s.get("estimator", {}), s.get("model", {})
print(f"t = {s.get('elapsed_s', 0):.0f} s: controller {c.get('mode')} ({c.get('reason')}), "
      f"estimator {e.get('status')} ({e.get('features_used')} features), model std max "
      f"{1e3 * (m.get('std_max_m') or 0):.3f} mm{' converged' if m.get('converged') else ''}"
      f"{', ' + s['alert'] if s.get('alert') else ''}: {c.get('message', '')[:110]}")
PY
    fi
  done
  wait "$launch_pid"; launch_status=$?
  set -e
  [ "$launch_status" = 0 ] || { echo "$me: [$label] the launcher exited $launch_status:"; grep -E "FAULT|died|FAILED" "$run/launch.txt" | sed "s/^/$me: [$label]   /" || true; }
  python3 "$helper" summarize "$run" --true-camera "$config/camera_true.yaml" \
    --told-camera "$config/camera.yaml" --launch-status "$launch_status" --label "$label" \
    --types "$build/lcm_types/python" | sed "s/^/$me: /" || echo "$me: [$label] summary failed"
  run_dirs+=("$run")
  if [ "$launch_status" != 0 ] || ! python3 -c 'import json,sys; sys.exit(0 if json.load(open(sys.argv[1]))["converged_at_end"] else 1)' "$run/summary.json" 2>/dev/null; then
    failures=$((failures + 1))
  fi
done
python3 "$helper" table "${run_dirs[@]}" | tee -a "$out/summary.md"
cat "${run_dirs[@]/%//summary.txt}" >> "$out/summary.txt" 2>/dev/null || true
echo "$me: runs in $out (summary.md, summary.txt; each run's logs, status.json, report.md, summary.txt)"
[ "$failures" = 0 ] || { echo "$me: $failures of ${#seed_list[@]} runs did not end CONVERGED or their launcher failed"; exit 1; }
