#!/usr/bin/env bash
# Issue 12's camera-driver acceptance: a closed-loop run records the camera sim's frames
# (--save-frames) and its live IMAGE_FEATURES; the frames are written as a lossless video
# (pbvs_frames_to_video, FFV1) and kept as an image folder; each is played through
# pbvs_camera -> pbvs_tracker -> pbvs_estimator on real LCM, and the features compared with
# the live ones frame by frame, the frames counted and the stamps checked; then a live
# source that stalls (a GStreamer pipeline fed 30 frames, then nothing) must end with a
# message, and the time from its last frame to its exit is measured.
#   scripts/run_camera_replay.sh [BUILD_DIR] [DURATION_S]      (about 5 min at 60 s)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="$(cd "${1:-$root/build}" && pwd)"; duration="${2:-60}"
bin="$build/bin"
if [ "${PBVS_IN_NETNS:-}" != 1 ]; then exec "$root/scripts/netns_run.sh" "$0" "$build" "$duration"; fi
out="$(mktemp -d /tmp/pbvs_camera_replay.XXXXXX)"
export LCM_DEFAULT_URL="udpm://239.255.76.67:7667?ttl=0&recv_buf_size=8388608"

echo "camera replay: recording $duration s of the closed loop with its frames ..."
"$root/sim/launch.sh" --build-dir "$build" --headless --duration "$duration" --run-dir "$out/live" \
  --camera-sim-args "--save-frames $out/frames" > "$out/live.txt" 2>&1 || { tail -n 20 "$out/live.txt"; exit 1; }
frames=$(ls "$out/frames" | wc -l)
echo "camera replay: $frames frames saved"
"$bin/pbvs_frames_to_video" --frames "$out/frames" --out "$out/footage.mkv"
export PBVS_BUS_KEY_FILE="$out/live/bus.key"

play() {  # NAME SOURCE: pbvs_camera -> tracker -> estimator, recorded
  local name="$1" source="$2"
  lcm-logger -q -f "$out/$name.lcmlog" > /dev/null 2>&1 & local logger=$!
  "$bin/pbvs_tracker" > "$out/${name}_tracker.log" 2>&1 & local tracker=$!
  "$bin/pbvs_estimator" > "$out/${name}_estimator.log" 2>&1 & local estimator=$!
  sleep 1.5
  "$bin/pbvs_camera" --source "$source" --rate 30 > "$out/${name}_camera.log" 2>&1 || {
    echo "pbvs_camera on $source exited $?"; tail -n 5 "$out/${name}_camera.log"; }
  sleep 1
  kill -INT "$tracker" "$estimator"; wait "$tracker" "$estimator" || true
  kill -INT "$logger"; wait "$logger" || true
  grep -o "the source ended after [0-9]* frames" "$out/${name}_camera.log" || true
  grep -o "[0-9]* frames captured, [0-9]* published, [0-9]* overwritten" "$out/${name}_camera.log" || true
  tail -n 1 "$out/${name}_estimator.log"
}
echo "camera replay: the folder ..."
play folder "folder:$out/frames"
echo "camera replay: the lossless video ..."
play video "file:$out/footage.mkv"

python3 - "$out" <<'PY'
import os, struct, sys
out = sys.argv[1]
def events(path):
    data = open(path, 'rb').read()
    pos = 0
    while pos + 28 <= len(data):
        sync, event, ts, clen, dlen = struct.unpack('>IqqII', data[pos:pos + 28])
        assert sync == 0xEDA1DA01, 'bad sync'
        channel = data[pos + 28:pos + 28 + clen].decode()
        yield ts, channel, data[pos + 28 + clen:pos + 28 + clen + dlen]
        pos += 28 + clen + dlen
def features(path):  # image_features_t after its 8-byte fingerprint
    frames = {}
    for ts, channel, p in events(path):
        if channel != 'IMAGE_FEATURES':
            continue
        utime, publish, seq, n = struct.unpack('>qqqi', p[8:36])
        pos, feats = 36, {}
        for _ in range(n):
            label, u, v, found = struct.unpack('>iddb', p[pos:pos + 21])
            feats[label] = (bool(found), u, v)
            pos += 21 + 32
        frames[seq] = (utime, feats)
    return frames
