#!/usr/bin/env bash
# The processes started by hand, as the README's process table invites: each in its own
# shell, with no --lcm-url and LCM_DEFAULT_URL unset, inside a private network namespace,
# for DURATION s, optionally beside LOAD busy loops. Prints how many images the tracker
# received and how many it never received (gaps in the camera's sequence numbers), and the
# start-up warnings the processes gave. With --lcm-url URL every process gets URL instead
# (e.g. LCM's bare default udpm://239.255.76.67:7667?ttl=0, for the comparison).
#   scripts/measure_by_hand.sh [--duration S] [--load N] [--lcm-url URL] [--build-dir DIR]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
all_args=("$@")
duration=60; load=0; url=""; build="$root/build"
while [ $# -gt 0 ]; do
  case "$1" in
    --duration) duration="$2"; shift 2 ;;
    --load) load="$2"; shift 2 ;;
    --lcm-url) url="$2"; shift 2 ;;
    --build-dir) build="$2"; shift 2 ;;
    -h|--help) sed -n '2,8p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "measure_by_hand: unknown option '$1'" >&2; exit 2 ;;
  esac
done
if [ "${PBVS_IN_NETNS:-}" != 1 ]; then exec "$root/scripts/netns_run.sh" "$0" "${all_args[@]}"; fi
unset LCM_DEFAULT_URL PBVS_RUN_START_UTIME
bin="$build/bin"; config="$root/config"
out="$(mktemp -d /tmp/pbvs_by_hand.XXXXXX)"
"$bin/pbvs_bus_key" "$out/bus.key" >/dev/null
export PBVS_BUS_KEY_FILE="$out/bus.key"
url_args=()
[ -n "$url" ] && url_args=(--lcm-url "$url")
echo "measure_by_hand: ${duration} s, ${load} busy loops, URL: ${url:-none given}, net.core.rmem_max $(cat /proc/sys/net/core/rmem_max); logs in $out"
pids=(); hogs=()
for i in $(seq 1 "$load"); do (while :; do :; done) & hogs+=($!); done
# Each in its own shell, as a user would type them.
bash -c 'exec "$0" --config "$1" "${@:2}"' "$bin/pbvs_robot_sim" "$config/robot_sim.yaml" "${url_args[@]}" > "$out/robot_sim.log" 2>&1 & pids+=($!)
bash -c 'exec "$0" --config "$1" "${@:2}"' "$bin/pbvs_camera_sim" "$config/camera_sim.yaml" "${url_args[@]}" > "$out/camera_sim.log" 2>&1 & pids+=($!)
bash -c 'exec "$0" --config "$1" "${@:2}"' "$bin/pbvs_tracker" "$config/tracker.yaml" "${url_args[@]}" > "$out/tracker.log" 2>&1 & tracker=$!
bash -c 'exec "$0" --config "$1" "${@:2}"' "$bin/pbvs_estimator" "$config/estimator_node.yaml" "${url_args[@]}" > "$out/estimator.log" 2>&1 & pids+=($!)
bash -c 'exec "$0" --config "$1" "${@:2}"' "$bin/pbvs_controller" "$config/controller.yaml" "${url_args[@]}" > "$out/controller.log" 2>&1 & pids+=($!)
sleep "$duration"
kill -INT "$tracker"; wait "$tracker" || true
for pid in "${pids[@]}"; do kill -INT "$pid" 2>/dev/null || true; done
# A background subshell of a script ignores SIGINT: the busy loops get SIGTERM.
for pid in "${hogs[@]}"; do kill -TERM "$pid" 2>/dev/null || true; done
for pid in "${pids[@]}" "${hogs[@]}"; do wait "$pid" 2>/dev/null || true; done
grep -h "warning" "$out"/*.log | sed 's/^/  /' | sort -u || true
totals=$(grep "totals: frames" "$out/tracker.log" | tail -n 1)
frames=$(sed -n 's/.*totals: frames \([0-9]*\),.*/\1/p' <<< "$totals")
missed=$(sed -n 's/.*images never received \([0-9]*\).*/\1/p' <<< "$totals")
[ -n "$frames" ] && [ -n "$missed" ] || { echo "measure_by_hand: no totals in $out/tracker.log" >&2; tail -n 5 "$out/tracker.log" >&2; exit 1; }
awk -v f="$frames" -v m="$missed" 'BEGIN { printf "tracker: %d images received, %d never received (%.1f %% lost)\n", f, m, (f + m > 0 ? 100 * m / (f + m) : 0) }'
