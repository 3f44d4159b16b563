#!/usr/bin/env python3
"""The helper of scripts/run_hand_eye_refinement.sh (the real-process acceptance of the online
hand-eye refinement, lib/estimator_node/hand_eye_refiner.h). Two commands:

  perturb TRUE_CAMERA_YAML OUT_CAMERA_YAML --translation M --rotation-deg D --seed N
      writes OUT_CAMERA_YAML: TRUE_CAMERA_YAML with its X_EC told wrong by |p| = M and a
      rotation of D deg, in random directions drawn from N (translation direction and rotation
      axis uniform on the sphere), the error in C as sim/closed_loop/closed_loop_scenario.cpp
      puts it: X_EC_told = X_EC_true * X_CC', X_CC' = (R(axis, D), p). Every other line of the
      file is kept. Prints the told X_EC and its error on one line.

  summarize RUN_DIR --true-camera TRUE_CAMERA_YAML --told-camera TOLD_CAMERA_YAML
            --launch-status CODE [--types DIR]
      reads RUN_DIR/evaluation.json (pbvs_evaluate) and RUN_DIR/run.lcmlog (TARGET_MODEL,
      through tools/pbvs_log.py and the build's generated types) and prints the run's one-line
      summary; writes it to RUN_DIR/summary.txt and the figures to RUN_DIR/summary.json.

Python 3 and PyYAML only (no numpy): the 3x3 algebra is done here.
"""

import argparse
import json
import math
import os
import random
import re
import sys

import yaml

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "tools"))

DEG = 180.0 / math.pi
HAND_EYE_STATES = {0: "CONFIG", 1: "REFINING", 2: "REFINED"}


class Error(Exception):
    pass


# --- 3x3 rotations and poses (R as a list of rows, p as a list) -----------------------------

def matmul(a, b):
    return [[sum(a[i][k] * b[k][j] for k in range(3)) for j in range(3)] for i in range(3)]


def matvec(a, v):
    return [sum(a[i][k] * v[k] for k in range(3)) for i in range(3)]


def transpose(a):
    return [[a[j][i] for j in range(3)] for i in range(3)]


def rot_x(a):
    c, s = math.cos(a), math.sin(a)
    return [[1, 0, 0], [0, c, -s], [0, s, c]]


def rot_y(a):
    c, s = math.cos(a), math.sin(a)
    return [[c, 0, s], [0, 1, 0], [-s, 0, c]]


def rot_z(a):
    c, s = math.cos(a), math.sin(a)
    return [[c, -s, 0], [s, c, 0], [0, 0, 1]]


def rotation_from_rpy(rpy):
    """R = Rz(phi) Ry(theta) Rx(psi), rpy = [phi, theta, psi] in rad (docs/DESIGN.md)."""
    return matmul(rot_z(rpy[0]), matmul(rot_y(rpy[1]), rot_x(rpy[2])))


def rpy_from_rotation(r):
    theta = -math.asin(max(-1.0, min(1.0, r[2][0])))
    phi = math.atan2(r[1][0], r[0][0])
    psi = math.atan2(r[2][1], r[2][2])
    return [phi, theta, psi]


def axis_angle(axis, angle):
    x, y, z = axis
    c, s, t = math.cos(angle), math.sin(angle), 1.0 - math.cos(angle)
    return [[c + x * x * t, x * y * t - z * s, x * z * t + y * s],
            [y * x * t + z * s, c + y * y * t, y * z * t - x * s],
            [z * x * t - y * s, z * y * t + x * s, c + z * z * t]]


def rotation_angle(r):
    return math.acos(max(-1.0, min(1.0, (r[0][0] + r[1][1] + r[2][2] - 1.0) / 2.0)))


def relative(true_pose, other_pose):
    """X_CC' = X_EC_true^-1 * X_EC_other: (R, p) of the other camera frame in the true one."""
    (r_t, p_t), (r_o, p_o) = true_pose, other_pose
    rt_t = transpose(r_t)
    return matmul(rt_t, r_o), matvec(rt_t, [p_o[i] - p_t[i] for i in range(3)])


def pose_error(true_pose, other_pose):
    """(mm, deg) of the other X_EC against the true one."""
    r, p = relative(true_pose, other_pose)
    return 1e3 * math.sqrt(sum(x * x for x in p)), DEG * rotation_angle(r)


def random_direction(rng):
    while True:
        v = [rng.gauss(0.0, 1.0) for _ in range(3)]
        n = math.sqrt(sum(x * x for x in v))
        if n > 1e-9:
            return [x / n for x in v]


