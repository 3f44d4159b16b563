#!/usr/bin/env bash
# Checks of what an operator sees of a finished run of sim/launch.sh (issue 14), on its run
# directory and its captured output (launch.out):
#  - the live status (pbvs_status) printed at least once a second of the run, and
#    status.json holding the last one;
#  - every line of every process log carrying its time ("[t+SECONDS HH:MM:SS.mmm] ");
#  - report.md with the state timeline and the plots, report.html rendered by a real headless
#    browser (chromium) with every image loaded (naturalWidth > 0);
#  - the Python example (tools/pbvs_log.py) printing the model error pbvs_evaluate reports,
#    reading a cut log up to the damage and refusing a file that is no log.
#   operator_view_checks.sh BUILD_DIR RUN_DIR DURATION
set -euo pipefail
build="$1"; run="$2"; duration="$3"
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
fail() { echo "FAIL: $*"; exit 1; }

# Status: one line a second (not a terminal: appended), each timed; allow the first second
# and the last one to fall outside the run.
lines=$(grep -c " | est " "$run/launch.out" || true)
need=$(awk -v d="$duration" 'BEGIN { printf "%d", d - 2 }')
[ "$lines" -ge "$need" ] || fail "expected at least $need status lines in $duration s, received $lines"
grep -m 1 " | est " "$run/launch.out"
/usr/bin/python3 - "$run/status.json" <<'PY' || fail "status.json"
import json, sys
s = json.load(open(sys.argv[1]))
for key in ("elapsed_s", "controller", "estimator", "model", "image_to_command_s", "refused", "missed_images"):
    assert key in s, key
assert s["controller"]["mode"] is not None, "no controller state"
print(f"ok   status.json: {s['controller']['mode']} at {s['elapsed_s']:.1f} s")
PY

# Timed logs: every non-empty line of every log of the run.
for log in "$run"/*.log; do
  untimed=$(grep -v -c -E '^\[t\+ *-?[0-9]+\.[0-9]{3} [0-9]{2}:[0-9]{2}:[0-9]{2}\.[0-9]{3}\] |^$' "$log" || true)
  [ "$untimed" = 0 ] || fail "$(basename "$log"): $untimed lines without their time, e.g. '$(grep -v -m 1 -E '^\[t\+|^$' "$log")'"
done
echo "ok   every line of $(ls "$run"/*.log | wc -l) process logs has its time"

# The report.
[ -s "$run/report.md" ] && [ -s "$run/report.html" ] || fail "expected report.md and report.html in $run"
for expected in "### Controller states" "time from start to CONVERGED" "HOLDs:" "model EKF:" "![model_error](model_error.png)"; do
  grep -qF "$expected" "$run/report.md" || fail "report.md lacks '$expected'"
done
images_md=$(grep -c '^!\[' "$run/report.md")
browser=$(command -v chromium || command -v chromium-browser || true)
[ -n "$browser" ] || fail "expected chromium (Debian package chromium; scripts/install_deps.sh installs it)"
# A copy of the page with a script that counts the images the browser could not decode.
harness="$run/report_check.html"
sed 's#</body>#<script>window.addEventListener("load", () => { const all = [...document.images]; document.body.setAttribute("data-images", all.length); document.body.setAttribute("data-broken", all.filter(i => !i.complete || i.naturalWidth === 0).length); });</script></body>#' \
  "$run/report.html" > "$harness"
dom=$(timeout 120 "$browser" --headless --no-sandbox --disable-gpu --disable-dev-shm-usage \
        --user-data-dir="$run/chromium_profile" --virtual-time-budget=10000 --dump-dom \
        "file://$harness" 2>"$run/chromium.err") || fail "chromium: $(tail -n 3 "$run/chromium.err")"
images=$(sed -n 's/.*data-images="\([0-9]*\)".*/\1/p' <<< "$dom" | head -n 1)
broken=$(sed -n 's/.*data-broken="\([0-9]*\)".*/\1/p' <<< "$dom" | head -n 1)
[ -n "$images" ] || fail "chromium did not run the page's script"
[ "$images" = "$images_md" ] || fail "report.html shows $images images, report.md links $images_md"
[ "$broken" = 0 ] || fail "report.html: $broken of $images images did not render"
echo "ok   report.html in $(basename "$browser"): $images images, none missing"
rm -rf "$run/chromium_profile" "$harness"

# The Python example against pbvs_evaluate.
py_out=$(PBVS_LCM_PYTHON="$build/lcm_types/python" /usr/bin/python3 "$root/tools/pbvs_log.py" \
           "$run/run.lcmlog" --plot "$run/python_model_rms.png")
echo "$py_out" | sed 's/^/     /'
py_rms=$(sed -n 's/^final model error: RMS \([0-9.]*\) mm.*/\1/p' <<< "$py_out")
eval_rms=$(/usr/bin/python3 -c 'import json, sys; print("%.3f" % json.load(open(sys.argv[1]))["model_rmse_mm"])' "$run/evaluation.json")
[ -n "$py_rms" ] && [ "$py_rms" = "$eval_rms" ] || fail "tools/pbvs_log.py: model RMS '$py_rms' mm, pbvs_evaluate $eval_rms mm"
[ -s "$run/python_model_rms.png" ] || fail "tools/pbvs_log.py --plot wrote no PNG"
echo "ok   tools/pbvs_log.py: model RMS $py_rms mm, as pbvs_evaluate"
# A log cut short (a run killed while recording) is read up to its last whole event, and
# the damage said; a file that is no log at all is an error naming what was expected.
head -c 1000000 "$run/run.lcmlog" > "$run/cut.lcmlog"
cut_out=$(PBVS_LCM_PYTHON="$build/lcm_types/python" /usr/bin/python3 "$root/tools/pbvs_log.py" "$run/cut.lcmlog" 2>&1) ||
  fail "tools/pbvs_log.py on a cut log: $cut_out"
grep -q "read up to the damage only" <<< "$cut_out" || fail "tools/pbvs_log.py did not say the log is cut: $cut_out"
echo "not a log" > "$run/not_a_log.lcmlog"
if PBVS_LCM_PYTHON="$build/lcm_types/python" /usr/bin/python3 "$root/tools/pbvs_log.py" "$run/not_a_log.lcmlog" > "$run/not_a_log.out" 2>&1; then
  fail "tools/pbvs_log.py accepted a file that is not a log"
fi
grep -q "expected an event header" "$run/not_a_log.out" || fail "tools/pbvs_log.py: $(cat "$run/not_a_log.out")"
rm -f "$run/cut.lcmlog" "$run/not_a_log.lcmlog" "$run/not_a_log.out"
echo "ok   tools/pbvs_log.py reads a cut log up to the damage and refuses a non-log"
