"""The arm-and-box scene of the dynamic pushing tasks (paper section 4.1), as the YAML declares it.

Frames: the scene frame is the robot's base frame (z up, the base at `arm.base_xyz_m`, turned
`arm.base_yaw_rad` about z); the table top is the plane z = `table_height_m`. The box is a cube
resting on the table, its centre at (x, y, table_height_m + side / 2); in the rotation task it
turns about the vertical axis through its centre. Lengths in m, angles in rad, masses in kg.
"""
from __future__ import annotations

from typing import Literal

from pydantic import Field, model_validator

from common.schema import Strict


class Tip(Strict):
    """The pusher tip: a sphere of `radius_m` centred `offset_m` from tool0 along tool0's z."""

    offset_m: float = Field(0.05, ge=0)
    radius_m: float = Field(0.01, gt=0)


class Box(Strict):
    """The cube and its friction coefficients (robot-box and box-ground)."""

    side_m: float = Field(0.1, gt=0)
    mass_kg: float = Field(0.6, gt=0)
    start_xy_m: tuple[float, float] = (0.5, 0.0)
    mu_robot: float = Field(0.6, ge=0)
    mu_ground: float = Field(0.2, ge=0)


class ArmStart(Strict):
    """The arm at rest with the tip centre at `tip_xyz_m` (scene frame) and tool0's z axis as
    close as it gets to `tool_axis`; the configuration is the inverse kinematics solution
    nearest `seed_q_rad` (joint order of formulations.arm.ur3e.JOINTS)."""

    tip_xyz_m: tuple[float, float, float]
    tool_axis: tuple[float, float, float] = (1.0, 0.0, 0.0)
    seed_q_rad: tuple[float, float, float, float, float, float]


class LinkClearance(Strict):
    """A link frame's origin stays at least `clearance_m` (its collision radius) above the
    table top."""

    frame: str
    clearance_m: float = Field(ge=0)


class Arm(Strict):
    """Where the base stands, where the arm starts, and how far its links keep from the table
    (the tip's centre stays at least its radius above it)."""

    base_xyz_m: tuple[float, float, float] = (0.0, 0.0, 0.0)
    base_yaw_rad: float = 0.0
    start: ArmStart
    link_clearance: tuple[LinkClearance, ...] = (
        LinkClearance(frame="forearm_link", clearance_m=0.04),
        LinkClearance(frame="wrist_1_link", clearance_m=0.032),
        LinkClearance(frame="wrist_2_link", clearance_m=0.032),
        LinkClearance(frame="wrist_3_link", clearance_m=0.032))


class ContactPair(Strict):
    """A contact candidate between the tip and a vertical face of the box.

    `extent: point`: a fixed point of the face, its centre moved `lateral_m` along the face's
    horizontal tangent and `vertical_m` up. `extent: face`: the face's flat part, its square
    shrunk by `edge_margin_m` on every side; the contact point is that square's point nearest
    the tip's centre (clamped smoothly, rounded over `edge_smoothing_m`), so the tip may push
    anywhere on it. The margin keeps contacts off the box's edges, where a sphere's contact
    normal is not the face's: with it above the tip's radius times sqrt(2), no tip touches
    two faces' squares at once, and one touching a square touches the face's flat part."""

    face: Literal["-x", "+x", "-y", "+y"]
    extent: Literal["point", "face"] = "point"
    lateral_m: float = 0.0
    vertical_m: float = 0.0
    edge_margin_m: float = Field(0.015, ge=0)
    edge_smoothing_m: float = Field(1e-3, gt=0)

    @model_validator(mode="after")
    def _offsets_with_points(self):
        if self.extent == "face" and (self.lateral_m or self.vertical_m):
            raise ValueError("lateral_m and vertical_m place a point; a pair with extent: face "
                             "covers the whole face (leave them 0)")
        return self


class SupportFriction(Strict):
    """Box-ground friction as a smooth Coulomb force -mu m g v / sqrt(|v|^2 + eps^2) (N),
    the support's normal force taken as the box's weight."""

    kind: Literal["smooth_coulomb"] = "smooth_coulomb"
    eps_mps: float = Field(0.01, gt=0)


class ArmScene(Strict):
    """Everything the dynamic pushing NLP and its checks read about the world."""

    motion: Literal["translation", "rotation"] = Field(
        description="the box's degrees of freedom: x, y on the table, or the angle about z")
    table_height_m: float = 0.0
    tip: Tip = Tip()
    box: Box = Box()
    arm: Arm
    pairs: tuple[ContactPair, ...] = Field(min_length=1)
    support_friction: SupportFriction = SupportFriction()
    gravity_mps2: float = 9.81

    @model_validator(mode="after")
    def _pairs_on_faces(self):
        half = 0.5 * self.box.side_m
        for i, pair in enumerate(self.pairs):
            if pair.extent == "face" and pair.edge_margin_m >= half:
                raise ValueError(f"pairs[{i}].edge_margin_m = {pair.edge_margin_m} m leaves no "
                                 f"face (< box.side_m / 2 = {half} m)")
            for key in ("lateral_m", "vertical_m"):
                if abs(getattr(pair, key)) > half:
                    raise ValueError(f"pairs[{i}].{key} = {getattr(pair, key)} m lies off the "
                                     f"face (|.| <= box.side_m / 2 = {half} m)")
        return self