# --- camera.yaml ------------------------------------------------------------------------------

def read_x_ec(path):
    try:
        with open(path) as f:
            doc = yaml.safe_load(f)
    except (OSError, yaml.YAMLError) as e:
        raise Error(f"{path}: expected a readable camera YAML file, received: {e}")
    x_ec = doc.get("X_EC") if isinstance(doc, dict) else None
    if not isinstance(x_ec, dict) or "translation" not in x_ec or \
            ("rpy_deg" not in x_ec and "rpy" not in x_ec):
        raise Error(f"{path}: key 'X_EC': expected {{translation: [m], rpy_deg: [deg] | rpy: [rad]}}, "
                    f"received {x_ec!r}")
    p = [float(x) for x in x_ec["translation"]]
    rpy = [float(x) / DEG for x in x_ec["rpy_deg"]] if "rpy_deg" in x_ec else \
        [float(x) for x in x_ec["rpy"]]
    if len(p) != 3 or len(rpy) != 3:
        raise Error(f"{path}: key 'X_EC': expected 3 numbers in translation and rpy, received {x_ec!r}")
    return rotation_from_rpy(rpy), p


def fmt(v, digits):
    return "[" + ", ".join(f"{x:.{digits}f}" for x in v) + "]"


def perturb(args):
    if not (args.translation >= 0.0 and math.isfinite(args.translation)):
        raise Error(f"--translation: expected a number >= 0 (m), received {args.translation}")
    if not (0.0 <= args.rotation_deg < 180.0):
        raise Error(f"--rotation-deg: expected a number in [0, 180) (deg), received {args.rotation_deg}")
    true_pose = read_x_ec(args.true_camera)
    rng = random.Random(args.seed)
    p_dir = random_direction(rng)
    axis = random_direction(rng)
    r_d = axis_angle(axis, args.rotation_deg / DEG)
    p_d = [args.translation * x for x in p_dir]
    r_t, p_t = true_pose
    told = (matmul(r_t, r_d), [p_t[i] + matvec(r_t, p_d)[i] for i in range(3)])
    text = open(args.true_camera).read()
    block = re.compile(r"^X_EC:.*\n(?:[ \t]+\S.*\n|[ \t]*#.*\n)*", re.M)
    if len(block.findall(text)) != 1:
        raise Error(f"{args.true_camera}: expected one top-level 'X_EC:' mapping to replace")
    new_block = ("X_EC:  # told wrong by scripts/run_hand_eye_refinement.sh: "
                 f"{1e3 * args.translation:g} mm, {args.rotation_deg:g} deg, seed {args.seed}\n"
                 f"  translation: {fmt(told[1], 9)}  # m\n"
                 f"  rpy_deg: {fmt([DEG * a for a in rpy_from_rotation(told[0])], 9)}\n")
    with open(args.out_camera, "w") as f:
        f.write(block.sub(lambda _: new_block, text, count=1))
    # What the processes will read must be what was meant.
    mm, deg = pose_error(true_pose, read_x_ec(args.out_camera))
    if abs(mm - 1e3 * args.translation) > 1e-5 or abs(deg - args.rotation_deg) > 1e-6:
        raise Error(f"{args.out_camera}: the X_EC written is {mm:.6f} mm / {deg:.6f} deg off, "
                    f"expected {1e3 * args.translation} mm / {args.rotation_deg} deg")
    print(f"told X_EC: p = {fmt(told[1], 6)} m, rpy = "
          f"{fmt([DEG * a for a in rpy_from_rotation(told[0])], 4)} deg; error {mm:.3f} mm along "
          f"{fmt(p_dir, 3)}_C, {deg:.3f} deg about {fmt(axis, 3)}_C (seed {args.seed})")


# --- the run's summary ------------------------------------------------------------------------

