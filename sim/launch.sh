#!/usr/bin/env bash
# Launches the whole pbvs-dekf system: robot (sim or driver), camera (sim or driver),
# tracker, estimator, PBVS controller and lcm-logger, each logging to its own file in a run
# directory; optionally the viewer and lcm-spy. Stops everything cleanly on Ctrl-C/SIGTERM
# or after --duration; if any process dies, records for --fault-grace seconds more (so the
# log shows how the rest reacted), stops the rest and exits non-zero naming it. At the end
# of a simulated run it prints the evaluation summary (pbvs_evaluate).
set -uo pipefail

usage() {
  cat <<'TXT'
usage: sim/launch.sh [options]

  --duration S          stop after S seconds (default: run until Ctrl-C; --headless uses
                        the scenario's duration)
  --headless            stop after the scenario's duration; no viewer or spy unless asked
                        for with --viewer or --spy
  --scenario NAME       closed-loop scenario in CONFIG/scenarios/ (default: closed_loop)
  --config DIR          config directory (default: the repository's config/)
  --run-dir DIR         where logs and the recording go (default: runs/<date-time>/)
  --lcm-url URL         LCM URL for every process (default: $LCM_DEFAULT_URL, else LCM's
                        default multicast group with a large receive buffer)
  --robot-driver CMD    run CMD instead of pbvs_robot_sim (speaks ROBOT_COMMAND/ROBOT_STATUS)
  --camera-driver CMD   run CMD instead of pbvs_camera_sim (publishes CAMERA_IMAGE), e.g.
                        "build/bin/pbvs_camera --source v4l2:/dev/video0" (docs/hardware.md)
  --viewer              also start pbvs_viewer (needs a display)
  --spy                 also start lcm-spy with the project's types (needs a display)
  --fault-grace S       keep recording S seconds after a process dies (default 1)
  --grace S             SIGINT-to-SIGKILL grace when stopping (default 3)
  --no-evaluate         do not run pbvs_evaluate at the end
  --priority MODE       auto (default): SCHED_FIFO for the real-time path (robot, camera,
                        tracker, estimator, controller, logger) where permitted, else nice,
                        else normal priority, saying which; or fifo, nice, none
  --no-watchdog         do not stop the run when a process stops producing its output
  --no-status           no live status line (pbvs_status) and no status.json
  --camera-sim-args A   extra arguments for pbvs_camera_sim (e.g. "--occlude 12:3")
  --only LIST           start only these parts on this host, comma separated, of robot,
                        camera, tracker, estimator, controller, logger (e.g. "camera,tracker"
                        here, "robot,estimator,controller,logger" on the other host); the
                        watchdog watches only them. Every host needs the same --bus-key and
                        an LCM URL with ttl=1 (docs/hardware.md "Several hosts")
  --bus-key FILE        sign with this key (copied to every host, mode 0600) instead of a
                        fresh one per run
  --build-dir DIR       where the binaries are (default: build/)
  -h, --help            this text
TXT
}

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
duration=""; headless=0; scenario="closed_loop"; config_dir="$root/config"; run_dir=""
lcm_url="${LCM_DEFAULT_URL:-udpm://239.255.76.67:7667?ttl=0&recv_buf_size=8388608}"
robot_driver=""; camera_driver=""; viewer=0; spy=0; fault_grace=1; grace=3; evaluate=1
build_dir="$root/build"
priority="auto"; watchdog=1; live_status=1; camera_sim_args=""; only=""; bus_key=""

die() { echo "launch: $*" >&2; exit 2; }
need_value() { [ $# -ge 2 ] && [ -n "$2" ] || die "$1: expected a value, received nothing"; }
is_number() { [[ "$1" =~ ^[0-9]+([.][0-9]+)?$ ]]; }

while [ $# -gt 0 ]; do
  case "$1" in
    --duration) need_value "$@"; is_number "$2" || die "--duration: expected seconds, received '$2'"; duration="$2"; shift 2 ;;
    --headless) headless=1; shift ;;
    --scenario) need_value "$@"; scenario="$2"; shift 2 ;;
    --config) need_value "$@"; config_dir="$2"; shift 2 ;;
    --run-dir) need_value "$@"; run_dir="$2"; shift 2 ;;
    --lcm-url) need_value "$@"; lcm_url="$2"; shift 2 ;;
    --robot-driver) need_value "$@"; robot_driver="$2"; shift 2 ;;
    --camera-driver) need_value "$@"; camera_driver="$2"; shift 2 ;;
    --viewer) viewer=1; shift ;;
    --spy) spy=1; shift ;;
    --fault-grace) need_value "$@"; is_number "$2" || die "--fault-grace: expected seconds, received '$2'"; fault_grace="$2"; shift 2 ;;
    --grace) need_value "$@"; is_number "$2" || die "--grace: expected seconds, received '$2'"; grace="$2"; shift 2 ;;
    --no-evaluate) evaluate=0; shift ;;
    --build-dir) need_value "$@"; build_dir="$2"; shift 2 ;;
    --priority) need_value "$@"; case "$2" in auto|fifo|nice|none) priority="$2" ;; *) die "--priority: expected auto, fifo, nice or none, received '$2'" ;; esac; shift 2 ;;
    --no-watchdog) watchdog=0; shift ;;
    --no-status) live_status=0; shift ;;
    --camera-sim-args) need_value "$@"; camera_sim_args="$2"; shift 2 ;;
    --only) need_value "$@"; only="$2"; shift 2 ;;
    --bus-key) need_value "$@"; bus_key="$2"; shift 2 ;;
    -h|--help) usage; exit 0 ;;
    *) usage >&2; die "unknown option '$1'" ;;
  esac
