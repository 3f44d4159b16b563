#!/usr/bin/env bash
# pbvs_camera as a real process on real LCM, in a private network namespace:
#  1. footage: the camera sim's images of the target (robot sim at home) saved to a folder;
#  2. that folder played by pbvs_camera --source folder: at 30 Hz, with the tracker: every
#     frame on CAMERA_IMAGE (seq 0..N-1, stamps increasing), every one tracked, and a clean
#     exit at the end of the recording;
#  3. a live GStreamer pipeline (videotestsrc): its frames published, clean exit at its end;
#  4. a pipeline of another size than camera.yaml's: refused at once with both sizes, exit 1;
#  5. a source that cannot open: a message naming it, exit 1; SIGINT: a clean stop, exit 0.
#   camera_driver_test.sh BIN_DIR
set -euo pipefail
bin="$1"
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
if [ "${PBVS_IN_NETNS:-}" != 1 ]; then exec "$root/scripts/netns_run.sh" "$0" "$@"; fi
source "$root/tests/integration/bus_test_env.sh" camera_driver

# 1. Footage from the camera sim.
mkdir -p "$out/frames"
"$bin/pbvs_robot_sim" > "$out/robot_sim.log" 2>&1 & robot=$!
"$bin/pbvs_camera_sim" --save-frames "$out/frames" > "$out/camera_sim.log" 2>&1 & sim=$!
sleep 3
kill -INT "$sim" "$robot"; wait "$sim" || true; wait "$robot" || true
frames=$(find "$out/frames" -name '*.png' | wc -l)
[ "$frames" -ge 30 ] || fail "expected at least 30 saved frames, found $frames"
echo "footage: $frames frames from the camera sim"

# 2. The footage through pbvs_camera and the tracker, recorded.
lcm-logger -q -f "$out/play.lcmlog" & logger=$!
"$bin/pbvs_tracker" > "$out/tracker.log" 2>&1 & tracker=$!
sleep 1
timeout 60 "$bin/pbvs_camera" --source "folder:$out/frames" --rate 30 > "$out/camera.log" 2>&1 ||
  fail "pbvs_camera on the folder exited $?"
sleep 1
kill -INT "$tracker"; wait "$tracker" || true
kill -INT "$logger"; wait "$logger" || true
grep -q "the source ended after $frames frames" "$out/camera.log" || fail "no end-of-recording message"
grep -q "$frames frames captured, $frames published, 0 overwritten" "$out/camera.log" ||
  fail "expected all $frames frames published"
"$bin/pbvs_log_check" "$out/play.lcmlog" > "$out/check.txt" || true
cat "$out/check.txt"
grep -q "| CAMERA_IMAGE | $frames | 0 |" "$out/check.txt" || fail "expected $frames valid CAMERA_IMAGE in the log"
grep -q "| IMAGE_FEATURES | $frames | 0 |" "$out/check.txt" || fail "expected every image tracked"
# The tracker found the target's 5 dots in every frame of the footage.
grep -q "totals: frames $frames, found $((5 * frames))," "$out/tracker.log" ||
  fail "expected all 5 dots found in each of the $frames frames: $(grep -o 'totals: frames [0-9]*, found [0-9]*' "$out/tracker.log" | tail -n 1)"
python3 - "$out/play.lcmlog" "$frames" "$root" <<'PY' || fail "the images' seq or stamps are wrong"
import struct, sys
# Reads the lcm-logger file by its event framing and image_t's fixed header (LCM's
# fingerprint, then int64 utime, int64 seq, int32 width, height): seq 0..N-1 in order and
# utime strictly increasing at about 30 Hz.
path, n = sys.argv[1], int(sys.argv[2])
data = open(path, 'rb').read()
pos, seqs, stamps = 0, [], []
while pos + 28 <= len(data):
    sync, event, ts, clen, dlen = struct.unpack('>IqqII', data[pos:pos + 28])
    assert sync == 0xEDA1DA01, 'bad sync'
    channel = data[pos + 28:pos + 28 + clen].decode()
    payload = data[pos + 28 + clen:pos + 28 + clen + dlen]
    pos += 28 + clen + dlen
    if channel == 'CAMERA_IMAGE':
        utime, seq = struct.unpack('>qq', payload[8:24])
        seqs.append(seq); stamps.append(utime)
assert seqs == list(range(n)), f'seq {seqs[:5]}... of {len(seqs)}'
steps = [b - a for a, b in zip(stamps, stamps[1:])]
assert min(steps) > 0, 'stamps not increasing'
mean = sum(steps) / len(steps)
assert 25000 < mean < 45000, f'mean frame interval {mean} us, expected ~33333'
print(f'CAMERA_IMAGE: seq 0..{n - 1}, stamps increasing, mean interval {mean:.0f} us')
PY

# 3. A live GStreamer pipeline at camera.yaml's size.
pipeline="videotestsrc num-buffers=45 ! video/x-raw,width=640,height=480,framerate=30/1 ! videoconvert ! video/x-raw,format=GRAY8 ! appsink"
timeout 30 "$bin/pbvs_camera" --source "gstreamer:$pipeline" > "$out/gst.log" 2>&1 || fail "pbvs_camera on GStreamer exited $?"
grep -q "45 frames captured" "$out/gst.log" || fail "expected 45 frames from the pipeline"
grep -Eq "live: the newest frame only" "$out/gst.log" || fail "a pipeline should be live"

# 4. Another size than camera.yaml's: refused with both sizes.
small="videotestsrc num-buffers=5 ! video/x-raw,width=320,height=240 ! videoconvert ! video/x-raw,format=GRAY8 ! appsink"
set +e
timeout 30 "$bin/pbvs_camera" --source "gstreamer:$small" > "$out/size.log" 2>&1; status=$?
set -e
[ "$status" -eq 1 ] || fail "expected exit 1 for a size mismatch, got $status"
grep -q "expected 640x480 images (camera.yaml's intrinsics), received 320x240" "$out/size.log" ||
  fail "no size message"

# 5. A source that cannot open, and a clean SIGINT.
set +e
"$bin/pbvs_camera" --source "v4l2:/dev/pbvs_no_such_camera" > "$out/open.log" 2>&1; status=$?
set -e
[ "$status" -eq 1 ] || fail "expected exit 1 for a missing device, got $status"
grep -q "V4L2 device /dev/pbvs_no_such_camera" "$out/open.log" || fail "no open-failure message"
"$bin/pbvs_camera" --source "folder:$out/frames" --rate 10 --loop > "$out/sigint.log" 2>&1 & camera=$!
sleep 1.5
kill -INT "$camera"
set +e; wait "$camera"; status=$?; set -e
[ "$status" -eq 0 ] || fail "expected exit 0 after SIGINT, got $status"
grep -q "stopping;" "$out/sigint.log" || fail "no stop line after SIGINT"
rm -rf "$out"
echo "camera driver test passed"
