"""activeslam_rawlog --bag on bags that rosbags and mcap wrote (ctest python.ros_import): a
synthetic Turtlebot-like drive through a room (lidar at 5 Hz, odometry at 50 Hz on another
clock phase, base_footprint -> base_link -> laser on /tf_static) written as a ROS 1 bag
(uncompressed, lz4 and bz2 chunks), a rosbag2 folder (MCAP and sqlite3) and MCAP files of zstd
and lz4 chunks by the mcap writer. Every form gives the same trajectory, close to the truth;
bad bags (a missing topic, a wrong type, a truncated file) are errors naming the topic or
the file (exit 2)."""
import json
import math
import os
import random
import shutil
import subprocess
import sys
import tempfile

from mcap.writer import CompressionType
from mcap.writer import Writer as McapWriter
from rosbags.rosbag1 import Writer as Writer1
from rosbags.rosbag2 import StoragePlugin
from rosbags.rosbag2 import Writer as Writer2
from rosbags.typesys import Stores, get_types_from_msg, get_typestore

TOOLS = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, TOOLS)
from testing import run_tests  # noqa: E402

BUILD = os.environ.get("ACTIVESLAM_BUILD_DIR", os.path.join(TOOLS, "..", "build"))
TMP = tempfile.mkdtemp(prefix="activeslam_ros_import_")
ROS1 = get_typestore(Stores.ROS1_NOETIC)
# Noetic's store leaves tf2_msgs out; its one message, as tf2_msgs/msg/TFMessage.msg has it.
ROS1.register(get_types_from_msg("geometry_msgs/TransformStamped[] transforms", "tf2_msgs/msg/TFMessage"))
ROS2 = get_typestore(Stores.ROS2_HUMBLE)

# The room: walls of a 7 x 5 m box and a 0.6 m crate, as segments.
ROOM = [(-2.0, -2.5), (5.0, -2.5), (5.0, 2.5), (-2.0, 2.5)]
CRATE = [(2.0, 0.8), (2.6, 0.8), (2.6, 1.4), (2.0, 1.4)]
SEGMENTS = [(p[i], p[(i + 1) % 4]) for p in (ROOM, CRATE) for i in range(4)]
BEAMS = 360
RANGE_MAX = 6.0
SCAN_HZ, ODOM_HZ = 5.0, 50.0
DURATION_S = 8.0
LASER_IN_BASE = 0.08  # m ahead of base_link, which sits on base_footprint
T0_NS = 1_700_000_000 * 10**9  # a wall-clock epoch, as a robot's bag has


def truth(t: float, w: float = 0.12):
    """A slow forward arc, as the Turtlebot drives: 0.25 m/s, 0.12 rad/s."""
    v = 0.25
    return (v / w * math.sin(w * t), v / w * (1 - math.cos(w * t)), w * t)


ODOM_W = 0.14  # the wheel odometry's yaw rate: a gyro bias of 0.02 rad/s, 16 cm off in 8 s


def cast(x, y, a):
    best = math.inf
    dx, dy = math.cos(a), math.sin(a)
    for (x1, y1), (x2, y2) in SEGMENTS:
        ex, ey = x2 - x1, y2 - y1
        den = dx * ey - dy * ex
        if abs(den) < 1e-12:
            continue
        s = ((x1 - x) * ey - (y1 - y) * ex) / den
        u = ((x1 - x) * dy - (y1 - y) * dx) / den
        if s > 0 and 0 <= u <= 1:
            best = min(best, s)
    return best


