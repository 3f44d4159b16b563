#!/usr/bin/env bash
# lcm-spy draws its charts with jchart2d, which Debian does not package: fetch it from Maven
# Central (net.sf.jchart2d:jchart2d:3.3.2) into DIR once.   fetch_jchart2d.sh DIR
set -euo pipefail
dir="$1"
jar="$dir/jchart2d-3.3.2.jar"
[ -s "$jar" ] && { echo "$jar"; exit 0; }
mkdir -p "$dir"
command -v mvn >/dev/null || { echo "fetch_jchart2d: expected mvn (Debian package maven)" >&2; exit 1; }
mvn -q dependency:copy -Dartifact=net.sf.jchart2d:jchart2d:3.3.2 -DoutputDirectory="$dir" >&2
[ -s "$jar" ] || { echo "fetch_jchart2d: expected $jar after mvn, received nothing" >&2; exit 1; }
echo "$jar"
