#!/usr/bin/env bash
# Opens lcm-spy with every pbvs type decoded. Debian's /usr/bin/lcm-spy wrapper fails on
# Java 17 (-Xincgc) and ignores CLASSPATH, so this starts lcm.spy.Spy directly with the
# generated types jar and jchart2d (for the charts), both put in build/share/java by the build.
#   sim/spy.sh [--build-dir DIR] [--lcm-url URL]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build_dir="$root/build"; lcm_url="${LCM_DEFAULT_URL:-}"
while [ $# -gt 0 ]; do
  case "$1" in
    --build-dir) build_dir="$2"; shift 2 ;;
    --lcm-url) lcm_url="$2"; shift 2 ;;
    -h|--help) sed -n '2,6p' "$0"; exit 0 ;;
    *) echo "spy: unknown option '$1': expected --build-dir DIR or --lcm-url URL" >&2; exit 2 ;;
  esac
done
types="$build_dir/share/java/pbvs_lcm_types.jar"
[ -s "$types" ] || { echo "spy: expected $types: build first (scripts/build.sh)" >&2; exit 1; }
# jchart2d is fetched at build time (lcm_types/CMakeLists.txt), never here: the launcher
# may run this inside a network namespace with no network at all.
chart="$build_dir/share/java/jchart2d-3.3.2.jar"
if [ ! -s "$chart" ]; then
  echo "spy: expected $chart (lcm-spy's charts, Maven Central net.sf.jchart2d:jchart2d:3.3.2), received nothing:" \
       "the build fetches it when Maven Central is reachable (scripts/build.sh); or run" \
       "scripts/fetch_jchart2d.sh $build_dir/share/java with network access" >&2
  exit 1
fi
args=()
[ -n "$lcm_url" ] && args+=(--lcm-url="$lcm_url")
exec java -cp "/usr/share/java/lcm.jar:$types:$chart" lcm.spy.Spy "${args[@]}"
