#!/usr/bin/env bash
# The loop spread over two hosts, as a user spreads it: two network namespaces ("host A" and
# "host B") joined by a link (pbvs_lossy_link: a TUN device in each, packets carried between
# them in user space, since this kernel has no netem), LCM multicast with ttl=1 routed over
# it, one bus key for both. Host A runs `sim/launch.sh --only camera,tracker,logger`, host B
# `--only robot,estimator,controller,logger`: features and SIM_TRUTH cross A->B,
# SIM_ROBOT_TRUTH and the statuses B->A (the images cross too; B needs none of them).
# Run 1, a clean link: the loop converges and no feature or command message is lost. Run 2,
# 1 % loss and 25 % reordering (each way): the loss per channel is reported from both
# hosts' recordings (the publishers' sequence numbers) and the loop still converges. Run 3,
# host A's clock 20 ms ahead (faketime): host B's watchdog must say so, naming the process.
#   two_hosts_test.sh BUILD_DIR [DURATION]
set -euo pipefail
build="$(cd "$1" && pwd)"; duration="${2:-20}"
bin="$build/bin"
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
if [ "$(id -u)" != 0 ]; then
  echo "two_hosts_test: needs root (network namespaces joined by TUN devices, nsenter)" >&2
  exit 1
fi
for tool in unshare nsenter ip lcm-logger python3; do
  command -v "$tool" > /dev/null || { echo "two_hosts_test: needs '$tool'" >&2; exit 1; }
done
# Host B is this script's own network namespace.
if [ "${PBVS_TWO_HOSTS:-}" != 1 ]; then exec env PBVS_TWO_HOSTS=1 unshare -n -- "$0" "$@"; fi