def stamp(store, t_ns):
    return store.types["builtin_interfaces/msg/Time"](sec=t_ns // 10**9, nanosec=t_ns % 10**9)


def header(store, t_ns, frame):
    H = store.types["std_msgs/msg/Header"]
    if store is ROS1:
        return H(seq=0, stamp=stamp(store, t_ns), frame_id=frame)
    return H(stamp=stamp(store, t_ns), frame_id=frame)


def quat(store, yaw):
    return store.types["geometry_msgs/msg/Quaternion"](x=0.0, y=0.0, z=math.sin(yaw / 2), w=math.cos(yaw / 2))


def vec(store, x=0.0, y=0.0, z=0.0):
    return store.types["geometry_msgs/msg/Vector3"](x=x, y=y, z=z)


def stream(store, scan_topic="/scan", scan_type="sensor_msgs/msg/LaserScan", with_odom=True):
    """(topic, msgtype, log time ns, message) of the drive, in time order."""
    import numpy as np
    T = store.types
    rng = random.Random(7)
    out = []
    tf = T["tf2_msgs/msg/TFMessage"](transforms=[
        T["geometry_msgs/msg/TransformStamped"](
            header=header(store, T0_NS, "base_footprint"), child_frame_id="base_link",
            transform=T["geometry_msgs/msg/Transform"](translation=vec(store, z=0.0102), rotation=quat(store, 0.0))),
        T["geometry_msgs/msg/TransformStamped"](
            header=header(store, T0_NS, "base_link"), child_frame_id="laser",
            transform=T["geometry_msgs/msg/Transform"](translation=vec(store, LASER_IN_BASE, 0.0, 0.3),
                                                       rotation=quat(store, 0.0)))])
    out.append(("/tf_static", "tf2_msgs/msg/TFMessage", T0_NS, tf))
    cov = np.zeros(36, dtype=np.float64)
    for k in range(int(DURATION_S * ODOM_HZ) + 1 if with_odom else 0):
        t = k / ODOM_HZ
        x, y, yaw = truth(t, ODOM_W)
        t_ns = T0_NS + round(t * 1e9)
        pose = T["geometry_msgs/msg/PoseWithCovariance"](
            pose=T["geometry_msgs/msg/Pose"](position=T["geometry_msgs/msg/Point"](x=x, y=y, z=0.0),
                                              orientation=quat(store, yaw)), covariance=cov)
        twist = T["geometry_msgs/msg/TwistWithCovariance"](
            twist=T["geometry_msgs/msg/Twist"](linear=vec(store, 0.25), angular=vec(store, z=ODOM_W)), covariance=cov)
        out.append(("/odom", "nav_msgs/msg/Odometry", t_ns, T["nav_msgs/msg/Odometry"](
            header=header(store, t_ns, "odom"), child_frame_id="base_footprint", pose=pose, twist=twist)))
    for k in range(int(DURATION_S * SCAN_HZ)):
        t = 0.013 + k / SCAN_HZ  # between odometry readings
        x, y, yaw = truth(t)
        lx, ly = x + LASER_IN_BASE * math.cos(yaw), y + LASER_IN_BASE * math.sin(yaw)
        ranges = []
        for i in range(BEAMS):
            r = cast(lx, ly, yaw - math.pi + i * 2 * math.pi / BEAMS) + rng.gauss(0.0, 0.01)
            ranges.append(r if r <= RANGE_MAX else math.inf)
        t_ns = T0_NS + round(t * 1e9)
        if scan_type == "sensor_msgs/msg/LaserScan":
            msg = T[scan_type](header=header(store, t_ns, "laser"), angle_min=-math.pi,
                               angle_max=math.pi - 2 * math.pi / BEAMS, angle_increment=2 * math.pi / BEAMS,
                               time_increment=0.0, scan_time=1 / SCAN_HZ, range_min=0.15, range_max=RANGE_MAX,
                               ranges=np.array(ranges, dtype=np.float32), intensities=np.zeros(0, dtype=np.float32))
        else:  # a topic of another type under the scan's name
            msg = T[scan_type](x=1.0, y=2.0, z=3.0)
        out.append((scan_topic, scan_type, t_ns, msg))
    # Ground truth, as a simulator's plugin publishes it.
    for k in range(int(DURATION_S * SCAN_HZ)):
        t = 0.013 + k / SCAN_HZ
        x, y, yaw = truth(t)
        t_ns = T0_NS + round(t * 1e9)
        pose = T["geometry_msgs/msg/PoseWithCovariance"](
            pose=T["geometry_msgs/msg/Pose"](position=T["geometry_msgs/msg/Point"](x=x, y=y, z=0.0),
                                              orientation=quat(store, yaw)), covariance=cov)
        twist = T["geometry_msgs/msg/TwistWithCovariance"](
            twist=T["geometry_msgs/msg/Twist"](linear=vec(store), angular=vec(store)), covariance=cov)
        out.append(("/ground_truth", "nav_msgs/msg/Odometry", t_ns, T["nav_msgs/msg/Odometry"](
            header=header(store, t_ns, "map"), child_frame_id="base_footprint", pose=pose, twist=twist)))
    out.sort(key=lambda m: m[2])
    return out


def write_ros1(path, compression=None, **kw):
    w = Writer1(path)
    if compression:
        w.set_compression(compression)
    with w:
        conns = {}
        for topic, msgtype, t_ns, msg in stream(ROS1, **kw):
            if topic not in conns:
                conns[topic] = w.add_connection(topic, msgtype, typestore=ROS1)
            w.write(conns[topic], t_ns, ROS1.serialize_ros1(msg, msgtype))
    return path


def write_ros2(path, plugin, **kw):
    with Writer2(path, version=9, storage_plugin=plugin) as w:
        conns = {}
        for topic, msgtype, t_ns, msg in stream(ROS2, **kw):
            if topic not in conns:
                conns[topic] = w.add_connection(topic, msgtype, typestore=ROS2)
            w.write(conns[topic], t_ns, ROS2.serialize_cdr(msg, msgtype))
    return path


def write_mcap(path, compression=CompressionType.ZSTD):
    with open(path, "wb") as f:
        w = McapWriter(f, compression=compression, chunk_size=64 * 1024)
        w.start(profile="ros2", library="test_ros_import")
        schemas, channels = {}, {}
        for topic, msgtype, t_ns, msg in stream(ROS2):
            if msgtype not in schemas:
                text, _ = ROS2.generate_msgdef(msgtype)
                schemas[msgtype] = w.register_schema(msgtype, "ros2msg", text.encode())
            if topic not in channels:
                channels[topic] = w.register_channel(topic, "cdr", schemas[msgtype])
            w.add_message(channels[topic], t_ns, bytes(ROS2.serialize_cdr(msg, msgtype)), t_ns)
        w.finish()
    return path


def rawlog(bag, *extra):
    out = os.path.join(TMP, "out_" + os.path.basename(bag).replace(".", "_"))
    r = subprocess.run([os.path.join(BUILD, "activeslam_rawlog"), "--bag", bag, "--out", out, *extra],
                       capture_output=True, text=True)
    return r, out


def slam_of(bag):
    r, out = rawlog(bag)
    assert r.returncode == 0, (bag, r.stdout, r.stderr)
    m = json.load(open(os.path.join(out, "metrics.json")))
    return m, open(os.path.join(out, "trajectory_slam.tum")).read()


SCANS = int(DURATION_S * SCAN_HZ)
BAGS = {}


def drive_bag():
    """The uncompressed ROS 1 bag, written once."""
    path = os.path.join(TMP, "drive.bag")
    return path if os.path.exists(path) else write_ros1(path)


def zstd_mcap():
    path = os.path.join(TMP, "zstd.mcap")
    return path if os.path.exists(path) else write_mcap(path)


def test_ros1_bag_runs_slam_near_the_truth():
    m, traj = slam_of(drive_bag())
    assert m["scans"] == SCANS and m["scans_without_odometry"] == 0, m
    assert m["lidar_mount"]["from"] == "tf" and abs(m["lidar_mount"]["x_m"] - LASER_IN_BASE) < 1e-12, m["lidar_mount"]
    assert m["ground_truth"].endswith(":/ground_truth"), m
    # The scans correct the drifting odometry: only with the right beams, mount and pairing.
    assert m["ate_rmse_m"] < 0.05 and m["ate_rmse_m"] < 0.5 * m["odom_ate_rmse_m"], m
    first = traj.split("\n")[0].split()
    assert abs(float(first[0]) - (T0_NS * 1e-9 + 0.013)) < 1e-6, first  # bag time stamps
    BAGS["rosbag1"] = traj
    print("rosbag1: %d scans, ATE %.4f m (odometry %.4f m)" % (m["scans"], m["ate_rmse_m"], m["odom_ate_rmse_m"]))


def test_every_container_gives_the_same_trajectory():
    if "rosbag1" not in BAGS:
        test_ros1_bag_runs_slam_near_the_truth()
    forms = {
        "rosbag1 lz4": write_ros1(os.path.join(TMP, "lz4.bag"), Writer1.CompressionFormat.LZ4),
        "rosbag1 bz2": write_ros1(os.path.join(TMP, "bz2.bag"), Writer1.CompressionFormat.BZ2),
        "rosbag2 mcap": write_ros2(os.path.join(TMP, "r2_mcap"), StoragePlugin.MCAP),
        "rosbag2 sqlite3": write_ros2(os.path.join(TMP, "r2_sqlite"), StoragePlugin.SQLITE3),
        "mcap zstd": zstd_mcap(),
        "mcap lz4": write_mcap(os.path.join(TMP, "lz4.mcap"), CompressionType.LZ4),
    }
    for name, path in forms.items():
        m, traj = slam_of(path)
        assert m["scans"] == SCANS, (name, m["scans"])
        assert traj == BAGS["rosbag1"], name + ": another trajectory than the ROS 1 bag's"
        print(name + ": the same", SCANS, "poses")


def expect_error(bag, *needles, extra=()):
    r, _ = rawlog(bag, *extra)
    assert r.returncode == 2, (bag, r.returncode, r.stdout, r.stderr)
    for n in needles:
        assert n in r.stderr, (n, r.stderr)
    print("refused:", r.stderr.strip().splitlines()[-1][:160])


def test_bad_bags_name_the_topic_or_the_file():
    good = drive_bag()
    expect_error(good, "no topic '/base_scan'", "/scan [sensor_msgs/LaserScan]", extra=("--scan-topic", "/base_scan"))
    expect_error(good, "topic '/scan' is of type 'sensor_msgs/LaserScan', not nav_msgs/Odometry",
                 extra=("--odom-topic", "/scan"))
    expect_error(write_ros1(os.path.join(TMP, "no_odom.bag"), with_odom=False), "no topic '/odom'")
    expect_error(write_ros2(os.path.join(TMP, "wrong_type"), StoragePlugin.MCAP, scan_type="geometry_msgs/msg/Vector3"),
                 "topic '/scan' is of type 'geometry_msgs/msg/Vector3'")
    data = open(good, "rb").read()
    for keep in (len(data) // 2, 100):
        cut = os.path.join(TMP, "cut%d.bag" % keep)
        open(cut, "wb").write(data[:keep])
        expect_error(cut, cut, "truncated")
    mc = open(zstd_mcap(), "rb").read()
    cut = os.path.join(TMP, "cut.mcap")
    open(cut, "wb").write(mc[: len(mc) * 2 // 3])
    expect_error(cut, cut, "truncated")
    junk = os.path.join(TMP, "junk.bag")
    open(junk, "wb").write(b"#ROSBAG V1.2\n" + b"\0" * 64)
    expect_error(junk, junk, "format other than 2.0")
    expect_error(os.path.join(TMP, "missing.bag"), "missing.bag")


if __name__ == "__main__":
    try:
        run_tests(globals())
    finally:
        shutil.rmtree(TMP, ignore_errors=True)