done

# --only: the parts this host runs (all when empty).
if [ -n "$only" ]; then
  for part in ${only//,/ }; do
    case "$part" in robot|camera|tracker|estimator|controller|logger) ;;
      *) die "--only: expected parts among robot,camera,tracker,estimator,controller,logger, received '$part'" ;;
    esac
  done
fi
want() { [ -z "$only" ] || [[ ",$only," == *",$1,"* ]]; }
if [ -n "$bus_key" ] && [ ! -r "$bus_key" ]; then
  die "--bus-key: expected a readable key file (pbvs_bus_key FILE makes one), received '$bus_key'"
fi

bin="$build_dir/bin"
[ -d "$config_dir" ] || die "--config: expected a directory, received '$config_dir' (not found)"
for tool in pbvs_launch_plan pbvs_bus_key pbvs_timestamp pbvs_status pbvs_watchdog pbvs_tracker pbvs_estimator pbvs_controller pbvs_evaluate; do
  [ -x "$bin/$tool" ] || die "expected $bin/$tool: build first (scripts/build.sh) or pass --build-dir"
done
command -v lcm-logger >/dev/null || die "expected lcm-logger on PATH (Debian package liblcm-bin)"

# Validate the scenario and every config file before starting anything.
plan="$("$bin/pbvs_launch_plan" --config-dir "$config_dir" --scenario "$scenario")" || exit 2
eval "$plan"
if [ -z "$duration" ] && [ "$headless" = 1 ]; then duration="$PBVS_DURATION"; fi

run_dir="${run_dir:-$root/runs/$(date +%Y%m%d-%H%M%S)}"
mkdir -p "$run_dir" || die "--run-dir: cannot create '$run_dir'"
export LCM_DEFAULT_URL="$lcm_url"
# A fresh key per run (mode 0600): every process signs what it publishes and refuses what
# the key did not sign, so nothing outside this run can command the arm (docs/DESIGN.md,
# "Authentication"). Offline tools find it beside run.lcmlog.
if [ -n "$bus_key" ]; then
  # The key every host of the run shares: a copy beside the recording for the offline tools.
  cp "$bus_key" "$run_dir/bus.key" && chmod 600 "$run_dir/bus.key" || die "--bus-key: cannot copy '$bus_key'"
else
  "$bin/pbvs_bus_key" "$run_dir/bus.key" || die "cannot create the run's bus key $run_dir/bus.key"
