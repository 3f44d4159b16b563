#!/usr/bin/env python3
"""Read a pbvs run's recording (lcm-logger's run.lcmlog) into Python, and an example of it.

As a module:

    import sys; sys.path.insert(0, "tools")
    import pbvs_log
    log = pbvs_log.read("runs/<date-time>/run.lcmlog")
    poses = log.messages["TARGET_POSE"]               # [(receive_utime, target_pose_t), ...]
    t, rms, final = pbvs_log.model_error(log)         # the model's error against SIM_TRUTH

As a tool (the example):

    python3 tools/pbvs_log.py runs/<date-time>/run.lcmlog [--plot model_rms.png]

prints the events per channel and the final model error, computed as pbvs_evaluate computes
it (the free coordinates of eq. 15, |estimate - truth|, their RMS), and with --plot draws
the model's RMS error against time (matplotlib).

The message classes are the ones the build generates (lcm-gen --python into
build/lcm_types/python); set PBVS_LCM_PYTHON (or --types DIR) to use another build. No
third-party package is needed: the log format (LCM's event log) is read here, and every
length in it is checked against the file before anything is read or kept, so a damaged or
hostile log gives a clear error or a count of malformed events, never a crash. Messages are
not authenticated here (the run's key is not needed to read a log).
"""

import argparse
import math
import os
import struct
import sys

SYNC = 0xEDA1DA01
HEADER = struct.Struct(">IqqII")  # sync, event number, utime, channel length, data length
MAX_CHANNEL_BYTES = 256
MAX_EVENT_BYTES = 64 * 1024 * 1024  # far above the largest message (a 640x480 image, 307 kB)

# The project's channels and their types (lib/lcm_bridge/channels.h).
CHANNEL_TYPES = {
    "ROBOT_STATUS": "robot_status_t",
    "ROBOT_COMMAND": "robot_command_t",
    "SIM_ROBOT_TRUTH": "sim_robot_truth_t",
    "CAMERA_IMAGE": "image_t",
    "IMAGE_FEATURES": "image_features_t",
    "FEATURE_PREDICTION": "image_features_t",
    "SIM_TRUTH": "sim_truth_t",
    "TARGET_POSE": "target_pose_t",
    "TARGET_MODEL": "target_model_t",
    "PBVS_STATUS": "servo_status_t",
    "PBVS_HEALTH": "process_health_t",
}


class LogError(Exception):
    """The file is not an LCM log, or is damaged after its last whole event."""


def _load_types(types_dir):
    candidates = [types_dir, os.environ.get("PBVS_LCM_PYTHON"),
                  os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "build",
                               "lcm_types", "python")]
    for directory in candidates:
        if directory and os.path.isfile(os.path.join(directory, "pbvs", "__init__.py")):
            sys.path.insert(0, os.path.abspath(directory))
            import pbvs  # noqa: E402  (the generated package)
            return pbvs
    raise LogError("expected the generated Python types (build/lcm_types/python/pbvs): build "
                   "first (scripts/build.sh), or set PBVS_LCM_PYTHON / --types to their folder")


def events(path):
    """Yields (event number, receive utime, channel, data bytes) for each event of the log."""
    size = os.path.getsize(path)
    with open(path, "rb") as f:
        offset = 0
        while offset < size:
            header = f.read(HEADER.size)
            if len(header) < HEADER.size:
                raise LogError(f"{path}: {size - offset} bytes at offset {offset}: expected an "
                               f"event header of {HEADER.size} bytes")
            sync, number, utime, channel_bytes, data_bytes = HEADER.unpack(header)
            if sync != SYNC:
                raise LogError(f"{path}: offset {offset}: expected the sync word 0x{SYNC:08X}, "
                               f"received 0x{sync:08X}")
            remaining = size - offset - HEADER.size
            if channel_bytes > MAX_CHANNEL_BYTES or data_bytes > MAX_EVENT_BYTES or \
                    channel_bytes + data_bytes > remaining:
                raise LogError(f"{path}: offset {offset}: event {number} claims {channel_bytes} "
                               f"channel and {data_bytes} data bytes, {remaining} remain")
            channel = f.read(channel_bytes).decode("utf-8", "replace")
            data = f.read(data_bytes)
            yield number, utime, channel, data
            offset += HEADER.size + channel_bytes + data_bytes


class Log:
    """Every event of a log, decoded: messages[channel] = [(receive_utime, message), ...]."""

    def __init__(self):
        self.messages = {}
        self.malformed = {}  # channel -> events that did not decode as the channel's type
        self.other = {}      # channel -> events on channels that are not the project's
        self.damage = ""     # why reading stopped before the file's end ("" if it did not)


