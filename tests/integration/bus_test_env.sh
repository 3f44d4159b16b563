# Sourced by a process test after it has re-entered itself in a private network namespace
# (scripts/netns_run.sh) with `bin` (the build's bin/) and `root` (the repository) set:
# the large-buffer LCM URL, a fresh directory `out` for logs (named after $1), the run's bus
# key in it, the working directory at the repository, and fail(), which prints the logs.
export LCM_DEFAULT_URL="udpm://239.255.76.67:7667?ttl=0&recv_buf_size=8388608"
out="$(mktemp -d "/tmp/pbvs_$1.XXXXXX")"
"$bin/pbvs_bus_key" "$out/bus.key" 2>/dev/null
export PBVS_BUS_KEY_FILE="$out/bus.key"
cd "$root"
fail() { echo "FAIL: $*"; tail -n 15 "$out"/*.log; exit 1; }