fi
export PBVS_BUS_KEY_FILE="$run_dir/bus.key"
echo "launch: scenario '$scenario' ($PBVS_SCENARIO_FILE), run directory $run_dir"
echo "launch: LCM_DEFAULT_URL=$LCM_DEFAULT_URL"
if [ -n "$only" ]; then
  echo "launch: this host runs: $only"
  [ -n "$bus_key" ] || echo "launch: WARNING: --only without --bus-key: this host's fresh key is not the other hosts'; every message between them will be refused (pass the same --bus-key on every host)"
fi
# Start-up checks of the network: the multicast route, ttl, and the receive buffer for images.
if [ -x "$bin/pbvs_net_check" ]; then
  net_check_args=(--lcm-url "$LCM_DEFAULT_URL" --camera "$config_dir/camera.yaml")
  { want tracker || [ "$viewer" = 1 ] || { want logger && [ -z "$only" ]; }; } && net_check_args+=(--images)
  [ -n "$only" ] && net_check_args+=(--several-hosts)
  "$bin/pbvs_net_check" "${net_check_args[@]}" 2>&1 | sed 's/^/launch: /'
fi

# The real-time path gets the CPU first, so a loaded machine delays other work, not the loop
# (docs/DESIGN.md, "Load"). SCHED_FIFO where permitted (root or CAP_SYS_NICE; the kernel's RT
# throttling still leaves 5 % to everything else), else a lower nice value, else nothing.
# The order follows the loop's deadlines: the robot's 1 kHz servo first, then the controller,
# the estimator and tracker, the camera, the logger.
priority_mode="none"
case "$priority" in
  auto|fifo)
    if command -v chrt >/dev/null && chrt -f 1 true 2>/dev/null; then priority_mode="fifo"
    elif [ "$priority" = fifo ]; then die "--priority fifo: SCHED_FIFO is not permitted here (needs root or CAP_SYS_NICE)"
    elif nice -n -1 true 2>/dev/null; then priority_mode="nice"
    fi ;;
  nice)
    nice -n -1 true 2>/dev/null || die "--priority nice: a negative nice value is not permitted here (needs root or CAP_SYS_NICE)"
    priority_mode="nice" ;;
esac
case "$priority_mode" in
  fifo) echo "launch: real-time path at SCHED_FIFO (robot 30, controller 25, estimator 20, tracker 20, camera 15, logger 10)" ;;
  nice) echo "launch: SCHED_FIFO not permitted: real-time path at nice -10 (logger -5)" ;;
  none) [ "$priority" = none ] && echo "launch: --priority none: every process at normal priority" \
          || echo "launch: cannot raise priorities (needs root or CAP_SYS_NICE): the loop runs at normal priority and may miss deadlines on a loaded machine" ;;
esac
with_priority() {  # fifo priority, command...: becomes the command under the chosen policy
  local rt="$1"; shift
  case "$priority_mode" in  # exec: the launcher's pid for it is the process itself
    fifo) exec chrt -f "$rt" "$@" ;;
    nice) exec nice -n "$([ "$rt" -le 10 ] && echo -5 || echo -10)" "$@" ;;
    *) exec "$@" ;;
  esac
}

# Camera images are ~300 kB: a receive buffer smaller than a few of them drops images when a
# receiver is briefly late. LCM asks for recv_buf_size; the kernel caps it at rmem_max.
requested_buf=$(sed -n 's/.*recv_buf_size=\([0-9]*\).*/\1/p' <<< "$LCM_DEFAULT_URL")
rmem_max=$(cat /proc/sys/net/core/rmem_max 2>/dev/null || echo 0)
if [ -n "$requested_buf" ] && [ "$rmem_max" -lt "$requested_buf" ]; then
  if sysctl -q -w net.core.rmem_max="$requested_buf" 2>/dev/null; then
    echo "launch: raised net.core.rmem_max from $rmem_max to $requested_buf for the receive buffers"
  else
    echo "launch: net.core.rmem_max is $rmem_max bytes, below the $requested_buf the LCM URL asks for (raising it needs root): images may be dropped under load"
  fi
