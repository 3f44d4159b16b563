#!/usr/bin/env bash
# The main job: installs the dependencies, builds, and runs the paper's decoupled-EKF
# scenario (section V.B) in the offline experiment runner, printing its tables.
# Extra arguments go to pbvs_experiment (e.g. --trials 10 --json results.json).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/scripts/install_deps.sh"
"$root/scripts/build.sh"
cd "$root"
exec "$root/build/bin/pbvs_experiment" paper_dekf "$@"
