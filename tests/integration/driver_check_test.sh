#!/usr/bin/env bash
# pbvs_driver_check on real processes over real LCM in a private network namespace: it must
# pass the robot sim, and fail each of three drivers broken on purpose
# (tests/robot_driver/broken_driver_main.cpp) naming the rule the flaw breaks, while the
# rules the flaw leaves alone still pass.
#   driver_check_test.sh BIN_DIR
set -euo pipefail
bin="$1"
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
if [ "${PBVS_IN_NETNS:-}" != 1 ]; then exec "$root/scripts/netns_run.sh" "$0" "$@"; fi
source "$root/tests/integration/bus_test_env.sh" driver_check

# check NAME COMMAND EXPECTED_EXIT: runs the check, its report in $out/NAME.txt.
check() {
  local name="$1" command="$2" want="$3" code=0
  "$bin/pbvs_driver_check" --driver "$command" --driver-log "$out/$name.log" \
    > "$out/$name.txt" 2> "$out/$name.err" || code=$?
  cat "$out/$name.txt"
  [ "$code" = "$want" ] || fail "$name: pbvs_driver_check exited $code, expected $want"
}
# The rules that measure time (a status gap, the stamps' error, the health period) can miss on
# a loaded machine, which this test must pass on: for a driver that should pass, they are
# reported when they miss, not judged; every other rule must pass (and its behaviour is what
# the broken drivers below are caught by).
timing_rules='^FAIL  (ROBOT_STATUS at >= |PBVS_HEALTH at least every |encoder stamps are read times)'
# passes_but_timing NAME: exit 0 or 1, and any FAIL line is a timing rule's.
passes_but_timing() {
  local name="$1" command="$2" code=0
  "$bin/pbvs_driver_check" --driver "$command" --driver-log "$out/$name.log" \
    > "$out/$name.txt" 2> "$out/$name.err" || code=$?
  cat "$out/$name.txt"
  [ "$code" = 0 ] || [ "$code" = 1 ] || fail "$name: pbvs_driver_check exited $code, expected 0"
  if grep "^FAIL" "$out/$name.txt" | grep -Ev "$timing_rules" | grep -q .; then
    fail "$name: a rule other than the timing ones failed"
  fi
  if grep -Eq "$timing_rules" "$out/$name.txt"; then
    echo "note: $name: a timing rule missed (loaded machine?): $(grep -E "$timing_rules" "$out/$name.txt" | head -1)"
  fi
  grep -q "^PASS  HOLD within" "$out/$name.txt" || fail "$name: no PASS for HOLD on silence"
}
# failed NAME RULE: the report says RULE failed.
failed() { grep -q "^FAIL  $2" "$out/$1.txt" || fail "$1: no FAIL line for '$2'"; }
passed() { grep -q "^PASS  $2" "$out/$1.txt" || fail "$1: no PASS line for '$2'"; }

echo "== the robot sim"
passes_but_timing sim "$bin/pbvs_robot_sim"

echo "== ignores the expiry"
check expiry "$bin/pbvs_broken_driver --flaw expiry" 1
failed expiry "stale commands"
failed expiry "HOLD within"
passed expiry "commands with a NaN angle rejected"
passed expiry "encoder stamps are read times"

echo "== acts on NaN"
check nan "$bin/pbvs_broken_driver --flaw nan" 1
failed nan "commands with a NaN angle rejected"
passed nan "start guard"
passed nan "commands with the wrong joint count"
passed nan "stale commands"
passed nan "encoder stamps are read times"

echo "== stamps with the send time"
check send_stamp "$bin/pbvs_broken_driver --flaw send_stamp" 1
failed send_stamp "encoder stamps are read times"
passed send_stamp "commands with a NaN angle rejected"
passed send_stamp "stale commands"

echo "== the arm driver template over TCP to the arm emulator"
passes_but_timing arm_tcp "$bin/pbvs_arm_emulator --listen tcp:127.0.0.1:7700 & exec $bin/pbvs_arm_driver --arm tcp:127.0.0.1:7700"

echo "== the arm driver template over a serial line (a pseudo-terminal)"
# A pty's kernel hop each way has its own latency, so its stamps' error (half the round trip
# at worst) is one of the timing rules that may miss.
passes_but_timing arm_pty "$bin/pbvs_arm_emulator --pty $out/arm_pty & exec $bin/pbvs_arm_driver --arm serial:$out/arm_pty:115200"
grep -q "link serial $out/arm_pty at 115200 baud" "$out/arm_pty.log" || fail "arm_pty: not over the serial link"

echo "== a driver that never speaks, and bad usage"
code=0
"$bin/pbvs_driver_check" --driver "sleep 30" > "$out/silent.txt" 2>&1 || code=$?
[ "$code" = 1 ] || fail "silent driver: exit $code, expected 1"
grep -q "^FAIL  ROBOT_STATUS within" "$out/silent.txt" || fail "silent driver: no FAIL for the first status"
code=0
"$bin/pbvs_driver_check" > "$out/usage.txt" 2>&1 || code=$?
[ "$code" = 2 ] && grep -q "driver: expected the driver's command" "$out/usage.txt" ||
  fail "no --driver: exit $code, $(cat "$out/usage.txt" | head -2)"

rm -rf "$out"
echo "driver_check: PASS"