fi

names=(); pids=()
# Every line of a process's log carries its time: ours time their own lines (std::cerr, see
# lib/runtime/timed_log.h); pbvs_timestamp times the rest (a program that is not ours,
# lcm-logger or a hardware driver, and what a library prints past std::cerr) and passes
# timed lines as they are. The pid kept is the process's own.
start() {  # name, fifo priority (0: none), command...
  local name="$1" rt="$2"; shift 2
  if [ "$rt" -gt 0 ]; then
    with_priority "$rt" "$@" > >(exec "$bin/pbvs_timestamp" > "$run_dir/$name.log") 2>&1 &
  else
    "$@" > >(exec "$bin/pbvs_timestamp" > "$run_dir/$name.log") 2>&1 &
  fi
  names+=("$name"); pids+=($!)
  echo "launch: started $name (pid $!): $*"
}

# Peak resident memory (VmHWM) of every process still running, for the run's record.
record_memory() {
  local i
  : > "$run_dir/memory.txt"
  for i in "${!names[@]}"; do
    local hwm
    hwm=$(sed -n 's/^VmHWM:[[:space:]]*\([0-9]*\) kB/\1/p' "/proc/${pids[$i]}/status" 2>/dev/null)
    [ -n "$hwm" ] && echo "${names[$i]} $hwm" >> "$run_dir/memory.txt"
  done
  echo "launch: peak memory (kB): $(tr '\n' ' ' < "$run_dir/memory.txt")"
}

stop_all() {
  # Controller first, so no command follows the others' shutdown; the logger last.
  local order=() i
  for i in "${!names[@]}"; do [ "${names[$i]}" = watchdog ] && order+=("$i"); done
  for i in "${!names[@]}"; do [ "${names[$i]}" = controller ] && order+=("$i"); done
  for i in "${!names[@]}"; do
    case "${names[$i]}" in watchdog|controller|logger) ;; *) order+=("$i") ;; esac
  done
  for i in "${!names[@]}"; do [ "${names[$i]}" = logger ] && order+=("$i"); done
  for i in "${order[@]}"; do
    local pid="${pids[$i]}"
    kill -0 "$pid" 2>/dev/null || continue
    kill -INT "$pid" 2>/dev/null
    local waited=0
    while kill -0 "$pid" 2>/dev/null && [ "$waited" -lt "$((grace * 10))" ]; do
      sleep 0.1; waited=$((waited + 1))
    done
    if kill -0 "$pid" 2>/dev/null; then
      echo "launch: ${names[$i]} ignored SIGINT for ${grace} s: SIGKILL"
      kill -KILL "$pid" 2>/dev/null
    fi
    wait "$pid" 2>/dev/null
  done
}

interrupted=0
trap 'interrupted=1' INT TERM

# Every process times its log lines from here (runtime/timed_log.h).
PBVS_RUN_START_UTIME=$(date +%s%6N); export PBVS_RUN_START_UTIME
want logger && start logger 10 lcm-logger -q -f --lcm-url="$LCM_DEFAULT_URL" "$run_dir/run.lcmlog"
robot_name=$([ -n "$robot_driver" ] && echo robot || echo robot_sim)
camera_name=$([ -n "$camera_driver" ] && echo camera || echo camera_sim)
if want robot; then
  if [ -n "$robot_driver" ]; then
    start robot 30 bash -c "$robot_driver"
  else
    start robot_sim 30 "$bin/pbvs_robot_sim" --config "$PBVS_ROBOT_SIM_CONFIG"
  fi
fi
if want camera; then
  if [ -n "$camera_driver" ]; then
    start camera 15 bash -c "$camera_driver"
  else
    # shellcheck disable=SC2086  # the extra arguments are words
    start camera_sim 15 "$bin/pbvs_camera_sim" --config "$PBVS_CAMERA_SIM_CONFIG" $camera_sim_args
  fi