def read_target_models(log_path, types_dir):
    """(first image utime, [(publish_utime, state, X_EC pose, std mm, std deg, message)])."""
    import pbvs_log  # tools/pbvs_log.py: the event reader, every length checked
    types_dir = types_dir or os.environ.get("PBVS_LCM_PYTHON") or \
        os.path.join(ROOT, "build", "lcm_types", "python")
    if not os.path.isfile(os.path.join(types_dir, "pbvs", "__init__.py")):
        raise Error(f"expected the generated Python types in {types_dir}/pbvs (build first)")
    sys.path.insert(0, os.path.abspath(types_dir))
    import pbvs as types  # the build's lcm-gen --python classes
    start = None   # pbvs_evaluate's origin: the first CAMERA_IMAGE's utime
    truth_start = None  # else the first SIM_TRUTH's
    models = []
    damage = ""
    try:
        for _, _, channel, data in pbvs_log.events(log_path):
            if channel == "CAMERA_IMAGE" and start is None:
                start = types.image_t.decode(data).utime
            elif channel == "SIM_TRUTH" and truth_start is None:
                truth_start = types.sim_truth_t.decode(data).utime
            elif channel == "TARGET_MODEL":
                try:
                    m = types.target_model_t.decode(data)
                except Exception:  # a malformed event is skipped, as pbvs_log counts it
                    continue
                models.append((m.publish_utime, HAND_EYE_STATES.get(m.hand_eye_state, str(m.hand_eye_state)),
                               (rotation_from_rpy(list(m.rpy_EC)), list(m.p_EC)),
                               [1e3 * x for x in m.std_p_EC], [DEG * x for x in m.std_theta_EC],
                               m.hand_eye_message))
    except pbvs_log.LogError as e:
        damage = str(e)
    return (start if start is not None else truth_start), models, damage


def num(x, digits):
    return "-" if x is None else f"{x:.{digits}f}"


def summarize(args):
    run = args.run_dir
    true_pose = read_x_ec(args.true_camera)
    told_mm, told_deg = pose_error(true_pose, read_x_ec(args.told_camera))
    s = {"run_dir": run, "told_error_mm": told_mm, "told_error_deg": told_deg,
         "launch_exit_code": args.launch_status, "label": args.label}
    problems = []
    if args.launch_status != 0:
        problems.append(f"launcher exited {args.launch_status}")
    eval_path = os.path.join(run, "evaluation.json")
    e = {}
    if os.path.isfile(eval_path):
        try:
            e = json.load(open(eval_path))
        except ValueError as ex:
            problems.append(f"evaluation.json unreadable: {ex}")
    else:
        problems.append("no evaluation.json (pbvs_evaluate did not run or failed)")
    s["converged_at_end"] = bool(e.get("controller_converged", False))
    s["time_to_converged_s"] = e.get("time_to_converged_s")
    s["final_error_mm"] = e.get("servo_final_error_mm")
    s["final_error_deg"] = e.get("servo_final_error_deg")
    s["final_mode"] = e.get("final_mode")
    s["final_reason"] = e.get("final_reason")
    s["final_message"] = e.get("final_message")
    s["model_rmse_mm"] = e.get("model_rmse_mm")
    s["holds"] = e.get("holds")
    s["states"] = [f"{st.get('mode')}@{num(st.get('start_s'), 1)}" for st in e.get("states", [])]
    log_path = os.path.join(run, "run.lcmlog")
    start, models, damage = (None, [], "")
    if os.path.isfile(log_path) and os.path.getsize(log_path) > 0:
        try:
            start, models, damage = read_target_models(log_path, args.types)
        except Exception as ex:  # the summary must still be written
            problems.append(f"run.lcmlog unreadable: {ex}")
    else:
        problems.append("no run.lcmlog")
    if damage:
        problems.append(f"run.lcmlog damaged: {damage}")
    s["target_models"] = len(models)
    t = (lambda u: None if start is None else 1e-6 * (u - start))
    refined = [m for m in models if m[1] == "REFINED"]
    first_refined = refined[0] if refined else None
    last_refined = refined[-1] if refined else None
    s["time_refined_s"] = t(first_refined[0]) if first_refined else None
    first_refining = next((m for m in models if m[1] == "REFINING"), None)
    s["time_refining_s"] = t(first_refining[0]) if first_refining else None
    # How often REFINED was entered, and whether it was left again (an estimator restart).
    entries, previous = 0, None
    for m in models:
        if m[1] == "REFINED" and previous != "REFINED":
            entries += 1
        previous = m[1]
    s["refined_entries"] = entries
    s["final_hand_eye_state"] = models[-1][1] if models else None
    if last_refined:
        s["refined_error_mm"], s["refined_error_deg"] = pose_error(true_pose, last_refined[2])
        s["refined_std_mm"] = last_refined[3]
        s["refined_std_deg"] = last_refined[4]
        s["first_refined_error_mm"], s["first_refined_error_deg"] = pose_error(true_pose, first_refined[2])
        # Per axis of the true C: the translation error and the rotation vector, in std units.
        r_err, p_err = relative(true_pose, last_refined[2])
        s["refined_error_p_C_mm"] = [1e3 * x for x in p_err]
        s["refined_error_p_over_std"] = [1e3 * p_err[i] / last_refined[3][i] if last_refined[3][i] else None
                                         for i in range(3)]
    else:
        s["refined_error_mm"] = s["refined_error_deg"] = None
    if models:
        s["final_x_ec_error_mm"], s["final_x_ec_error_deg"] = pose_error(true_pose, models[-1][2])
    messages = [m[5] for m in models if m[5]]
    s["last_hand_eye_message"] = messages[-1] if messages else ""
    # The controller's adoption of the refined X_EC (its log line).
    adopted = []
    controller_log = os.path.join(run, "controller.log")
    if os.path.isfile(controller_log):
        for line in open(controller_log, errors="replace"):
            if "using the X_EC the estimator refined" in line:
                mt = re.match(r"\[t\+\s*([0-9.]+)", line)
                adopted.append(float(mt.group(1)) if mt else None)
    s["controller_adopted_at_s"] = adopted  # launcher's clock (t+ of the log lines)
    s["problems"] = problems
    conv = "y" if s["converged_at_end"] else ("came, then left" if s["time_to_converged_s"] is not None else "n")
    line = (f"{args.label}: told X_EC error {told_mm:.2f} mm / {told_deg:.2f} deg | CONVERGED {conv}"
            f" at {num(s['time_to_converged_s'], 1)} s | true final error {num(s['final_error_mm'], 3)} mm /"
            f" {num(s['final_error_deg'], 3)} deg | REFINED at {num(s['time_refined_s'], 1)} s"
            f" (final state {s['final_hand_eye_state']}; controller adopted a refined X_EC"
            f" {len(adopted)}x) | refined X_EC error"
            f" {num(s['refined_error_mm'], 3)} mm / {num(s['refined_error_deg'], 3)} deg"
            f" | final mode {s['final_mode']}"
            + ("" if s["converged_at_end"] else f" ({s['final_reason']}: {s['final_message']})")
            + f" | last hand_eye_message: \"{s['last_hand_eye_message']}\""
            + (f" | PROBLEMS: {'; '.join(problems)}" if problems else ""))
    s["summary"] = line
    with open(os.path.join(run, "summary.txt"), "w") as f:
        f.write(line + "\n")
    with open(os.path.join(run, "summary.json"), "w") as f:
        json.dump(s, f, indent=2)
    print(line)