def read(path, types_dir=None, channels=None):
    """Reads the log at `path`; `channels` (a set) keeps only those channels. A log damaged
    or cut short (a run killed while recording) keeps every whole event before the damage and
    says why in log.damage; a file with no whole event at all raises LogError."""
    types = _load_types(types_dir)
    log = Log()
    read_any = False
    try:
        for _, utime, channel, data in events(path):
            read_any = True
            _keep(log, types, utime, channel, data, channels)
    except LogError as e:
        if not read_any:
            raise
        log.damage = str(e)
    return log


def _keep(log, types, utime, channel, data, channels):
    """Decodes one event into `log`."""
    if channels is not None and channel not in channels:
        return
    type_name = CHANNEL_TYPES.get(channel)
    if type_name is None:
        log.other[channel] = log.other.get(channel, 0) + 1
        return
    try:
        message = getattr(types, type_name).decode(data)
    except (struct.error, ValueError, OverflowError, MemoryError):
        log.malformed[channel] = log.malformed.get(channel, 0) + 1
        return
    log.messages.setdefault(channel, []).append((utime, message))


def _free_coordinates(labels, origin, axis, plane):
    """(point index, axis) of each free coordinate, in the model vector's order (eq. 15)."""
    free = []
    for j, label in enumerate(labels):
        count = 0 if label == origin else 1 if label == axis else 2 if label == plane else 3
        free.extend((j, c) for c in range(count))
    return free


def model_error(log):
    """The model's error against SIM_TRUTH, as pbvs_evaluate computes it: for each
    TARGET_MODEL, |estimate - truth| of the free coordinates and their RMS (m). Returns
    (t in s since the first image, RMS per model message, the last message's errors as a
    {coordinate name: m} dict); ([], [], {}) without models or truth."""
    models = log.messages.get("TARGET_MODEL", [])
    truths = log.messages.get("SIM_TRUTH", [])
    if not models or not truths:
        return [], [], {}
    truth = truths[0][1]
    true_points = dict(zip(truth.labels, truth.points_O))
    images = log.messages.get("CAMERA_IMAGE", [])
    start = images[0][1].utime if images else truth.utime
    t, rms, final = [], [], {}
    for _, model in models:
        labels = list(model.labels)
        if len(labels) < 3 or any(label not in true_points for label in labels):
            continue
        errors = {}
        for j, axis in _free_coordinates(labels, model.origin_label, model.axis_label,
                                         model.plane_label):
            name = "XYZ"[axis] + str(labels[j])
            errors[name] = abs(model.points_O[j][axis] - true_points[labels[j]][axis])
        t.append(1e-6 * (model.utime - start))
        rms.append(math.sqrt(sum(e * e for e in errors.values()) / len(errors)) if errors else 0.0)
        final = errors
    return t, rms, final


def main():
    parser = argparse.ArgumentParser(description="Reads a pbvs run log; prints the events per "
                                     "channel and the final model error.")
    parser.add_argument("log")
    parser.add_argument("--types", help="folder of the generated Python types")
    parser.add_argument("--plot", help="PNG of the model's RMS error against time")
    args = parser.parse_args()
    try:
        log = read(args.log, args.types)
    except (LogError, OSError) as e:
        print(f"pbvs_log: {e}", file=sys.stderr)
        return 1
    if log.damage:
        print(f"pbvs_log: read up to the damage only: {log.damage}", file=sys.stderr)
    for channel in sorted(log.messages):
        bad = log.malformed.get(channel, 0)
        print(f"{channel}: {len(log.messages[channel])} messages" +
              (f", {bad} malformed" if bad else ""))
    for channel, count in sorted(log.malformed.items()):
        if channel not in log.messages:
            print(f"{channel}: 0 messages, {count} malformed")
    t, rms, final = model_error(log)
    if not rms:
        print("model error: no TARGET_MODEL with SIM_TRUTH in the log")
        return 0
    print(f"final model error: RMS {1e3 * rms[-1]:.3f} mm, max {1e3 * max(final.values()):.3f} "
          f"mm over {len(final)} coordinates ({len(rms)} model messages)")
    if args.plot:
        try:
            import matplotlib
            matplotlib.use("Agg")
            import matplotlib.pyplot as plt
        except ImportError:
            print("pbvs_log: --plot needs matplotlib (Debian: python3-matplotlib; run "
                  "/usr/bin/python3)", file=sys.stderr)
            return 3
        figure, axes = plt.subplots(figsize=(10, 6))
        axes.semilogy(t, [1e3 * r for r in rms])
        axes.set_xlabel("t (s)")
        axes.set_ylabel("model RMS error (mm)")
        axes.set_title("Model error against SIM_TRUTH (" + os.path.basename(args.log) + ")")
        axes.grid(True, which="both", alpha=0.3)
        figure.savefig(args.plot, dpi=100)
        print(f"plot: {args.plot}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
