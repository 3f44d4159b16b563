#!/usr/bin/env bash
# The main job: installs the dependencies, builds, and runs the whole closed loop in
# simulation, headless, for the scenario's 60 s (robot sim, OSMesa camera sim, tracker,
# decoupled-EKF estimator, PBVS controller, lcm-logger) inside a private network namespace,
# then prints the evaluation summary and the paths of the plots.
# Extra arguments go to sim/launch.sh (e.g. --duration 30, --run-dir DIR).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/scripts/install_deps.sh"
"$root/scripts/build.sh"
exec "$root/scripts/netns_run.sh" "$root/sim/launch.sh" --headless "$@"
