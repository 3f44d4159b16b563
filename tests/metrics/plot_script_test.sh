#!/usr/bin/env bash
# tools/pbvs_plot.py from the command line (lib/metrics/plot.cpp runs it the same way).
# Usage: plot_script_test.sh no_matplotlib PYTHON3 SCRIPT
#          python3 -S (no site/dist-packages, so no matplotlib) on a valid spec: exit 3 and
#          the one-line "not installed" message
#        plot_script_test.sh csv_missing_column PBVS_PLOT
#          --csv asking for a column the CSV lacks: exit 2, naming it and the columns present
set -uo pipefail

tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT

fail() {
  echo "FAIL: $*" >&2
  exit 1
}

case "${1:-}" in
  no_matplotlib)
    [[ $# -eq 3 && -x "$2" && -f "$3" ]] || { echo "usage: $0 no_matplotlib PYTHON3 SCRIPT" >&2; exit 2; }
    cat >"$tmp/spec.json" <<JSON
{"kind": "lines", "title": "t", "x_label": "x", "y_label": "y", "log_y": true,
 "out": "$tmp/x.png", "series": [{"name": "a", "x": [0, 1], "y": [0.001, 100]}]}
JSON
    "$2" -S "$3" "$tmp/spec.json" >"$tmp/out" 2>"$tmp/err"
    status=$?
    [[ $status -eq 3 ]] || fail "python3 -S exited $status, expected 3: $(cat "$tmp/err")"
    expected="pbvs_plot: python3-matplotlib is not installed (apt-get install python3-matplotlib); plots skipped"
    [[ "$(cat "$tmp/err")" == "$expected" ]] || fail "stderr was '$(cat "$tmp/err")', expected '$expected'"
    [[ ! -s "$tmp/out" ]] || fail "stdout not empty: $(cat "$tmp/out")"
    [[ ! -e "$tmp/x.png" ]] || fail "wrote a PNG without matplotlib"
    ;;
  csv_missing_column)
    [[ $# -eq 2 && -x "$2" ]] || { echo "usage: $0 csv_missing_column PBVS_PLOT" >&2; exit 2; }
    printf 't_s,rms_mm,X1_mm\n0,1.5,0.2\n0.1,1.2,0.1\n' >"$tmp/model_error.csv"
    "$2" --csv "$tmp/model_error.csv" --x t_s --y rms_mm,nope --log-y --out "$tmp/x.png" \
      >"$tmp/out" 2>"$tmp/err"
    status=$?
    [[ $status -eq 2 ]] || fail "missing column exited $status, expected 2: $(cat "$tmp/err")"
    grep -qF "no column 'nope' (columns: t_s, rms_mm, X1_mm)" "$tmp/err" ||
      fail "stderr does not name the column: $(cat "$tmp/err")"
    [[ ! -e "$tmp/x.png" ]] || fail "wrote a PNG for bad input"
    ;;
  *)
    echo "usage: $0 no_matplotlib PYTHON3 SCRIPT | csv_missing_column PBVS_PLOT" >&2
    exit 2
    ;;
esac
echo "plot_script_test $1: ok"