def table(args):
    """The Markdown table of every run's summary.json under the directories given."""
    rows = []
    for d in args.run_dirs:
        path = os.path.join(d, "summary.json")
        if os.path.isfile(path):
            rows.append(json.load(open(path)))
    print("| run | told X_EC error (mm / deg) | CONVERGED | time to CONVERGED (s) | true final error "
          "(mm / deg) | REFINED at (s) | refined X_EC error (mm / deg) | final mode |")
    print("|---|---|---|---|---|---|---|---|")
    for s in rows:
        conv = "y" if s["converged_at_end"] else ("left" if s["time_to_converged_s"] is not None else "n")
        print(f"| {s['label']} | {s['told_error_mm']:.2f} / {s['told_error_deg']:.2f} | {conv} | "
              f"{num(s['time_to_converged_s'], 1)} | {num(s['final_error_mm'], 3)} / "
              f"{num(s['final_error_deg'], 3)} | {num(s['time_refined_s'], 1)} | "
              f"{num(s['refined_error_mm'], 3)} / {num(s['refined_error_deg'], 3)} | {s['final_mode']} |")


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    sub = parser.add_subparsers(dest="command", required=True)
    p = sub.add_parser("perturb")
    p.add_argument("true_camera")
    p.add_argument("out_camera")
    p.add_argument("--translation", type=float, required=True)
    p.add_argument("--rotation-deg", type=float, required=True)
    p.add_argument("--seed", type=int, required=True)
    q = sub.add_parser("summarize")
    q.add_argument("run_dir")
    q.add_argument("--true-camera", required=True)
    q.add_argument("--told-camera", required=True)
    q.add_argument("--launch-status", type=int, default=0)
    q.add_argument("--label", default="run")
    q.add_argument("--types", default=None)
    r = sub.add_parser("table")
    r.add_argument("run_dirs", nargs="*")
    args = parser.parse_args()
    try:
        {"perturb": perturb, "summarize": summarize, "table": table}[args.command](args)
    except Error as e:
        print(f"hand_eye_refinement.py: {e}", file=sys.stderr)
        sys.exit(2)


if __name__ == "__main__":
    main()
