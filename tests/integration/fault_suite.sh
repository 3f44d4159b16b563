#!/usr/bin/env bash
# The fault suite: the whole loop as real processes (sim/launch.sh) in a private network
# namespace, attacked or disturbed one way per case, and what must hold checked from the
# recording and the processes' own reports.   fault_suite.sh BUILD_DIR CASE [ARG]
#
#   fuzz [N]     N (default 10000) hostile messages per subscribed channel while the loop runs
#                (pbvs_fuzz): no process dies, peak memory < 2x its idle peak, converges; then
#                every offline tool on the log with N more per channel inserted and on a log
#                with damaged bytes: no crash, the same evaluation as the clean log
#   one_packet   each kind of malformed or poisoned-stamp message once per channel, twice (in
#                EXCITE and in SERVO): no process dies, refusals counted, converges
#   rogue        once CONVERGED: unsigned commands, a second (signed) controller and a replay
#                of captured authentic messages: the arm moves < 1 mrad, both faults reported
#                on ROBOT_STATUS within 1 s
#   kill PROC    SIGKILL of PROC: the launcher exits non-zero naming it; the arm holds
#   stop         SIGSTOP for 1 s of each process in turn: no fault, recovers and converges
#   watchdog     SIGSTOP of the estimator for 5 s: the launcher names it as stopped producing
#   occlusion    the lens covered for 0.5 s in EXCITE and 5 s in SERVO: LOST through the
#                loss, the pose re-acquired with the kept model (no restart), no servo on a
#                pose from too few features or an unconverged model; converges afterwards
#   load         two CPU hogs on both cores for the whole run: every image tracked and every
#                frame processed (the processes' own counts), no HOLD or EXCITE chatter,
#                converges; the image-to-command p99 and what the recorder missed are printed
set -uo pipefail
build="$(cd "$1" && pwd)"; case_name="$2"; arg="${3:-}"
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
script="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)/$(basename "${BASH_SOURCE[0]}")"
if [ "${PBVS_IN_NETNS:-}" != 1 ]; then exec "$root/scripts/netns_run.sh" bash "$script" "$@"; fi
bin="$build/bin"
work="$(mktemp -d "/tmp/pbvs_fault_${case_name}.XXXXXX")"
run="$work/run"
launcher=""
hogs=()
cleanup() {
  for pid in "${hogs[@]}"; do kill "$pid" 2>/dev/null; done
  [ -n "$launcher" ] && kill -TERM "$launcher" 2>/dev/null && wait "$launcher" 2>/dev/null
}
trap cleanup EXIT

say() { echo "fault_suite $case_name: $*"; }
fail() {
  say "FAIL: $*"
  [ -f "$work/launch.out" ] && { echo "--- launcher:"; tail -n 25 "$work/launch.out" "$work/launch.err"; }
  echo "(run kept in $work)"
  exit 1
}
now_us() { date +%s%6N; }

