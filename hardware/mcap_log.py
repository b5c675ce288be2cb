"""Every message of a trial in an MCAP file, the ROS 2 bag format: schemas as ros2msg text,
messages as the CDR bytes DDS carried (cyclonedds serialises ROS 2's XCDR1), so `ros2 bag
info`, Foxglove and the `mcap` readers open it. Log time is when the stage received or sent
the message (rig clock, ns); publish time is the message's stamp. A JSON channel
`/<namespace>/stage_step` holds each control step's times and outcome (hardware.replay runs
the stage again on them).
"""
from __future__ import annotations

import json
from pathlib import Path
from typing import Iterator

import numpy as np

from mcap.exceptions import EndOfFile, McapError
from mcap.records import Channel, Message
from mcap.stream_reader import StreamReader
from mcap.writer import Writer

from hardware.bus import TOPICS
from hardware.messages import PoseStamped, Status, TwistStamped, planar, seconds

_TIME = "int32 sec\nuint32 nanosec\n"
_HEADER = "builtin_interfaces/Time stamp\nstring frame_id\n"
_SEP = "=" * 80 + "\nMSG: "
_DEPS = {
    "PoseStamped": ["std_msgs/Header header\ngeometry_msgs/Pose pose\n",
                    ("std_msgs/Header", _HEADER), ("builtin_interfaces/Time", _TIME),
                    ("geometry_msgs/Pose", "geometry_msgs/Point position\n"
                                           "geometry_msgs/Quaternion orientation\n"),
                    ("geometry_msgs/Point", "float64 x\nfloat64 y\nfloat64 z\n"),
                    ("geometry_msgs/Quaternion", "float64 x\nfloat64 y\nfloat64 z\nfloat64 w\n")],
    "TwistStamped": ["std_msgs/Header header\ngeometry_msgs/Twist twist\n",
                     ("std_msgs/Header", _HEADER), ("builtin_interfaces/Time", _TIME),
                     ("geometry_msgs/Twist", "geometry_msgs/Vector3 linear\n"
                                             "geometry_msgs/Vector3 angular\n"),
                     ("geometry_msgs/Vector3", "float64 x\nfloat64 y\nfloat64 z\n")],
    "Status": ["std_msgs/Header header\nuint32 heartbeat\nstring state\nstring stop_reason\n"
               "float64 time_scale\n",
               ("std_msgs/Header", _HEADER), ("builtin_interfaces/Time", _TIME)],
}
STEP = "stage_step"
STEP_FIELDS = {"now": {"type": "number"}, "boundary": {"type": "number"},
               "start": {"type": "number"}, "phase": {"type": "string"},
               "status": {"type": "string"}}
SCHEMA_NAMES = {PoseStamped: "geometry_msgs/msg/PoseStamped",
                TwistStamped: "geometry_msgs/msg/TwistStamped", Status: "stc_cip_msgs/msg/Status"}


def ros2msg(cls) -> str:
    """The ros2msg definition of a message type, its dependencies appended as ROS 2 does."""
    top, *deps = _DEPS[cls.__name__]
    return top + "".join(f"{_SEP}{name}\n{text}" for name, text in deps)


class McapLog:
    """An MCAP file of the protocol's topics under `namespace`, written unchunked and flushed
    to the file at every message, so a stage killed mid-trial (kill -9) leaves every message
    it logged on disk; `read` takes such an unfinished file too."""

    def __init__(self, path: Path, namespace: str):
        self._file = open(path, "wb")
        self._writer = Writer(self._file, use_chunking=False)
        self._writer.start(profile="ros2", library="stc-cip")
        schemas = {cls: self._writer.register_schema(name, "ros2msg", ros2msg(cls).encode())
                   for cls, name in SCHEMA_NAMES.items()}
        self._channels = {topic: self._writer.register_channel(
            f"/{namespace}/{topic}", "cdr", schemas[cls]) for topic, cls in TOPICS.items()}
        step_schema = self._writer.register_schema("stage_step", "jsonschema", json.dumps(
            {"type": "object", "properties": STEP_FIELDS}).encode())
        self._channels[STEP] = self._writer.register_channel(f"/{namespace}/{STEP}", "json",
                                                             step_schema)
        self._seq = 0

    def write(self, topic: str, msg, log_time_s: float) -> None:
        self._seq += 1
        self._writer.add_message(self._channels[topic], log_time=int(log_time_s * 1e9),
                                 data=msg.serialize(),
                                 publish_time=int(seconds(msg.header.stamp) * 1e9),
                                 sequence=self._seq)
        self._file.flush()

    def write_step(self, record: dict, log_time_s: float) -> None:
        self._seq += 1
        stamp = int(log_time_s * 1e9)
        self._writer.add_message(self._channels[STEP], log_time=stamp, publish_time=stamp,
                                 data=json.dumps(record).encode(), sequence=self._seq)
        self._file.flush()

    def close(self) -> None:
        self._writer.finish()
        self._file.close()


def read(path: Path) -> Iterator[tuple[str, float, object]]:
    """(topic name without the namespace, log time s, message) of every message, in log order;
    of a file its writer did not finish (killed), every whole message it holds."""
    with open(path, "rb") as f:  # streamed: an unchunked file has no index to seek by
        messages = sorted(_whole_messages(f), key=lambda m: m[2].log_time)
    for _, channel, message in messages:
        topic = channel.topic.rsplit("/", 1)[-1]
        yield topic, message.log_time * 1e-9, json.loads(message.data) if topic == STEP \
            else TOPICS[topic].deserialize(message.data)


def _whole_messages(f) -> list:
    """The (None, channel, message) records of an unfinished MCAP file up to where it ends."""
    channels, out = {}, []
    try:
        for record in StreamReader(f, skip_magic=False, record_size_limit=None).records:
            if isinstance(record, Channel):
                channels[record.id] = record
            elif isinstance(record, Message) and record.channel_id in channels:
                out.append((None, channels[record.channel_id], record))
    except (EndOfFile, McapError):  # the record the kill cut short ends the file
        pass
    return out


def observed(path: Path) -> dict:
    """What a real rig's trial is judged on, from its log: the tracker's block poses (n, 3) at
    their capture stamps t (n,), the pusher's positions (n, 2) interpolated to them, no pushes
    known (world frame, m, rad, s)."""
    block, pusher = [], []
    for topic, _, msg in read(path):
        if topic == "block_pose":
            block.append(planar(msg))
        elif topic == "pusher_pose":
            pusher.append(planar(msg))
    t = np.array([b[0] for b in block])
    poses = np.array([b[1] for b in block]).reshape(-1, 3)
    poses[:, 2] = np.unwrap(poses[:, 2])
    pt = np.array([p[0] for p in pusher])
    pxy = np.array([p[1][:2] for p in pusher]).reshape(-1, 2)
    at = np.stack([np.interp(t, pt, pxy[:, i]) for i in range(2)], axis=1) if len(pt) else \
        np.full((len(t), 2), np.nan)
    return {"t": t, "block": poses, "pusher": at, "pushes": np.zeros((0, 5))}
