#!/usr/bin/env bash
# Runs a command inside a private network namespace with loopback up and multicast routed
# over it, so LCM traffic of the command never meets another run's and never leaves the
# machine. Needs root (or unprivileged user namespaces: it then also maps root).
#   scripts/netns_run.sh CMD [ARGS...]
set -euo pipefail
if [ "${PBVS_IN_NETNS:-}" != 1 ]; then
  if [ "$(id -u)" -eq 0 ]; then
    exec env PBVS_IN_NETNS=1 unshare -n -- "$0" "$@"
  fi
  exec env PBVS_IN_NETNS=1 unshare -n -r -- "$0" "$@"
fi
ip link set lo up
ip route add 224.0.0.0/4 dev lo 2>/dev/null || true
# Camera images are ~300 kB: let LCM receivers ask for a large socket buffer.
sysctl -q -w net.core.rmem_max=16777216 2>/dev/null || true
exec "$@"