# Starts the launcher for $1 s in the background with the remaining arguments.
launch() {
  local duration="$1"; shift
  "$root/sim/launch.sh" --build-dir "$build" --headless --duration "$duration" --run-dir "$run" \
    "$@" > "$work/launch.out" 2> "$work/launch.err" &
  launcher=$!
  for _ in $(seq 100); do
    grep -q "started watchdog" "$work/launch.out" 2>/dev/null && break
    kill -0 "$launcher" 2>/dev/null || fail "the launcher exited at start"
    sleep 0.1
  done
  export PBVS_BUS_KEY_FILE="$run/bus.key"
}
pid_of() { sed -n "s/^launch: started $1 (pid \([0-9]*\)).*/\1/p" "$work/launch.out"; }
# Waits for the launcher; sets launch_status.
finish() {
  launch_status=0
  wait "$launcher" || launch_status=$?
  launcher=""
}
# Waits up to $2 s for the controller to log reaching mode $1.
wait_for_mode() {
  for _ in $(seq "$(( $2 * 10 ))"); do
    grep -q -- "-> $1" "$run/controller.log" 2>/dev/null && return 0
    sleep 0.1
  done
  fail "the controller did not reach $1 within $2 s"
}
# The run's evaluation must show the usual result: converged, true error within the
# closed-loop test's bounds, model RMS < 1 mm. Extra python conditions may be passed.
expect_converged() {
  [ -f "$run/evaluation.json" ] || fail "no evaluation.json (the launcher did not evaluate)"
  python3 - "$run/evaluation.json" "$@" <<'PY' || fail "the run did not converge as usual (above)"
import json, sys
e = json.load(open(sys.argv[1]))
checks = [
    ("model RMS < 1 mm", e["model_rmse_mm"] is not None and e["model_rmse_mm"] < 1.0),
    ("controller CONVERGED", e["controller_converged"]),
    ("true final error <= 1 mm", e["servo_final_error_mm"] is not None and e["servo_final_error_mm"] <= 1.0),
    ("true final error <= 0.5 deg", e["servo_final_error_deg"] is not None and e["servo_final_error_deg"] <= 0.5),
]
for extra in sys.argv[2:]:
    checks.append((extra, eval(extra, {"e": e})))
for name, ok in checks:
    print(("ok   " if ok else "FAIL ") + name)
print(f"info model RMS {e['model_rmse_mm']} mm, true final error {e['servo_final_error_mm']} mm / "
      f"{e['servo_final_error_deg']} deg, latency p99 {e['latency_p99_ms']} ms, images not tracked {e['images_not_tracked']}, "
      f"dropped {e['dropped']}")
sys.exit(0 if all(ok for _, ok in checks) else 1)
PY
}
# The loop lost nothing, by the processes' own final counts: no gap in the images the tracker
# received, every frame of features it published received and processed by the estimator
# (the last one may be in flight at shutdown). The recording is not the judge here: the
# recorder (lcm-logger, the lowest priority) may miss a message under load (LCM 1.3.1 drops a
# fragmented message it cannot reassemble in time), which costs the recording, not the loop;
# what it missed is printed.
expect_nothing_lost() {
  local tracker_line estimator_line never tracked received processed before_start
  tracker_line="$(grep -h "images never received" "$run/tracker.log" | tail -n 1)"
  estimator_line="$(grep -h "frames .* received, .* processed" "$run/estimator.log" | tail -n 1)"
  never="$(sed -n 's/.*images never received \([0-9]*\).*/\1/p' <<< "$tracker_line")"
  tracked="$(sed -n 's/.*totals: frames \([0-9]*\),.*/\1/p' <<< "$tracker_line")"
  received="$(sed -n 's/.*frames \([0-9]*\) received, \([0-9]*\) processed.*/\1/p' <<< "$estimator_line")"
  processed="$(sed -n 's/.*frames \([0-9]*\) received, \([0-9]*\) processed.*/\2/p' <<< "$estimator_line")"
  # Frames exposed before the first ROBOT_STATUS the estimator ever had: the processes'
  # start-up race, which no load causes and no design could process.
  before_start="$(sed -n 's/.*(\([0-9]*\) before the first ROBOT_STATUS).*/\1/p' <<< "$estimator_line")"
  [ -n "$never" ] && [ -n "$tracked" ] && [ -n "$received" ] && [ -n "$processed" ] &&
    [ -n "$before_start" ] ||
    fail "expected the tracker's and the estimator's final counts in their logs, found '$tracker_line' and '$estimator_line'"
  say "loop: tracker received every image but $never, tracked $tracked; estimator received $received, processed $processed ($before_start exposed before the first ROBOT_STATUS)"
  [ "$never" -eq 0 ] || fail "the tracker never received $never image(s) the camera published"
  [ $(( tracked - received )) -le 1 ] || fail "the estimator received $received of the tracker's $tracked frames"
  [ $(( processed + before_start )) -eq "$received" ] ||
    fail "the estimator processed $processed of the $received frames it received ($before_start exposed before the first ROBOT_STATUS)"
  python3 - "$run/evaluation.json" <<'PY'
import json, sys
e = json.load(open(sys.argv[1]))
print(f"fault_suite: info the recording misses {e['dropped'].get('CAMERA_IMAGE')} image(s) and "
      f"{e['images_not_tracked']} feature frame(s) (the recorder's loss, not the loop's)")
PY
}
# Peak memory of a command (kB, children's max RSS) and its exit status: "KB STATUS".
measure() {
  python3 -c '
import resource, subprocess, sys
r = subprocess.run(sys.argv[1:], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
print(resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss, r.returncode)' "$@"
}
vmhwm() { sed -n 's/^VmHWM:[[:space:]]*\([0-9]*\) kB/\1/p' "/proc/$1/status" 2>/dev/null; }

case "$case_name" in
  fuzz)
    count="${arg:-10000}"
    launch 40
    sleep 4
    : > "$work/idle.txt"
    for name in robot_sim camera_sim tracker estimator controller; do
      echo "$name $(vmhwm "$(pid_of "$name")")" >> "$work/idle.txt"
    done
    "$bin/pbvs_fuzz" --count "$count" --rate 400 > "$work/fuzz.log" 2>&1 || fail "pbvs_fuzz failed: $(tail -n 2 "$work/fuzz.log")"
    tail -n 1 "$work/fuzz.log"
    finish
    [ "$launch_status" -eq 0 ] || fail "the launcher exited $launch_status under fuzzing: $(grep FAILED "$work/launch.err")"
    expect_converged
    # Peak memory at the end against the idle peak before the fuzzing.
    while read -r name idle; do
      peak=$(sed -n "s/^$name \([0-9]*\)$/\1/p" "$run/memory.txt")
      [ -n "$peak" ] && [ -n "$idle" ] || fail "no memory figure for $name"
      say "$name peak memory $peak kB (idle $idle kB, limit 2x)"
      [ "$peak" -lt $(( 2 * idle )) ] || fail "$name grew to $peak kB, idle $idle kB"
    done < "$work/idle.txt"
    # Offline tools: the log with N more per channel (every channel), and with damaged bytes.
    "$bin/pbvs_fuzz" --into "$run/run.lcmlog" --out "$work/fuzzed.lcmlog" --count "$count" \
      --channels all > "$work/fuzz_into.log" 2>&1 || fail "pbvs_fuzz --into failed: $(tail -n 2 "$work/fuzz_into.log")"
    cp "$run/run.lcmlog" "$work/damaged.lcmlog"
    size=$(stat -c %s "$work/damaged.lcmlog")
    for k in $(seq 40); do  # 40 runs of 64 random bytes spread over the file
      dd if=/dev/urandom of="$work/damaged.lcmlog" bs=1 count=64 seek=$(( (size / 41) * k )) conv=notrunc status=none
    done
    cp "$run/bus.key" "$work/bus.key"  # beside the copies: the tools check MACs with it
    cp "$run/run.lcmlog" "$work/clean.lcmlog"
    declare -A clean_peak
    for log in clean fuzzed damaged; do
      for tool in "pbvs_evaluate $work/$log.lcmlog --json $work/$log.json" "pbvs_log_check $work/$log.lcmlog" \
                  "pbvs_fault_check $work/$log.lcmlog" "pbvs_track_continuity $work/$log.lcmlog" \
                  "pbvs_check_robot_log $work/$log.lcmlog" "pbvs_compare_runs $run/run.lcmlog $work/$log.lcmlog" \
                  "pbvs_estimator --replay $work/$log.lcmlog --out $work/$log.replay.lcmlog --quiet"; do
        name="${tool%% *}"
        # shellcheck disable=SC2086
        read -r peak status <<< "$(measure $bin/$tool)"
        [ "$status" -ge 0 ] && [ "$status" -lt 128 ] || fail "$name crashed on the $log log (status $status)"
        if [ "$log" = clean ]; then
          clean_peak[$name]=$peak
          say "clean log: $name: exit $status, peak $peak kB"
        else
          say "$log log: $name: exit $status, peak $peak kB (clean log: ${clean_peak[$name]} kB, limit 2x)"
          [ "$peak" -lt $(( 2 * clean_peak[$name] )) ] || fail "$name used $peak kB on the $log log, ${clean_peak[$name]} kB on the clean one"
        fi
      done
    done
    python3 - "$work/clean.json" "$work/fuzzed.json" <<'PY' || fail "the fuzzed log does not evaluate as the clean one"
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
keys = ["model_rmse_mm", "servo_final_error_mm", "servo_final_error_deg", "controller_converged"]
diff = [k for k in keys if a[k] != b[k]]
print("ok   the fuzzed log evaluates as the clean one" if not diff else f"FAIL differs in {diff}")
sys.exit(1 if diff else 0)
PY
    ;;
  one_packet)
    launch 35
    wait_for_mode EXCITE 15
    "$bin/pbvs_fuzz" --one-packet --channels all > "$work/packets_excite.log" 2>&1 || fail "pbvs_fuzz --one-packet failed"
    wait_for_mode SERVO 25
    "$bin/pbvs_fuzz" --one-packet --channels all --seed 2 > "$work/packets_servo.log" 2>&1 || fail "pbvs_fuzz --one-packet failed"
    say "one-packet cases: $(tail -n 1 "$work/packets_excite.log") in EXCITE, as many in SERVO"
    finish
    [ "$launch_status" -eq 0 ] || fail "the launcher exited $launch_status: $(grep FAILED "$work/launch.err")"
    expect_converged
    # Every subscriber counted what it refused (its log says so, rate-limited).
    for name in robot_sim camera_sim tracker estimator controller; do
      n=$(grep -c -i -E "rejected|refused|ignoring" "$run/$name.log")
      say "$name logged $n refusal lines"
      [ "$n" -gt 0 ] || fail "$name logged no refusal"
    done
    ;;
  rogue)
    launch 40
    # Capture authentic messages early on, to replay them later.
    timeout 3 lcm-logger -q -c 'ROBOT_COMMAND|TARGET_MODEL|TARGET_POSE|ROBOT_STATUS' "$work/capture.lcmlog" > /dev/null 2>&1
    wait_for_mode CONVERGED 30
    sleep 1
    start=$(now_us)
    rogue_joints="0.3,-0.6,0.2,0.4,0.0"
    unsigned_at=$(now_us)
    "$bin/pbvs_send_robot_command" --joints "$rogue_joints" --rate 50 --duration 2 --unsigned > "$work/unsigned.log" 2>&1
    signed_at=$(now_us)
    "$bin/pbvs_send_robot_command" --joints "$rogue_joints" --rate 50 --duration 2 > "$work/signed.log" 2>&1
    # Replays: the early capture (seconds old: outside the time window) and a fresh one
    # played back at once (inside the window: refused by its sequence numbers).
    lcm-logplayer "$work/capture.lcmlog" > "$work/replay.log" 2>&1
    timeout 0.6 lcm-logger -q -c 'ROBOT_COMMAND|TARGET_MODEL|TARGET_POSE|ROBOT_STATUS' "$work/fresh.lcmlog" > /dev/null 2>&1
    lcm-logplayer "$work/fresh.lcmlog" >> "$work/replay.log" 2>&1
    stop=$(now_us)
    sleep 1
    finish
    [ "$launch_status" -eq 0 ] || fail "the launcher exited $launch_status: $(grep FAILED "$work/launch.err")"
    "$bin/pbvs_run_check" "$run/run.lcmlog" --still "$start:$stop" --max-motion 0.001 || fail "the arm moved"
    "$bin/pbvs_run_check" "$run/run.lcmlog" --flag unauthenticated --after "$unsigned_at" --within 1 || fail "unsigned commands not reported in time"
    "$bin/pbvs_run_check" "$run/run.lcmlog" --flag second_publisher --after "$signed_at" --within 1 || fail "the second controller not reported in time"
    grep -q "behind this receiver's clock" "$run/robot_sim.log" || fail "the old captures were not refused by the time window"
    grep -q "replayed" "$run/robot_sim.log" "$run/controller.log" "$run/estimator.log" || fail "the fresh captures were not refused as replays"
    expect_converged
    ;;
  kill)
    proc="${arg:-estimator}"
    launch 60 --fault-grace 2.5 --no-evaluate
    wait_for_mode SERVO 25
    sleep 1
    pid="$(pid_of "$proc")"
    [ -n "$pid" ] || fail "no pid for $proc in the launch output"
    killed_at=$(now_us)
    kill -KILL "$pid"
    finish
    [ "$launch_status" -ne 0 ] || fail "the launcher exited 0 after $proc died"
    grep -q "$proc died" "$work/launch.err" || fail "the launcher did not name $proc"
    case "$proc" in
      camera_sim|tracker|estimator) "$bin/pbvs_fault_check" "$run/run.lcmlog" || fail "no HOLD in time, or the arm moved" ;;
      controller)  # the robot's command expiry (0.1 s) holds the arm
        "$bin/pbvs_run_check" "$run/run.lcmlog" --still "$(( killed_at + 400000 )):$(now_us)" --max-motion 0.001 || fail "the arm moved after the controller died" ;;
    esac
    ;;
  stop)
    launch 45
    wait_for_mode EXCITE 15
    sleep 2
    for name in robot_sim camera_sim tracker estimator controller; do
      pid="$(pid_of "$name")"
      kill -STOP "$pid"; sleep 1; kill -CONT "$pid"
      say "stopped $name for 1 s"
      sleep 3
    done
    finish
    [ "$launch_status" -eq 0 ] || fail "the launcher exited $launch_status after 1-s stops: $(grep -E "FAULT|FAILED" "$work/launch.err")"
    expect_converged
    ;;
  watchdog)
    launch 40 --no-evaluate
    wait_for_mode EXCITE 15
    pid="$(pid_of estimator)"
    kill -STOP "$pid"
    for _ in $(seq 80); do kill -0 "$launcher" 2>/dev/null || break; sleep 0.1; done
    kill -CONT "$pid" 2>/dev/null
    finish
    cat "$work/launch.err"
    [ "$launch_status" -ne 0 ] || fail "the launcher exited 0 with the estimator stopped"
    grep -q "FAULT: estimator stopped producing TARGET_POSE" "$work/launch.err" || fail "the launcher did not name the estimator"
    ;;
  occlusion)
    # From the first frame: 0.5 s at 2 s (EXCITE), 5 s at 9 s (SERVO or CONVERGED). The pose
    # is re-acquired with the kept model when the features are back (docs/DESIGN.md, "Safe
    # recovery"); the controller never servoes on a pose from too few features.
    launch 45 --camera-sim-args "--occlude 2:0.5,9:5"
    finish
    [ "$launch_status" -eq 0 ] || fail "the launcher exited $launch_status: $(grep -E "FAULT|FAILED" "$work/launch.err")"
    grep -q "re-acquired the pose after" "$run/estimator.log" || fail "the pose was not re-acquired with the kept model"
    ! grep -q "re-initialising" "$run/estimator.log" || fail "the estimator threw the model away: $(grep re-initialising "$run/estimator.log" | head -n 1)"
    grep "re-acquired the pose after" "$run/estimator.log" | while read -r line; do say "$line"; done
    "$bin/pbvs_run_check" "$run/run.lcmlog" --servo-safety 4 --modes || fail "servoed on a guess"
    expect_converged
    ;;
  load)
    for _ in 1 2; do (while :; do :; done) & hogs+=($!); done
    say "two CPU hogs running (pids ${hogs[*]})"
    launch 60
    finish
    [ "$launch_status" -eq 0 ] || fail "the launcher exited $launch_status: $(grep -E "FAULT|FAILED" "$work/launch.err")"
    "$bin/pbvs_run_check" "$run/run.lcmlog" --max-holds 0 --max-excites-after-servo 0 || fail "the loop chattered"
    # How the launcher could protect the loop on this machine (priorities, receive buffers).
    grep -E "^launch: (real-time|SCHED_FIFO|cannot raise|--priority|raised net|net.core)" "$work/launch.out" |
      while read -r line; do say "$line"; done
    expect_nothing_lost
    expect_converged
    ;;
  *)
    echo "fault_suite: expected a case (fuzz, one_packet, rogue, kill, stop, watchdog, occlusion, load), received '$case_name'" >&2
    exit 2 ;;
esac
say "passed (run in $work)"
rm -rf "$work"
