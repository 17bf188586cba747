"""activeslam_run --mcap read back by readers written elsewhere (ctest python.ros_export):
the rosbags reader and the mcap reader (with mcap-ros2-support's decoder, which builds its
types from the schemas in the file) decode every message of a short run; the chunk CRCs and
the indexes check out; and the values are the run's: /ground_truth is trajectory_gt.tum,
map -> odom -> base_link on /tf is /pose, base_link -> laser is the world's lidar mount; a
camera run's frames are rgb8 images."""
import math
import os
import subprocess
import sys
import tempfile
from collections import Counter

from mcap.reader import NonSeekingReader, SeekingReader
from mcap_ros2.decoder import DecoderFactory
from rosbags.rosbag2 import Reader
from rosbags.typesys import Stores, get_types_from_msg, get_typestore

TOOLS = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, TOOLS)
from testing import run_tests  # noqa: E402

BUILD = os.environ.get("ACTIVESLAM_BUILD_DIR", os.path.join(TOOLS, "..", "build"))
TMP = tempfile.mkdtemp(prefix="activeslam_ros_export_")
RUN = os.path.join(TMP, "run")
STEPS = 60
TOPICS = {"/scan": "sensor_msgs/msg/LaserScan", "/odom": "nav_msgs/msg/Odometry",
          "/pose": "geometry_msgs/msg/PoseWithCovarianceStamped",
          "/initialpose": "geometry_msgs/msg/PoseWithCovarianceStamped",
          "/map": "nav_msgs/msg/OccupancyGrid", "/tf": "tf2_msgs/msg/TFMessage",
          "/cmd_vel": "geometry_msgs/msg/Twist", "/ground_truth": "nav_msgs/msg/Odometry",
          "/goal_pose": "geometry_msgs/msg/PoseStamped"}

r = subprocess.run([os.path.join(BUILD, "activeslam_run"), "--world", "four_static", "--seed", "3",
                    "--max-steps", str(STEPS), "--quiet", "--mcap", "--out", RUN],
                   capture_output=True, text=True)
if r.returncode != 0:
    print("FAIL activeslam_run --mcap:", r.stdout, r.stderr)
    sys.exit(1)
MCAP = os.path.join(RUN, "run.mcap")


def rosbags_messages(typestore):
    """(topic, stamp ns, message) of every message, decoded with `typestore`."""
    out = []
    with Reader(MCAP) as reader:
        for conn, t, raw in reader.messages():
            out.append((conn.topic, t, typestore.deserialize_cdr(raw, conn.msgtype)))
    return out


def stamp_s(header) -> float:
    return header.stamp.sec + header.stamp.nanosec * 1e-9


def yaw(q) -> float:
    return math.atan2(2 * (q.w * q.z + q.x * q.y), 1 - 2 * (q.y * q.y + q.z * q.z))


def compose(a, b):
    """Planar a * b of (x, y, yaw)."""
    c, s = math.cos(a[2]), math.sin(a[2])
    return (a[0] + c * b[0] - s * b[1], a[1] + s * b[0] + c * b[1], a[2] + b[2])


def test_rosbags_reads_every_message_with_its_own_types():
    with Reader(MCAP) as reader:
        topics = {c.topic: c.msgtype for c in reader.connections}
        count = reader.message_count
    assert topics == TOPICS, topics
    msgs = rosbags_messages(get_typestore(Stores.ROS2_HUMBLE))
    assert len(msgs) == count, (len(msgs), count)
    n = Counter(t for t, _, _ in msgs)
    gt_lines = sum(1 for _ in open(os.path.join(RUN, "trajectory_gt.tum")))
    assert n["/scan"] == n["/odom"] == n["/ground_truth"] == n["/pose"], n
    assert n["/scan"] >= STEPS, n
    assert gt_lines == n["/ground_truth"] + 1, (gt_lines, n)  # the TUM file ends after the last step
    assert n["/initialpose"] == 1 and n["/goal_pose"] == 1, n  # latched: sent once
    assert n["/map"] >= 1 and n["/cmd_vel"] >= STEPS, n
    assert n["/tf"] == n["/odom"] + n["/pose"], n
    print("rosbags:", dict(n))


def test_schemas_in_the_file_decode_every_message():
    """The ros2msg text each schema carries, and nothing built in, decodes the messages."""
    store = get_typestore(Stores.EMPTY)
    with Reader(MCAP) as reader:
        for c in reader.connections:
            store.register(get_types_from_msg(c.msgdef.data, c.msgtype))
    msgs = rosbags_messages(store)
    assert len(msgs) > 0
    scan = next(m for t, _, m in msgs if t == "/scan")
    assert len(scan.ranges) == 360 and scan.header.frame_id == "laser", scan.header


def test_mcap_reader_checks_crcs_indexes_and_decodes():
    # The run again in chunks of 64 KiB, for the indexes of several chunks.
    chunked = os.path.join(TMP, "chunked.mcap")
    r = subprocess.run([os.path.join(BUILD, "activeslam_export"), "--quiet", "--chunk-kib", "64", "--log",
                        os.path.join(RUN, "run.lcmlog"), "--out", chunked], capture_output=True, text=True)
    assert r.returncode == 0, (r.stdout, r.stderr)
    check_with_mcap_reader(MCAP, 1)
    check_with_mcap_reader(chunked, 4)
    with Reader(chunked) as reader:  # rosbags through the chunk indexes
        assert sum(1 for _ in reader.messages()) == reader.message_count


