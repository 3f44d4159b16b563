#!/usr/bin/env bash
# The launcher refuses bad input before starting anything: an unknown scenario, a config
# directory that does not exist, a scenario naming a missing config file, an unknown option.
#   launch_bad_input_test.sh BUILD_DIR
set -uo pipefail
build="$1"
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
work="$(mktemp -d)"; trap 'rm -rf "$work"' EXIT
failures=0
expect_refusal() {  # description, expected text, launch args...
  local what="$1" text="$2"; shift 2
  local out status
  out="$("$root/sim/launch.sh" --build-dir "$build" --run-dir "$work/run" "$@" 2>&1)"; status=$?
  if [ "$status" -eq 0 ] || ! grep -q -- "$text" <<<"$out" || grep -q "launch: started" <<<"$out"; then
    echo "FAIL: $what (exit $status): $out"; failures=$((failures + 1))
  else
    echo "ok   $what: $(grep -- "$text" <<<"$out" | head -1)"
  fi
}
expect_refusal "unknown scenario" "unknown scenario 'nope': expected one of" --scenario nope
expect_refusal "missing config directory" "expected a directory" --config "$work/none"
cp -r "$root/config" "$work/config"
rm "$work/config/tracker.yaml"
expect_refusal "missing config file" "tracker.yaml" --config "$work/config"
expect_refusal "unknown option" "unknown option '--frobnicate'" --frobnicate
expect_refusal "bad duration" "--duration: expected seconds" --duration soon
[ -d "$work/run" ] && { echo "FAIL: a run directory was created"; failures=$((failures + 1)); }
[ "$failures" -eq 0 ] && echo "launch bad-input test passed"
exit "$failures"
