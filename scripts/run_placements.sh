#!/usr/bin/env bash
# Runs the real closed loop (sim/launch.sh: robot sim, OSMesa camera sim, dot tracker,
# estimator, controller, each a process on LCM inside a private network namespace) once per
# target placement and tabulates the runs: converged or not, when, the true final error, and
# what PBVS_STATUS said at the end. The placements are the default scene, the two the issue
# measured and four more across the home view; --arm ur5e runs the 6-DOF arm's scenario.
#
#   scripts/run_placements.sh [--arm crs|ur5e] [--duration S] [--out DIR] [--only NAME,...]
#
# Every run goes to DIR/<name>/ (logs, run.lcmlog, evaluation.json); the table to
# DIR/placements.md and stdout. Needs a build (scripts/build.sh) and root (or user namespaces)
# for scripts/netns_run.sh.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
arm="crs"; duration=60; out=""; only=""

usage() { sed -n '2,12p' "$0" | sed 's/^# \{0,1\}//'; }
die() { echo "run_placements: $*" >&2; exit 2; }
while [ $# -gt 0 ]; do
  case "$1" in
    --arm) [ $# -ge 2 ] || die "--arm: expected crs or ur5e"; arm="$2"; shift 2 ;;
    --duration) [[ "${2:-}" =~ ^[0-9]+$ ]] || die "--duration: expected whole seconds, received '${2:-}'"; duration="$2"; shift 2 ;;
    --out) [ -n "${2:-}" ] || die "--out: expected a directory"; out="$2"; shift 2 ;;
    --only) [ -n "${2:-}" ] || die "--only: expected names"; only="$2"; shift 2 ;;
    -h|--help) usage; exit 0 ;;
    *) usage >&2; die "unknown option '$1'" ;;
  esac
done

# name x y z yaw_deg (m, deg): the target's pose X_BO, rpy [yaw, 0, 0].
case "$arm" in
  crs)
    suffix=""
    placements=(
      "default 0.35 -0.07 0.015 20"
      "issue_yaw45 0.39 -0.02 0.015 45"
      "issue_yaw20 0.38 -0.03 0.015 20"
      "issue_yaw75 0.39 -0.02 0.015 75"
      "near_left 0.335 -0.08 0.015 -60"
      "far_yaw120 0.41 -0.08 0.015 120"
      "right_yaw-150 0.36 0.00 0.015 -150"
    ) ;;
  ur5e)
    suffix="_ur5e"
    placements=(
      "ur5e_default 0.374 -0.07 0.015 20"
      "ur5e_yaw-100 0.40 -0.03 0.015 -100"
    ) ;;
  *) die "--arm: expected crs or ur5e, received '$arm'" ;;
esac

for tool in pbvs_launch_plan pbvs_evaluate; do
  [ -x "$root/build/bin/$tool" ] || die "expected build/bin/$tool: run scripts/build.sh first"
done
out="${out:-$root/runs/placements-$arm-$(date +%Y%m%d-%H%M%S)}"
mkdir -p "$out/config/scenarios" || die "--out: cannot create '$out'"
config="$root/config"
table="$out/placements.md"
{
  echo "| placement | X_BO (m), yaw (deg) | converged | CONVERGED at (s) | true final error (mm) | (deg) | end mode | reason |"
  echo "|---|---|---|---|---|---|---|---|"
} > "$table"

json_field() {  # FILE KEY: a scalar of pbvs_evaluate's JSON (numbers, true/false, strings)
  python3 -c '
import json, sys
v = json.load(open(sys.argv[1])).get(sys.argv[2])
if v is None: print("n/a")
elif isinstance(v, bool): print("yes" if v else "no")
elif isinstance(v, float): print(f"{v:.3f}")
else: print(v)' "$1" "$2"
}

for entry in "${placements[@]}"; do
  read -r name x y z yaw <<< "$entry"
  if [ -n "$only" ] && [[ ",$only," != *",$name,"* ]]; then continue; fi
  # The placement: the shipped camera sim config with another X_BO (its relative paths made
  # absolute, since the variant lives outside config/), and a scenario naming it.
  cat > "$out/config/camera_sim_$name.yaml" <<YAML
extends: $config/camera_sim$suffix.yaml
camera: $config/camera.yaml
robot: $config/robot$suffix.yaml
target: $config/target.yaml
X_BO: {translation: [$x, $y, $z], rpy_deg: [$yaw, 0.0, 0.0]}
YAML
  cat > "$out/config/scenarios/$name.yaml" <<YAML
name: $name
kind: closed_loop
duration: $duration
robot_sim: $config/robot_sim$suffix.yaml
camera_sim: $out/config/camera_sim_$name.yaml
tracker: $config/tracker.yaml
estimator: $config/estimator_node$suffix.yaml
controller: $config/controller$suffix.yaml
YAML
  echo "run_placements: $name: X_BO [$x, $y, $z] m, yaw $yaw deg, $duration s"
  status=0
  "$root/scripts/netns_run.sh" "$root/sim/launch.sh" --headless --config "$out/config" \
    --scenario "$name" --run-dir "$out/$name" > "$out/$name.launch.log" 2>&1 || status=$?
  evaluation="$out/$name/evaluation.json"
  if [ ! -f "$evaluation" ]; then
    echo "| $name | [$x, $y], $yaw | launch failed (exit $status, see $name.launch.log) | | | | | |" >> "$table"
    continue
  fi
  converged="$(json_field "$evaluation" controller_converged)"
  echo "| $name | [$x, $y], $yaw | $converged | $(json_field "$evaluation" time_to_converged_s) |" \
       "$(json_field "$evaluation" servo_final_error_mm) | $(json_field "$evaluation" servo_final_error_deg) |" \
       "$(json_field "$evaluation" final_mode) | $(json_field "$evaluation" final_reason) |" >> "$table"
  tail -n 1 "$table"
done
echo
cat "$table"
echo "run_placements: runs and the table in $out"
