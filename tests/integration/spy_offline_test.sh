#!/usr/bin/env bash
# lcm-spy ready offline (issue 14): the whole loop with --spy inside a private network
# namespace (no network at all) under a virtual display (Xvfb) starts lcm-spy with the
# project's types and jchart2d, fetched at build time, and spy runs to the end of the run.
#   spy_offline_test.sh BUILD_DIR [DURATION]
set -euo pipefail
build="$1"; duration="${2:-15}"
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
if [ -z "${DISPLAY:-}" ]; then
  command -v xvfb-run >/dev/null || { echo "FAIL: expected xvfb-run (Debian package xvfb)"; exit 1; }
  exec xvfb-run -a -s "-screen 0 1280x1024x24" "$0" "$@"
fi
if [ "${PBVS_IN_NETNS:-}" != 1 ]; then exec "$root/scripts/netns_run.sh" "$0" "$@"; fi
fail() { echo "FAIL: $*"; exit 1; }
ip route get 1.1.1.1 >/dev/null 2>&1 && fail "expected no route out of the namespace"
run="$(mktemp -d /tmp/pbvs_spy_offline.XXXXXX)"
"$root/sim/launch.sh" --build-dir "$build" --headless --spy --no-evaluate --no-status \
  --duration "$duration" --run-dir "$run" > "$run/launch.out" 2>&1 || {
  tail -n 20 "$run/launch.out"; fail "the run with --spy failed (see $run)"; }
grep -q "started spy" "$run/launch.out" || fail "spy was not started"
if grep -q -E "Exception|spy: expected" "$run/spy.log"; then
  head -n 20 "$run/spy.log"; fail "lcm-spy reported an error"
fi
echo "ok   lcm-spy ran $duration s offline in the namespace under $DISPLAY with the project's types"
echo "spy offline test passed; run in $run"
