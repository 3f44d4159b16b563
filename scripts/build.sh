#!/usr/bin/env bash
# Configures (Release, Ninja) and builds pbvs-dekf into build/ with at most 2 jobs.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
jobs="${PBVS_JOBS:-2}"
cmake -S "$root" -B "$root/build" -G Ninja -DCMAKE_BUILD_TYPE="${PBVS_BUILD_TYPE:-Release}" >/dev/null
ninja -C "$root/build" -j "$jobs"
