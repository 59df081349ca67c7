"""The ROS 2 export read back with rosbags: the bag's message deserialised by its ROS 2 type
store, and the YAML rebuilt into that store's JointTrajectory classes (unknown or missing fields
fail there), against the samples written."""
import os
import stat

import numpy as np
import yaml
from rosbags.rosbag2 import Reader
from rosbags.typesys import Stores, get_typestore

from weld_robot.reports.ros2 import MSGTYPE, TOPIC, write_ros2

NAMES = ("shoulder_pan", "shoulder_lift", "elbow")


def samples():
    t = np.arange(0, 7) * 0.25 + 0.999999999                  # crosses whole seconds, one rounds up
    q = np.sin(np.outer(t, [1.0, 2.0, 3.0]))
    return t, q, np.cos(np.outer(t, [1.0, 2.0, 3.0])), -q


def as_message(ts, fields: dict):
    T = ts.types
    point = lambda p: T["trajectory_msgs/msg/JointTrajectoryPoint"](
        **{k: np.asarray(p[k], np.float64) for k in ("positions", "velocities", "accelerations", "effort")},
        time_from_start=T["builtin_interfaces/msg/Duration"](**p["time_from_start"]))
    h = fields["header"]
    return T[MSGTYPE](header=T["std_msgs/msg/Header"](stamp=T["builtin_interfaces/msg/Time"](**h["stamp"]),
                                                     frame_id=h["frame_id"]),
                      joint_names=fields["joint_names"], points=[point(p) for p in fields["points"]])


def check(msg, t, q, qd, qdd):
    assert list(msg.joint_names) == list(NAMES) and len(msg.points) == len(t)
    for k, p in enumerate(msg.points):
        np.testing.assert_array_equal(p.positions, q[k])
        np.testing.assert_array_equal(p.velocities, qd[k])
        np.testing.assert_array_equal(p.accelerations, qdd[k])
        assert 0 <= p.time_from_start.nanosec < 1_000_000_000
        assert abs(p.time_from_start.sec + p.time_from_start.nanosec * 1e-9 - t[k]) <= 1e-9


def test_the_bag_and_the_yaml_read_back_as_joint_trajectories(tmp_path):
    t, q, qd, qdd = samples()
    write_ros2(tmp_path, NAMES, t, q, qd, qdd)
    ts = get_typestore(Stores.ROS2_HUMBLE)
    with Reader(tmp_path / "trajectory_bag") as reader:
        (conn,) = [c for c in reader.connections if c.topic == TOPIC]
        assert conn.msgtype == MSGTYPE
        (raw,) = [raw for _, _, raw in reader.messages(connections=[conn])]
        check(ts.deserialize_cdr(raw, MSGTYPE), t, q, qd, qdd)
    assert any(p.suffix == ".mcap" for p in (tmp_path / "trajectory_bag").iterdir())
    msg = as_message(ts, yaml.safe_load((tmp_path / "trajectory.yaml").read_text()))
    check(msg, t, q, qd, qdd)
    ts.serialize_cdr(msg, MSGTYPE)                           # the rebuilt message is a valid one


def test_written_with_the_umask(tmp_path):
    old = os.umask(0o022)
    try:
        write_ros2(tmp_path, NAMES, *samples())
    finally:
        os.umask(old)
    for p in [tmp_path / "trajectory.yaml", *(tmp_path / "trajectory_bag").rglob("*")]:
        want = 0o755 if p.is_dir() else 0o644
        assert stat.S_IMODE(p.stat().st_mode) == want, p