out="$(mktemp -d /tmp/pbvs_two_hosts.XXXXXX)"
host_a=""; link=""
cleanup() {
  [ -n "$link" ] && kill -TERM "$link" 2> /dev/null && wait "$link" 2> /dev/null
  [ -n "$host_a" ] && kill "$host_a" 2> /dev/null
  true
}
trap cleanup EXIT
fail() { echo "FAIL: $*"; for f in "$out"/*/*.log "$out"/*.txt; do [ -f "$f" ] && { echo "--- $f"; tail -n 8 "$f"; }; done; exit 1; }

ip link set lo up
sysctl -q -w net.core.rmem_max=16777216 2> /dev/null || true
unshare -n sleep 100000 & host_a=$!
sleep 0.2
inA() { nsenter -t "$host_a" -n "$@"; }

# start_link LOSS REORDER: the link between the hosts, with addresses and the multicast route.
start_link() {
  rm -f "$out/link.ready"
  "$bin/pbvs_lossy_link" --netns-a "/proc/$host_a/ns/net" --netns-b "/proc/$$/ns/net" \
    --loss "$1" --reorder "$2" --seed 7 --ready "$out/link.ready" > "$out/link_$1.txt" 2>&1 &
  link=$!
  for _ in $(seq 50); do [ -f "$out/link.ready" ] && break; sleep 0.1; done
  [ -f "$out/link.ready" ] || fail "the link did not come up"
  inA ip link set lo up
  inA ip addr add 10.77.0.1 peer 10.77.0.2 dev tun_a
  inA ip link set tun_a up multicast on
  inA ip route add 224.0.0.0/4 dev tun_a
  ip addr add 10.77.0.2 peer 10.77.0.1 dev tun_b
  ip link set tun_b up multicast on
  ip route add 224.0.0.0/4 dev tun_b
  for host in "" inA; do  # the peer's packets come in on tun_*: no reverse-path drop
    $host sysctl -q -w net.ipv4.conf.all.rp_filter=0 net.ipv4.conf.default.rp_filter=0
  done
}
stop_link() { kill -TERM "$link"; wait "$link" 2> /dev/null || true; link=""; }

"$bin/pbvs_bus_key" "$out/bus.key" 2> /dev/null
url="udpm://239.255.76.67:7667?ttl=1&recv_buf_size=8388608"
launch() {  # HOST_CMD NAME PARTS
  local host="$1" name="$2" parts="$3"
  $host "$root/sim/launch.sh" --build-dir "$build" --only "$parts" --bus-key "$out/bus.key" \
    --lcm-url "$url" --duration "$duration" --priority none --run-dir "$out/$name" \
    > "$out/$name.txt" 2>&1
}

# run NAME LOSS REORDER [A_CLOCK]: both hosts for DURATION s; the evaluation and the loss
# per channel. A_CLOCK (e.g. +0.02s) runs host A's processes with their clock that far off
# (faketime; network namespaces share the kernel's clock).
run() {
  local name="$1" a_prefix="inA"
  [ -n "${4:-}" ] && a_prefix="inA env FAKETIME_DONT_FAKE_MONOTONIC=1 faketime -f $4"
  start_link "$2" "$3"
  launch "$a_prefix" "${name}_a" camera,tracker,logger & local a=$!
  launch "" "${name}_b" robot,estimator,controller,logger & local b=$!
  local code_a=0 code_b=0
  wait "$a" || code_a=$?
  wait "$b" || code_b=$?
  stop_link
  cat "$out/link_$2.txt"
  [ "$code_a" = 0 ] || fail "$name: host A's launcher exited $code_a"
  [ "$code_b" = 0 ] || fail "$name: host B's launcher exited $code_b"
  grep -q "WARNING" "$out/${name}_b.txt" && grep "WARNING" "$out/${name}_b.txt"
  "$bin/pbvs_evaluate" "$out/${name}_b/run.lcmlog" --out "$out/${name}_b" \
    --json "$out/${name}_b/evaluation.json" > "$out/${name}_eval.md" || fail "$name: pbvs_evaluate"
  "$bin/pbvs_log_check" "$out/${name}_b/run.lcmlog" --json "$out/${name}_b/log_check.json" > "$out/${name}_b_channels.txt" || true
  "$bin/pbvs_log_check" "$out/${name}_a/run.lcmlog" --json "$out/${name}_a/log_check.json" > "$out/${name}_a_channels.txt" || true
  python3 - "$name" "$out/${name}_b/evaluation.json" "$out/${name}_a/log_check.json" \
    "$out/${name}_b/log_check.json" "$2" <<'PY'
import json, sys
name, evaluation, log_a, log_b, loss = sys.argv[1:6]
e = json.load(open(evaluation))
a = json.load(open(log_a))["channels"]
b = json.load(open(log_b))["channels"]
def line(host, channels, channel):
    c = channels.get(channel)
    if not c:
        return f"  {host} {channel}: none recorded"
    return (f"  {host} {channel}: {c['lost']} lost of {c['sequence_span']} "
            f"({100 * c['loss_rate']:.2f} %), {c['reordered']} reordered")
print(f"{name}: converged {e['controller_converged']}, model RMS {e['model_rmse_mm']} mm, "
      f"true final error {e['servo_final_error_mm']} mm / {e['servo_final_error_deg']} deg")
print("  received on host B (from A: IMAGE_FEATURES, SIM_TRUTH, CAMERA_IMAGE; local: the rest):")
for ch in ["IMAGE_FEATURES", "SIM_TRUTH", "CAMERA_IMAGE", "ROBOT_COMMAND", "ROBOT_STATUS", "TARGET_POSE"]:
    print(line("B", b, ch))
print("  received on host A (from B: SIM_ROBOT_TRUTH, ROBOT_STATUS, TARGET_POSE; local: the rest):")
for ch in ["SIM_ROBOT_TRUTH", "ROBOT_STATUS", "TARGET_POSE", "IMAGE_FEATURES"]:
    print(line("A", a, ch))
checks = [
    ("controller CONVERGED", e["controller_converged"]),
    ("model RMS < 1 mm", e["model_rmse_mm"] is not None and e["model_rmse_mm"] < 1.0),
    ("true final error <= 1 mm", e["servo_final_error_mm"] is not None and e["servo_final_error_mm"] <= 1.0),
]
if float(loss) == 0.0:
    checks += [
        ("no IMAGE_FEATURES lost A->B", b.get("IMAGE_FEATURES", {}).get("lost", 1) == 0 and b["IMAGE_FEATURES"]["sequence_span"] > 0),
        ("no ROBOT_COMMAND lost", b.get("ROBOT_COMMAND", {}).get("lost", 1) == 0 and b["ROBOT_COMMAND"]["sequence_span"] > 0),
        ("no SIM_ROBOT_TRUTH lost B->A", a.get("SIM_ROBOT_TRUTH", {}).get("lost", 1) == 0),
    ]
for what, ok in checks:
    print(("ok   " if ok else "FAIL ") + what)
sys.exit(0 if all(ok for _, ok in checks) else 1)
PY
}

echo "== run 1: a clean link"
run clean 0 0 || fail "clean link"
echo "== run 2: 1 % loss and 25 % reordering each way"
run lossy 0.01 0.25 || fail "lossy link"
echo "== run 3: host A's clock 20 ms ahead (a clean link)"
if command -v faketime > /dev/null; then
  run offset 0 0 +0.02s || echo "offset: the loop's figures with the clocks 20 ms apart are above (not judged)"
  grep "WARNING: the clock of" "$out/offset_b/watchdog.log" | head -n 3
  grep -q "WARNING: the clock of 'pbvs_tracker pid [0-9]*' is 1[5-9]\.[0-9] ms ahead\|WARNING: the clock of 'pbvs_tracker pid [0-9]*' is 2[0-5]\.[0-9] ms ahead" \
    "$out/offset_b/watchdog.log" || fail "offset: host B's watchdog did not warn of the tracker's clock 20 ms ahead"
else
  fail "needs faketime (scripts/install_deps.sh installs it) to put a host's clock off"
fi
rm -rf "$out"
echo "two_hosts: PASS"
