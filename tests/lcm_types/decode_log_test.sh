#!/usr/bin/env bash
# The lcm-spy types jar decodes every project type: a C++ tool writes one message of each
# into a log, and DecodeLog.java finds each one's class by fingerprint in the jar and
# decodes it.   decode_log_test.sh WRITER TYPES_JAR LCM_TYPES_DIR
set -euo pipefail
writer="$1"; jar="$2"; types_dir="$3"
work="$(mktemp -d)"; trap 'rm -rf "$work"' EXIT
"$writer" "$work/all.lcmlog"
javac -nowarn -cp /usr/share/java/lcm.jar:"$jar" -d "$work" "$(dirname "$0")/DecodeLog.java"
types=$(for f in "$types_dir"/*.lcm; do basename "$f" .lcm; done | grep -v -x -e image_feature_t -e auth_t -e bus_input_t)  # nested types
java -cp /usr/share/java/lcm.jar:"$jar":"$work" DecodeLog "$work/all.lcmlog" $types
