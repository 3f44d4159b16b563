#!/usr/bin/env bash
# Kills the estimator mid-run: the controller must be in HOLD within 250 ms of the last
# pose, the arm must hold (true joint motion < 1 mrad after that), and the launcher must
# exit non-zero naming the estimator.   fault_test.sh BUILD_DIR [KILL_AFTER_S]
set -euo pipefail
build="$1"; kill_after="${2:-12}"
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
if [ "${PBVS_IN_NETNS:-}" != 1 ]; then exec "$root/scripts/netns_run.sh" "$0" "$@"; fi
run="$(mktemp -d /tmp/pbvs_fault.XXXXXX)"
"$root/sim/launch.sh" --build-dir "$build" --duration 60 --fault-grace 2.5 --run-dir "$run" \
  --no-evaluate > "$run/launch.out" 2> "$run/launch.err" &
launcher=$!
sleep "$kill_after"
estimator=$(sed -n 's/^launch: started estimator (pid \([0-9]*\)).*/\1/p' "$run/launch.out")
[ -n "$estimator" ] || { echo "FAIL: no estimator pid in the launch output"; cat "$run/launch.out"; exit 1; }
kill -KILL "$estimator"
status=0; wait "$launcher" || status=$?
cat "$run/launch.out" "$run/launch.err"
[ "$status" -ne 0 ] || { echo "FAIL: the launcher exited 0 after the estimator died"; exit 1; }
grep -q "estimator died" "$run/launch.err" || { echo "FAIL: the launcher did not name the estimator"; exit 1; }
"$build/bin/pbvs_fault_check" "$run/run.lcmlog"
echo "fault test passed; run in $run"
