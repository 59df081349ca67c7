"""An exported plan as ROS 2 loads it: a ``trajectory_msgs/msg/JointTrajectory`` (the model's joint
names, and per sample positions, velocities, accelerations and ``time_from_start``), written as
the message's YAML (``trajectory.yaml``, what ``ros2 topic pub`` and a controller's parameter
files take) and as a rosbag2 with one message on ``/joint_trajectory`` (``trajectory_bag/``, MCAP
storage, ``ros2 bag play`` replays it).  Both through ``rosbags`` (its ROS 2 Humble type store
serialises the message), without ROS; the bag is written in a temporary folder beside the target
and renamed into place, the YAML through the atomic writer.
"""
from __future__ import annotations

import shutil
import tempfile
from pathlib import Path

import numpy as np
import yaml
from rosbags.rosbag2 import StoragePlugin, Writer
from rosbags.typesys import Stores, get_typestore

from weld_robot.atomic import file_mode, folder_mode, write_atomic

TOPIC = "/joint_trajectory"
MSGTYPE = "trajectory_msgs/msg/JointTrajectory"
TYPESTORE = Stores.ROS2_HUMBLE


def _normalised(t: float) -> tuple[int, int]:
    sec = int(np.floor(t))
    nanosec = int(round((t - sec) * 1e9))
    return (sec + 1, 0) if nanosec >= 1_000_000_000 else (sec, nanosec)


def joint_trajectory_message(names, t, q, qd, qdd, frame_id: str = ""):
    """The JointTrajectory message (rosbags' ROS 2 type) of samples t (m,) s, q, qd, qdd (m, n)."""
    ts = get_typestore(TYPESTORE)
    T = ts.types
    points = []
    for k in range(len(t)):
        sec, nanosec = _normalised(float(t[k]))
        points.append(T["trajectory_msgs/msg/JointTrajectoryPoint"](
            positions=np.asarray(q[k], np.float64), velocities=np.asarray(qd[k], np.float64),
            accelerations=np.asarray(qdd[k], np.float64), effort=np.zeros(0, np.float64),
            time_from_start=T["builtin_interfaces/msg/Duration"](sec=sec, nanosec=nanosec)))
    header = T["std_msgs/msg/Header"](stamp=T["builtin_interfaces/msg/Time"](sec=0, nanosec=0), frame_id=frame_id)
    return T[MSGTYPE](header=header, joint_names=list(names), points=points)


def message_yaml(names, t, q, qd, qdd) -> str:
    """The message as YAML, in the field names and nesting of ``ros2 topic echo``."""
    points = []
    for k in range(len(t)):
        sec, nanosec = _normalised(float(t[k]))
        points.append({"positions": [float(x) for x in q[k]], "velocities": [float(x) for x in qd[k]],
                       "accelerations": [float(x) for x in qdd[k]], "effort": [],
                       "time_from_start": {"sec": sec, "nanosec": nanosec}})
    msg = {"header": {"stamp": {"sec": 0, "nanosec": 0}, "frame_id": ""}, "joint_names": list(names), "points": points}
    return yaml.safe_dump(msg, sort_keys=False, default_flow_style=None, width=120)


def write_bag(folder: str | Path, message) -> Path:
    """A rosbag2 folder (MCAP storage) holding ``message`` on :data:`TOPIC` at time 0, written
    beside ``folder`` and renamed over it."""
    folder = Path(folder)
    folder.parent.mkdir(parents=True, exist_ok=True)
    ts = get_typestore(TYPESTORE)
    tmp = Path(tempfile.mkdtemp(prefix=f".{folder.name}.", dir=folder.parent))
    bag = tmp / folder.name
    try:
        with Writer(bag, version=8, storage_plugin=StoragePlugin.MCAP) as writer:
            conn = writer.add_connection(TOPIC, MSGTYPE, typestore=ts)
            writer.write(conn, 0, ts.serialize_cdr(message, MSGTYPE))
        for f in bag.rglob("*"):
            f.chmod(folder_mode() if f.is_dir() else file_mode())
        bag.chmod(folder_mode())
        if folder.exists():
            shutil.rmtree(folder)
        bag.rename(folder)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    return folder


def remove_stale(out_dir: str | Path) -> None:
    """Remove trajectory.yaml and trajectory_bag/ left under ``out_dir`` by an earlier export with
    the ROS 2 format (an export without it would otherwise leave them beside its new samples)."""
    out_dir = Path(out_dir)
    (out_dir / "trajectory.yaml").unlink(missing_ok=True)
    if (out_dir / "trajectory_bag").is_dir():
        shutil.rmtree(out_dir / "trajectory_bag")


def write_ros2(out_dir: str | Path, names, t, q, qd, qdd) -> list[Path]:
    """trajectory.yaml and trajectory_bag/ under ``out_dir``."""
    out_dir = Path(out_dir)
    return [write_atomic(out_dir / "trajectory.yaml", message_yaml(names, t, q, qd, qdd)),
            write_bag(out_dir / "trajectory_bag", joint_trajectory_message(names, t, q, qd, qdd))]