def check_with_mcap_reader(path, min_chunks):
    with open(path, "rb") as f:
        seeking = SeekingReader(f, validate_crcs=True, decoder_factories=[DecoderFactory()])
        summary = seeking.get_summary()
        assert summary is not None and summary.statistics is not None
        assert len(summary.chunk_indexes) >= min_chunks, (path, len(summary.chunk_indexes))
        by_index = Counter(ch.topic for _, ch, _, m in seeking.iter_decoded_messages())
        expected = {summary.channels[c].topic: k
                    for c, k in summary.statistics.channel_message_counts.items()}
        assert dict(by_index) == expected, (by_index, expected)
    with open(path, "rb") as f:  # front to back, checking the data section's CRC too
        linear = NonSeekingReader(f, validate_crcs=True, decoder_factories=[DecoderFactory()])
        n = sum(1 for _ in linear.iter_decoded_messages())
    assert n == summary.statistics.message_count, (n, summary.statistics.message_count)
    print("mcap:", n, "messages in", len(summary.chunk_indexes), "chunks")


def test_values_are_the_runs():
    msgs = rosbags_messages(get_typestore(Stores.ROS2_HUMBLE))
    gt = [list(map(float, line.split())) for line in open(os.path.join(RUN, "trajectory_gt.tum"))]
    truth = [m for t, _, m in msgs if t == "/ground_truth"]
    for row, m in zip(gt, truth):
        p = m.pose.pose.position
        assert abs(stamp_s(m.header) - row[0]) < 1e-6, (stamp_s(m.header), row[0])
        assert abs(p.x - row[1]) < 2e-6 and abs(p.y - row[2]) < 2e-6, (p, row)
    # map -> odom (with each /pose) composed with odom -> base_link (with each /odom) is
    # the pose estimate; base_link -> laser is the mount (the shipped worlds': identity).
    tf = {}
    for t, _, m in msgs:
        if t == "/tf":
            for x in m.transforms:
                tf[(x.header.frame_id, x.child_frame_id, stamp_s(x.header))] = (
                    x.transform.translation.x, x.transform.translation.y, yaw(x.transform.rotation))
    poses = [m for t, _, m in msgs if t == "/pose"]
    for m in poses:
        s = stamp_s(m.header)
        X_MR = compose(tf[("map", "odom", s)], tf[("odom", "base_link", s)])
        p = m.pose.pose
        assert abs(X_MR[0] - p.position.x) < 1e-9 and abs(X_MR[1] - p.position.y) < 1e-9, (X_MR, p)
        assert abs(math.remainder(X_MR[2] - yaw(p.orientation), 2 * math.pi)) < 1e-9
        assert tf[("base_link", "laser", s)] == (0.0, 0.0, 0.0)
    grid = [m for t, _, m in msgs if t == "/map"][-1]
    assert len(grid.data) == grid.info.width * grid.info.height > 0
    assert set(int(v) for v in grid.data) <= set(range(-1, 101))
    print("checked", len(poses), "poses against /tf and", len(truth), "ground-truth poses")


def test_rosbag2_folder_opens_by_its_metadata():
    """activeslam_export to a folder: metadata.yaml beside the MCAP file, as ros2 bag plays."""
    folder = os.path.join(TMP, "run_bag")
    r = subprocess.run([os.path.join(BUILD, "activeslam_export"), "--quiet", "--log",
                        os.path.join(RUN, "run.lcmlog"), "--out", folder], capture_output=True, text=True)
    assert r.returncode == 0, (r.stdout, r.stderr)
    assert sorted(os.listdir(folder)) == ["metadata.yaml", "run_bag_0.mcap"], os.listdir(folder)
    with Reader(MCAP) as single:
        want = {c.topic: c.msgcount for c in single.connections}
    with Reader(folder) as reader:  # rosbags' DirectoryReader: topics and counts from the YAML
        got = {c.topic: c.msgcount for c in reader.connections}
        qos = {c.topic: c.ext.offered_qos_profiles[0].durability.name for c in reader.connections}
        n = sum(1 for _ in reader.messages())
    assert got == want, (got, want)
    assert n == sum(want.values())
    assert qos["/map"] == "TRANSIENT_LOCAL" and qos["/scan"] == "VOLATILE", qos


def test_camera_frames_are_images():
    out = os.path.join(TMP, "cam")
    r = subprocess.run([os.path.join(BUILD, "activeslam_run"), "--world", "four_static", "--sensor", "camera",
                        "--seed", "3", "--max-steps", "5", "--quiet", "--mcap", "--out", out],
                       capture_output=True, text=True)
    assert r.returncode == 0, (r.stdout, r.stderr)
    store = get_typestore(Stores.ROS2_HUMBLE)
    images, scans = [], 0
    with Reader(os.path.join(out, "run.mcap")) as reader:
        for conn, _, raw in reader.messages():
            if conn.topic == "/camera/image_raw":
                images.append(store.deserialize_cdr(raw, conn.msgtype))
            scans += conn.topic == "/scan"
    assert len(images) == scans >= 5, (len(images), scans)
    im = images[0]
    assert im.encoding == "rgb8" and im.step == 3 * im.width, (im.encoding, im.step, im.width)
    assert len(im.data) == im.step * im.height > 0 and im.data.max() > im.data.min()
    with open(os.path.join(out, "run.mcap"), "rb") as f:
        decoded = [m for _, ch, _, m in SeekingReader(f, decoder_factories=[DecoderFactory()])
                   .iter_decoded_messages(topics=["/camera/image_raw"])]
    assert bytes(decoded[0].data) == bytes(im.data)
    print("camera:", len(images), "frames of", im.width, "x", im.height)


if __name__ == "__main__":
    run_tests(globals())
