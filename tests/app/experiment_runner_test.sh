#!/usr/bin/env bash
# Runs the real pbvs_experiment binary on the shipped scenarios with a few trials and checks
# its exit codes, its Markdown on stdout, its JSON (parsed with python3) and its CSV, and that
# bad input fails with an "expected ..., received ..." message.
# Usage: experiment_runner_test.sh BIN_DIR SOURCE_DIR
set -uo pipefail

if [[ $# -ne 2 || ! -x "$1/pbvs_experiment" || ! -d "$2/config/scenarios" ]]; then
  echo "usage: $0 BIN_DIR SOURCE_DIR (BIN_DIR holds pbvs_experiment)" >&2
  exit 2
fi
readonly runner="$(cd "$1" && pwd)/pbvs_experiment"
readonly config="$(cd "$2" && pwd)/config"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
# Away from the source tree: scenario names must still resolve.
cd "$tmp" || exit 2

failures=0
fail() {
  echo "FAIL: $*" >&2
  failures=$((failures + 1))
}

# run NAME ARGS...: runs the runner, keeps stdout/stderr in $tmp/NAME.{out,err} and the exit
# code in $status.
run() {
  local name="$1"
  shift
  "$runner" "$@" >"$tmp/$name.out" 2>"$tmp/$name.err"
  status=$?
}

expect_contains() {  # FILE TEXT
  grep -qF -- "$2" "$1" || fail "$(basename "$1") lacks '$2':
$(head -c 2000 "$1")"
}

# check_json FILE METHOD... [--dekf]: the documented keys, for every listed method.
check_json() {
  python3 - "$@" <<'PY' || fail "JSON check of $1"
import json, math, sys

path, methods = sys.argv[1], [m for m in sys.argv[2:] if m != "--dekf"]
dekf = "--dekf" in sys.argv[2:]
with open(path) as f:
    d = json.load(f)  # strict: NaN/Infinity would be rejected below
problems = []
def need(obj, key, where):
    if key not in obj:
        problems.append(f"{where}: no key '{key}'")
        return None
    return obj[key]
for key in ("scenario", "trials", "seed", "methods", "wall_seconds"):
    need(d, key, "top")
if list(d["methods"]) != methods:
    problems.append(f"methods {list(d['methods'])}, expected {methods}")
coords = ["X1", "X2", "Y2", "Z2", "X3", "Y3", "Z3", "X4", "Y4"]
for name in methods:
    m = need(d["methods"], name, "methods") or {}
    where = f"methods.{name}"
    model = need(m, "model_error_mm", where) or {}
    if list(model) != coords:
        problems.append(f"{where}.model_error_mm keys {list(model)}")
    for key in ("model_rmse_mm", "model_max_error_mm", "failures",
                "model_rmse_mm_stats", "model_max_error_mm_stats"):
        need(m, key, where)
    pose = need(m, "pose_error", where) or {}
    if list(pose) != ["x_mm", "y_mm", "z_mm", "phi_deg", "theta_deg", "psi_deg"]:
        problems.append(f"{where}.pose_error keys {list(pose)}")
    for value in list(model.values()) + list(pose.values()):
        if value is not None and not (isinstance(value, (int, float)) and math.isfinite(value)):
            problems.append(f"{where}: bad number {value!r}")
    # Every online estimator of a decoupled-EKF run has convergence figures; its start and the
    # batch solutions have not.
    has_convergence = dekf and name != "rough" and not name.startswith("ba_")
    for key in ("time_to_1mm_s", "converged_fraction"):
        if (key in m) != has_convergence:
            problems.append(f"{where}: '{key}' {'missing' if has_convergence else 'unexpected'}")
if dekf:
    history = need(d, "model_rmse_mm_history", "top") or {}
    if len(history.get("t_s", [])) == 0 or len(history["t_s"]) != len(history.get("mean", [])):
        problems.append("model_rmse_mm_history: t_s and mean must be non-empty, same length")
    fraction = d["methods"]["dekf"].get("converged_fraction")
    if fraction is not None and not 0.0 <= fraction <= 1.0:
        problems.append(f"converged_fraction {fraction}")
elif "model_rmse_mm_history" in d:
    problems.append("two-view run with a model_rmse_mm_history")
for p in problems:
    print(p, file=sys.stderr)
sys.exit(1 if problems else 0)
PY
}

# The paper's two-view tables.
for table in paper_table1 paper_table2; do
  run "$table" "$table" --trials 3 --quiet --json "$tmp/$table.json"
  [[ $status -eq 0 ]] || fail "$table exited $status: $(cat "$tmp/$table.err")"
  expect_contains "$tmp/$table.out" "## $table"
  expect_contains "$tmp/$table.out" "### Model errors (mm)"
  expect_contains "$tmp/$table.out" \
    "| Method | X1 | X2 | Y2 | Z2 | X3 | Y3 | Z3 | X4 | Y4 | RMS | max |"
  expect_contains "$tmp/$table.out" "### Pose errors"
  expect_contains "$tmp/$table.out" "| midpoint |"
  expect_contains "$tmp/$table.out" "| rough |"
  expect_contains "$tmp/$table.out" "3 trials, seeds 1..3."
  [[ -s "$tmp/$table.json" ]] || fail "$table wrote no JSON"
  check_json "$tmp/$table.json" midpoint rough
  # --quiet: the start-up line only, no progress lines.
  if grep -q "trial 1/3" "$tmp/$table.err"; then fail "$table --quiet printed progress"; fi
done

# The decoupled EKF over the whole run, with CSV and progress.
run dekf paper_dekf --trials 2 --seed 4 --json "$tmp/dekf.json" --csv "$tmp/dekf.csv"
[[ $status -eq 0 ]] || fail "paper_dekf exited $status: $(cat "$tmp/dekf.err")"
expect_contains "$tmp/dekf.out" "### Model errors (mm)"
expect_contains "$tmp/dekf.out" "### Model error against time"
expect_contains "$tmp/dekf.out" "### Convergence of dekf"
expect_contains "$tmp/dekf.out" "2 trials, seeds 4..5."
expect_contains "$tmp/dekf.err" "trial 2/2"
check_json "$tmp/dekf.json" rough dekf ideal_model --dekf
head -n 1 "$tmp/dekf.csv" | grep -q "^t_s,mean_rms_mm,p95_rms_mm,X1_mm" ||
  fail "CSV header: $(head -n 1 "$tmp/dekf.csv")"
[[ $(wc -l <"$tmp/dekf.csv") -ge 3 ]] || fail "CSV has too few rows"

# Same seed, same numbers.
run dekf_again paper_dekf --trials 2 --seed 4 --json "$tmp/dekf_again.json"
python3 - "$tmp/dekf.json" "$tmp/dekf_again.json" <<'PY' || fail "two runs with one seed differ"
import json, sys
def without_timing(d):
    # Wall-clock figures differ from run to run; everything else must not.
    if isinstance(d, dict):
        return {k: without_timing(v) for k, v in d.items()
                if k not in ("wall_seconds", "us_per_frame")}
    return d
a, b = (without_timing(json.load(open(p))) for p in sys.argv[1:3])
sys.exit(0 if a == b else 1)
PY

# A study: two variants of a short paper_dekf with two estimators and the batch solutions.
cat >"$tmp/study.yaml" <<STUDY
name: tiny
description: two variants
base: $config/scenarios/paper_dekf.yaml
trials: 2
overrides:
  dekf:
    duration: 24.0
    bundle_adjustment: {consumed_views: true, all_images: true}
    estimators: [{method: dekf}, {method: augmented}]
variants:
  - {name: half_px, overrides: {noise: {pixel_std: 0.25}}}
  - {name: one_px, overrides: {noise: {pixel_std: 1.0}}}
STUDY
run study --study "$tmp/study.yaml" --out "$tmp/study_out" --quiet
[[ $status -eq 0 ]] || fail "study exited $status: $(cat "$tmp/study.err")"
for variant in half_px one_px; do
  for suffix in .md .json _model_rmse.png; do
    [[ -s "$tmp/study_out/$variant$suffix" ]] || fail "study wrote no $variant$suffix"
  done
  check_json "$tmp/study_out/$variant.json" rough dekf augmented ba_consumed_views \
    ba_all_images --dekf
done
expect_contains "$tmp/study_out/summary.md" "# Study tiny"
expect_contains "$tmp/study_out/summary.md" "| half_px | 2 |"
expect_contains "$tmp/study_out/summary.md" "### Estimators side by side"
expect_contains "$tmp/study.out" "| one_px | 2 |"
run study_no_out --study "$tmp/study.yaml"
[[ $status -eq 1 ]] || fail "--study without --out exited $status"
expect_contains "$tmp/study_no_out.err" "--study: expected --out DIR, received none"
run study_json --study "$tmp/study.yaml" --out "$tmp/y" --json "$tmp/y.json"
[[ $status -eq 2 ]] || fail "--study with --json exited $status"
expect_contains "$tmp/study_json.err" "expected no --json, received --json"
run out_alone paper_dekf --out "$tmp/z"
[[ $status -eq 2 ]] || fail "--out without --study exited $status"
expect_contains "$tmp/out_alone.err" "expected --study with it, received --out"
run study_seed --study "$tmp/study.yaml" --out "$tmp/study_seed" --trials 1 --seed 7 --quiet
[[ $status -eq 0 ]] || fail "study with --seed exited $status: $(cat "$tmp/study_seed.err")"
expect_contains "$tmp/study_seed/half_px.md" "seeds 7..7."
run study_unknown --study no_such_study --out "$tmp/x"
[[ $status -eq 1 ]] || fail "an unknown study exited $status"
expect_contains "$tmp/study_unknown.err" "expected a study file or a name in config/studies/"

# The closed loop in process: the launcher's scenario, two short runs, Markdown and JSON.
cat >"$tmp/loop.yaml" <<LOOP
name: loop
kind: closed_loop
duration: 12
robot_sim: $config/robot_sim.yaml
camera_sim: $config/camera_sim.yaml
tracker: $config/tracker.yaml
estimator: $config/estimator_node.yaml
controller: $config/controller.yaml
in_process: {trials: 2, pixel_noise_std: 0.05}
LOOP
run loop "$tmp/loop.yaml" --json "$tmp/loop.json"
[[ $status -eq 0 ]] || fail "closed_loop exited $status: $(cat "$tmp/loop.err")"
expect_contains "$tmp/loop.out" "## loop"
expect_contains "$tmp/loop.out" "| reachable runs that reached CONVERGED | 2 (100.0 %) |"
expect_contains "$tmp/loop.err" "run 2/2"
python3 - "$tmp/loop.json" <<'PY' || fail "closed-loop JSON check"
import json, sys
d = json.load(open(sys.argv[1]))
s, runs = d["summary"], d["runs"]
problems = []
if s["trials"] != 2 or len(runs) != 2: problems.append(f"trials {s['trials']}, runs {len(runs)}")
for r in runs:
    for key in ("seed", "X_BO", "goal_reachable", "converged", "time_to_converged_s",
                "final_translation_error_mm", "final_mode", "final_reason", "modes", "history",
                "model_skips", "controller_events"):
        if key not in r: problems.append(f"run {r.get('seed')}: no '{key}'")
    if r.get("final_mode") != "CONVERGED": problems.append(f"run {r['seed']}: {r.get('final_mode')}")
for p in problems: print(p, file=sys.stderr)
sys.exit(1 if problems else 0)
PY
run loop_csv "$tmp/loop.yaml" --csv "$tmp/loop.csv"
[[ $status -eq 2 ]] || fail "closed_loop --csv exited $status"
expect_contains "$tmp/loop_csv.err" "expected --json only, received --csv"
# A closed-loop study: random placements and random targets, one run each.
cat >"$tmp/loop_study.yaml" <<STUDY
name: loops
base: $tmp/loop.yaml
trials: 1
variants:
  - {name: placed, overrides: {in_process: {placement: {random: true}}}}
  - {name: targets, overrides: {in_process: {placement: {random: true}, target: {random: true}}}}
STUDY
run loop_study --study "$tmp/loop_study.yaml" --out "$tmp/loop_study" --quiet
[[ $status -eq 0 ]] || fail "closed-loop study exited $status: $(cat "$tmp/loop_study.err")"
for variant in placed targets; do
  for suffix in .md .json; do
    [[ -s "$tmp/loop_study/$variant$suffix" ]] || fail "closed-loop study wrote no $variant$suffix"
  done
done
expect_contains "$tmp/loop_study/summary.md" "## targets"

# A scenario file given by path, outside the source tree, naming the shipped configs.
sed -e "s|^camera: .*|camera: $config/camera.yaml|" -e "s|^robot: .*|robot: $config/robot.yaml|" \
    -e "s|^target: .*|target: $config/target.yaml|" \
    -e "s|^estimator: .*|estimator: $config/estimator.yaml|" -e "s|^name: .*|name: my_table|" \
    "$config/scenarios/paper_table1.yaml" >"$tmp/my_table.yaml"
run by_path "$tmp/my_table.yaml" --trials 1 --quiet
[[ $status -eq 0 ]] || fail "scenario by path exited $status: $(cat "$tmp/by_path.err")"
expect_contains "$tmp/by_path.out" "## my_table"
expect_contains "$tmp/by_path.out" "1 trial, seeds 1..1."

# Bad input fails with a clear message.
expect_failure() {  # NAME TEXT ARGS...
  local name="$1" text="$2"
  shift 2
  run "$name" "$@"
  [[ $status -ne 0 ]] || fail "$name: exit code 0 for '$*'"
  expect_contains "$tmp/$name.err" "expected"
  expect_contains "$tmp/$name.err" "$text"
}
expect_failure bad_scenario "no_such_scenario" no_such_scenario --trials 1
expect_failure bad_flag "--trails" paper_table1 --trails 3
expect_failure bad_trials "--trials" paper_table1 --trials zero
expect_failure no_trials "received '0'" paper_table1 --trials 0
expect_failure missing_value "--json" paper_table1 --json
expect_failure no_scenario "received 0 arguments"
echo "name: broken" >"$tmp/broken.yaml"
expect_failure broken_file "broken.yaml" "$tmp/broken.yaml"

run help --help
[[ $status -eq 0 ]] || fail "--help exited $status"
expect_contains "$tmp/help.out" "usage: pbvs_experiment SCENARIO"

if [[ $failures -ne 0 ]]; then
  echo "$failures check(s) failed" >&2
  exit 1
fi
echo "experiment runner: all checks passed"
