#!/usr/bin/env bash
# Real-process test of pbvs_robot_sim in a private network namespace: while lcm-logger
# records, pbvs_send_robot_command sends good commands, then NaN ones, one-joint-short ones
# and expired ones; the sim is stopped with SIGTERM (must exit 0) and pbvs_check_robot_log
# checks the recording: ROBOT_STATUS and SIM_ROBOT_TRUTH at ~100 Hz, every bad command
# rejected or stale and counted, the arm at the good target and holding after the timeout,
# encoders within half a count of the truth.
#   robot_sim_process_test.sh BIN_DIR [OUT_DIR]
set -euo pipefail
bin="$(cd "$1" && pwd)"
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
script="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)/$(basename "${BASH_SOURCE[0]}")"

for tool in unshare ip lcm-logger; do
  if ! command -v "$tool" > /dev/null; then
    echo "robot_sim_process_test: needs '$tool' (util-linux, iproute2, liblcm-bin)" >&2
    exit 1
  fi
done
if [ "${PBVS_IN_NETNS:-}" != 1 ]; then
  exec "$root/scripts/netns_run.sh" bash "$script" "$@"
fi

keep_out=1
out="${2:-}"
if [ -z "$out" ]; then
  out="$(mktemp -d /tmp/pbvs_robot_sim_test.XXXXXX)"
  keep_out=0  # a temp dir is removed on success, kept for a look on failure
fi
mkdir -p "$out"
"$bin/pbvs_bus_key" "$out/bus.key" 2>/dev/null  # this run's key; the tools find it beside the log
export PBVS_BUS_KEY_FILE="$out/bus.key"
export LCM_DEFAULT_URL="udpm://239.255.76.67:7667?ttl=0"

logger_pid=""
sim_pid=""
cleanup() {
  for pid in $sim_pid $logger_pid; do kill -TERM "$pid" 2> /dev/null || true; done
  for pid in $sim_pid $logger_pid; do wait "$pid" 2> /dev/null || true; done
}
trap cleanup EXIT
fail() {
  echo "robot_sim_process_test: $*" >&2
  echo "--- robot sim log:" >&2
  cat "$out/robot_sim.log" >&2 || true
  exit 1
}

lcm-logger -q -f "$out/robot_sim.lcmlog" > "$out/logger.log" 2>&1 &
logger_pid=$!
"$bin/pbvs_robot_sim" --config "$root/config/robot_sim.yaml" > "$out/robot_sim.log" 2>&1 &
sim_pid=$!
# The start line comes once the sim has subscribed; give a loaded machine up to 5 s.
for _ in $(seq 50); do
  grep -q "ROBOT_COMMAND -> ROBOT_STATUS" "$out/robot_sim.log" && break
  kill -0 "$sim_pid" 2> /dev/null || fail "pbvs_robot_sim exited at start"
  sleep 0.1
done
grep -q "ROBOT_COMMAND -> ROBOT_STATUS" "$out/robot_sim.log" || fail "no start line within 5 s"
sleep 0.2

target="0.3,-0.3,0.3,0.2,0.5"  # rad; reached in < 0.7 s at 2-3 rad/s and 5 rad/s^2
send() { "$bin/pbvs_send_robot_command" --joints "$target" "$@" >> "$out/sender.log" 2>&1; }
# Each sender is a new stream: the sim follows one at a time and lets another take over only
# after 1.5 s (bus.yaml stream_takeover_s) of silence, hence the pauses.
pause() { sleep 1.7; }
send --rate 50 --duration 1.2            # 60 good commands: track to the target
pause; send --rate 10 --duration 0.5 --nan      # 5 rejected (NaN); the timeout expires meanwhile
pause; send --rate 10 --duration 0.3 --wrong-count  # 3 rejected (4 joints)
pause; send --rate 10 --duration 0.3 --age 1    # 3 stale (1 s old)
pause
# A second controller while the first one commands: refused and counted, the arm not moved
# by it; then unsigned commands: refused as unauthenticated.
send --rate 50 --duration 1.0 &
first=$!
sleep 0.3
"$bin/pbvs_send_robot_command" --joints "0.6,-0.3,0.3,0.2,0.5" --rate 10 --duration 0.3 \
  >> "$out/sender.log" 2>&1
wait "$first"
pause; send --rate 10 --duration 0.3 --unsigned
sleep 0.3

kill -TERM "$sim_pid"
sim_rc=0
wait "$sim_pid" || sim_rc=$?
sim_pid=""
[ "$sim_rc" -eq 0 ] || fail "pbvs_robot_sim exited $sim_rc on SIGTERM, expected 0"
kill -INT "$logger_pid"
wait "$logger_pid" || true
logger_pid=""

grep -q "rejected ROBOT_COMMAND" "$out/robot_sim.log" || fail "no rejection logged"
grep -q "second publisher" "$out/robot_sim.log" || fail "the second publisher was not reported"
# 60 + 5 + 3 + 3 + ~50 commands; rejected 5 + 3; stale: the timeouts and the 3 expired ones;
# the second controller's ~3 and the 3 unsigned ones refused.
"$bin/pbvs_check_robot_log" "$out/robot_sim.lcmlog" \
  --status-rate 100 --truth-rate 100 --rate-tolerance 0.1 \
  --min-received 110 --min-rejected 8 --min-stale 4 --min-foreign 2 --min-unauthenticated 3 \
  --final-mode holding --final-position "$target" --position-tolerance 1e-4 \
  --max-encoder-error 5.01e-5 || fail "the recording failed its checks (above)"
if [ "$keep_out" -eq 1 ]; then
  echo "robot_sim_process_test: OK (recording and logs in $out)"
else
  rm -rf "$out"
  echo "robot_sim_process_test: OK"
fi