def images(path):
    out = []
    for ts, channel, p in events(path):
        if channel == 'CAMERA_IMAGE':
            out.append(struct.unpack('>qq', p[8:24]))
    return out
saved = sorted(int(f[6:12]) for f in os.listdir(f'{out}/frames'))
live = features(f'{out}/live/run.lcmlog')
print(f"live run: {len(live)} feature frames, {len(saved)} frames saved")
folder_replay, video_replay = features(f'{out}/folder.lcmlog'), features(f'{out}/video.lcmlog')
print(f"folder against video: {sum(folder_replay.get(i) == video_replay.get(i) for i in folder_replay)} "
      f"of {len(folder_replay)} frames' features identical")
for name in ['folder', 'video']:
    replay = features(f'{out}/{name}.lcmlog')
    imgs = images(f'{out}/{name}.lcmlog')
    seqs = [s for _, s in imgs]
    stamps = [u for u, _ in imgs]
    steps = [b - a for a, b in zip(stamps, stamps[1:])]
    compared = identical = 0
    worst = 0.0
    for i, seq in enumerate(saved):
        if i not in replay or seq not in live:
            continue
        compared += 1
        a, b = live[seq][1], replay[i][1]
        same = a.keys() == b.keys() and all(a[k][0] == b[k][0] for k in a)
        for k in a.keys() & b.keys():
            if a[k][0] and b[k][0]:
                worst = max(worst, abs(a[k][1] - b[k][1]), abs(a[k][2] - b[k][2]))
                same = same and a[k][1:] == b[k][1:]
        identical += same
    print(f"{name}: {len(imgs)} images on the bus of {len(saved)} (seq 0..{max(seqs) if seqs else -1}, "
          f"{len(saved) - len(set(seqs))} missing), stamps {'increasing' if steps and min(steps) > 0 else 'NOT increasing'} "
          f"({min(steps) / 1e3:.1f} .. {max(steps) / 1e3:.1f} ms apart); {len(replay)} feature frames; "
          f"{identical} of {compared} frames' features identical to the live ones (largest difference {worst:.3g} px)")
PY

echo "camera replay: a live source that stalls after 30 frames ..."
lcm-logger -q -f "$out/stall.lcmlog" > /dev/null 2>&1 & logger=$!
sleep 0.5
mkfifo "$out/stall.fifo"
"$bin/pbvs_camera" --source "gstreamer:fdsrc fd=0 ! rawvideoparse width=640 height=480 format=gray8 framerate=30/1 ! appsink" \
  < "$out/stall.fifo" > "$out/stall_camera.log" 2>&1 & camera=$!
(head -c $((640 * 480 * 30)) /dev/urandom; sleep 10) > "$out/stall.fifo" & feeder=$!
wait "$camera" && code=0 || code=$?
exit_utime=$(date +%s%6N)
kill "$feeder" 2> /dev/null || true
kill -INT "$logger"; wait "$logger" || true
grep -o "no frame from .* for 2 s (stall_timeout_s): stopping.*" "$out/stall_camera.log" | head -n 1
python3 - "$out/stall.lcmlog" "$exit_utime" "$code" <<'PY'
import struct, sys
data = open(sys.argv[1], 'rb').read()
pos, last = 0, None
while pos + 28 <= len(data):
    sync, event, ts, clen, dlen = struct.unpack('>IqqII', data[pos:pos + 28])
    if data[pos + 28:pos + 28 + clen].decode() == 'CAMERA_IMAGE':
        last = ts
    pos += 28 + clen + dlen
print(f"stall: exit status {sys.argv[3]}, {(int(sys.argv[2]) - last) / 1e6:.2f} s from the last frame on the bus to the exit")
PY
echo "camera replay: runs in $out"