fi
want tracker && start tracker 20 "$bin/pbvs_tracker" --config "$PBVS_TRACKER_CONFIG"
want estimator && start estimator 20 "$bin/pbvs_estimator" --config "$PBVS_ESTIMATOR_CONFIG"
want controller && start controller 25 "$bin/pbvs_controller" --config "$PBVS_CONTROLLER_CONFIG"
[ "$viewer" = 1 ] && start viewer 0 "$bin/pbvs_viewer"
[ "$spy" = 1 ] && start spy 0 "$root/sim/spy.sh" --build-dir "$build_dir"
if [ "$watchdog" = 1 ]; then
  # This host's parts only: another host's watchdog watches its own.
  watch=()
  want robot && watch+=("$robot_name=ROBOT_STATUS")
  want camera && watch+=("$camera_name=CAMERA_IMAGE")
  want tracker && watch+=("tracker=IMAGE_FEATURES")
  want estimator && watch+=("estimator=TARGET_POSE")
  want controller && watch+=("controller=PBVS_STATUS")
  if [ "${#watch[@]}" -gt 0 ]; then
    start watchdog 0 "$bin/pbvs_watchdog" --watch "$(IFS=,; echo "${watch[*]}")"
  fi
fi
[ "${#names[@]}" -gt 0 ] || die "--only '$only': nothing to start"
# The live status (pbvs_status): on a terminal one line rewritten in place, else one line a
# second; status.json in the run directory holds the same for scripts. An observer, not a
# part of the loop: its end is not a fault.
status_pid=""
if [ "$live_status" = 1 ]; then
  status_args=(--status-file "$run_dir/status.json")
  [ -n "$duration" ] && status_args+=(--duration "$duration")
  "$bin/pbvs_status" "${status_args[@]}" 2> "$run_dir/status.log" &
  status_pid=$!
  echo "launch: started status (pid $status_pid): the run's state every second, also in $run_dir/status.json"
fi

start_time=$(date +%s.%N)
dead=""; dead_code=0; dead_reason="died"
while [ "$interrupted" = 0 ]; do
  for i in "${!names[@]}"; do
    if ! kill -0 "${pids[$i]}" 2>/dev/null; then
      wait "${pids[$i]}" 2>/dev/null; dead_code=$?
      dead="${names[$i]}"
      break 2
    fi
  done
  if [ -n "$duration" ]; then
    now=$(date +%s.%N)
    awk -v a="$now" -v b="$start_time" -v d="$duration" 'BEGIN { exit !(a - b >= d) }' && break
  fi
  sleep 0.1
done

status=0
if [ "$dead" = watchdog ] && [ "$dead_code" = 3 ]; then
  # Alive but silent: name the process the watchdog found, not the watchdog.
  fault=$(sed -n 's/^.*pbvs_watchdog: FAULT: //p' "$run_dir/watchdog.log" | tail -n 1)
  echo "launch: FAULT: $fault" >&2
  dead="${fault%% *}"; dead_reason="stopped producing"
  sleep "$fault_grace"
  status=1
elif [ -n "$dead" ]; then
  echo "launch: $dead died (exit code $dead_code); see $run_dir/$dead.log" >&2
  tail -n 5 "$run_dir/$dead.log" >&2
  sleep "$fault_grace"
  status=1
elif [ "$interrupted" = 1 ]; then
  echo "launch: stopping on request"
fi
if [ -n "$status_pid" ]; then kill -INT "$status_pid" 2>/dev/null; wait "$status_pid" 2>/dev/null; fi
record_memory
stop_all
echo "launch: all processes stopped; recording $run_dir/run.lcmlog"
if [ "$evaluate" = 1 ] && [ -z "$camera_driver" ] && [ -z "$only" ] && [ -s "$run_dir/run.lcmlog" ]; then
  "$bin/pbvs_evaluate" "$run_dir/run.lcmlog" --out "$run_dir" --json "$run_dir/evaluation.json" \
    | tee "$run_dir/evaluation.md"
  [ -s "$run_dir/report.html" ] && echo "launch: report $run_dir/report.html (open in a browser; the same as Markdown in $run_dir/report.md)"
fi
[ -n "$dead" ] && echo "launch: FAILED: $dead $dead_reason" >&2
exit "$status"
