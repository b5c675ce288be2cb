"""The rig protocol's message types, declared as ROS 2 declares them on DDS, so a ROS 2 system
(an arm driver, an AprilTag node) exchanges them with the stage unchanged.

Types and their DDS names (ROS 2's `<package>::msg::dds_::<Type>_` mangling):
geometry_msgs/PoseStamped (the block's and the pusher's poses), geometry_msgs/TwistStamped (the
pusher command), and the project's stc_cip_msgs/Status (a side's heartbeat, state, stop reason
and clock). Units: m, rad, m/s (SI, as ROS REP 103); frames: `world`, the table's frame, z up.
Stamps are the sending side's clock (see hardware.clock) as builtin_interfaces/Time. (No
`from __future__ import annotations` here: cyclonedds reads the field annotations as types.)
"""
import math
from dataclasses import dataclass

import cyclonedds.idl.types as t
import numpy as np
from cyclonedds.idl import IdlStruct

WORLD = "world"


@dataclass
class Time(IdlStruct, typename="builtin_interfaces::msg::dds_::Time_"):
    sec: t.int32
    nanosec: t.uint32


@dataclass
class Header(IdlStruct, typename="std_msgs::msg::dds_::Header_"):
    stamp: Time
    frame_id: str


@dataclass
class Point(IdlStruct, typename="geometry_msgs::msg::dds_::Point_"):
    x: float
    y: float
    z: float


@dataclass
class Quaternion(IdlStruct, typename="geometry_msgs::msg::dds_::Quaternion_"):
    x: float
    y: float
    z: float
    w: float


@dataclass
class Pose(IdlStruct, typename="geometry_msgs::msg::dds_::Pose_"):
    position: Point
    orientation: Quaternion


@dataclass
class PoseStamped(IdlStruct, typename="geometry_msgs::msg::dds_::PoseStamped_"):
    header: Header
    pose: Pose


@dataclass
class Vector3(IdlStruct, typename="geometry_msgs::msg::dds_::Vector3_"):
    x: float
    y: float
    z: float


@dataclass
class Twist(IdlStruct, typename="geometry_msgs::msg::dds_::Twist_"):
    linear: Vector3
    angular: Vector3


@dataclass
class TwistStamped(IdlStruct, typename="geometry_msgs::msg::dds_::TwistStamped_"):
    header: Header
    twist: Twist


@dataclass
class Status(IdlStruct, typename="stc_cip_msgs::msg::dds_::Status_"):
    """A side's status, at a few Hz: `heartbeat` counts up by one a message; `state` is one of
    the side's states ('idle', 'active', 'stopped', ...); `stop_reason` is empty unless stopped;
    `time_scale` is the sender's clock rate against the host's (1 on a real rig)."""

    header: Header
    heartbeat: t.uint32
    state: str
    stop_reason: str
    time_scale: float


def stamp(seconds: float) -> Time:
    sec = math.floor(seconds)
    return Time(sec, min(int(round((seconds - sec) * 1e9)), 999_999_999))


def seconds(time: Time) -> float:
    return time.sec + 1e-9 * time.nanosec


def planar_pose(time_s: float, x: float, y: float, theta: float, z: float = 0.0) -> PoseStamped:
    """A pose in the world frame at (x, y, z) m turned by theta rad about z."""
    return PoseStamped(Header(stamp(time_s), WORLD), Pose(
        Point(float(x), float(y), float(z)),
        Quaternion(0.0, 0.0, math.sin(0.5 * theta), math.cos(0.5 * theta))))


def planar(msg: PoseStamped) -> tuple[float, np.ndarray]:
    """(stamp s, [x m, y m, theta rad]) of a pose: theta is its rotation about the world z
    (yaw of the quaternion, in (-pi, pi])."""
    q = msg.pose.orientation
    yaw = math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))
    p = msg.pose.position
    return seconds(msg.header.stamp), np.array([p.x, p.y, yaw])


TOKEN_MARK = "#"  # a command's frame id is `world#<token>`: the stage that armed the rig


def velocity_command(time_s: float, vx: float, vy: float, token: str = "") -> TwistStamped:
    """The pusher's velocity (m/s) in the world frame, in the table's plane; `token` (the
    arming stage's) travels in the frame id, `world#<token>`, which a rig checks."""
    frame = f"{WORLD}{TOKEN_MARK}{token}" if token else WORLD
    return TwistStamped(Header(stamp(time_s), frame), Twist(
        Vector3(float(vx), float(vy), 0.0), Vector3(0.0, 0.0, 0.0)))


def command_token(msg: TwistStamped) -> str:
    """The token a command carries ('' if none)."""
    return msg.header.frame_id.partition(TOKEN_MARK)[2]


def without_token(msg: TwistStamped) -> TwistStamped:
    """The command as logged: its frame id plain `world`, so a replay of the log (ros2 bag
    play) carries no token and moves no rig."""
    return TwistStamped(Header(msg.header.stamp, msg.header.frame_id.partition(TOKEN_MARK)[0]),
                        msg.twist)


def velocity(msg: TwistStamped) -> tuple[float, np.ndarray]:
    """(stamp s, [vx, vy] m/s) of a command."""
    v = msg.twist.linear
    return seconds(msg.header.stamp), np.array([v.x, v.y])


def status(time_s: float, heartbeat: int, state: str, stop_reason: str = "",
           time_scale: float = 1.0) -> Status:
    return Status(Header(stamp(time_s), WORLD), heartbeat & 0xFFFFFFFF, state, stop_reason,
                  float(time_scale))
