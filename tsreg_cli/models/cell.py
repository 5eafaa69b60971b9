"""The robot cell (`cell.yaml`): where the arms stand, their frames, gripper I/O and speeds.

Every default describes the shared cell of STANDARDS.md: two LR Mate 200iD/7L on the table plane,
bases at y = +/-0.42 m facing +x, table top at z = 0, work area x 0.30-0.80 m, y -0.35..0.35 m.
Every number is range-checked here, where it enters: a value no real cell has (a speed of 1e-9
mm/s, a robot world 1e308 m below its base) is refused at load with the field named.
"""

from typing import Annotated, Literal

import numpy as np
from pydantic import Field, model_validator

from tsreg_cli.kinematics.lrmate import LIMITS_DEG, from_fanuc
from tsreg_cli.models.base import TsregModel

Arm = Literal["left", "right"]

Coordinate = Annotated[float, Field(ge=-5.0, le=5.0, description="metres")]
CellPoint = tuple[Coordinate, Coordinate, Coordinate]
Degrees = Annotated[float, Field(ge=-180.0, le=180.0)]
JointDeg = Annotated[float, Field(ge=-360.0, le=360.0)]
Joints = tuple[JointDeg, JointDeg, JointDeg, JointDeg, JointDeg, JointDeg]
Port = Annotated[int, Field(ge=1, le=4096, description="FANUC I/O index")]

MAX_LINEAR_MM_S = 2000.0
"""Fastest linear move the generated programs may ask for (the LR Mate's controller limit)."""


class GripperIO(TsregModel):
    """Which robot outputs drive the gripper and which inputs confirm it (FANUC RO / DI numbers)."""

    close_ro: int = Field(1, ge=1, le=8, description="RO set ON to close (and OFF to open)")
    open_ro: int = Field(2, ge=1, le=8, description="RO set ON to open (and OFF to close)")
    closed_di: Port = Field(101, description="DI that reads ON when the jaws are closed")
    opened_di: Port = Field(102, description="DI that reads ON when the jaws are open")
    actuation_s: float = Field(0.25, gt=0, le=10, description="time the jaws take, seconds")
    dwell_s: float = Field(0.2, ge=0, le=10, description="extra wait after confirmation, seconds")
    timeout_s: float = Field(3.0, gt=0, le=60, description="WAIT ... TIMEOUT bound, seconds")

    @model_validator(mode="after")
    def _distinct(self) -> "GripperIO":
        if self.close_ro == self.open_ro:
            raise ValueError(f"close_ro and open_ro must differ, both RO[{self.close_ro}]")
        if self.closed_di == self.opened_di:
            raise ValueError(f"closed_di and opened_di must differ, both DI[{self.closed_di}]")
        return self


class Handshake(TsregModel):
    """The I/O pair the two arms synchronise with.

    Each arm drives DO[out]; that output is wired to the partner controller's DI[in]. The level at
    rest is OFF. A sync point is a pulse: set DO ON, wait (bounded) for DI ON, dwell, set DO OFF,
    wait for DI OFF, dwell. An arm therefore goes on only once the partner has raised its output
    at the same sync point, and an arm whose program stops (an alarm branch resets the output
    before ABORT) can never release a partner waiting for it. Each program starts by resetting its
    output and waiting (bounded) for the partner's to be OFF, so a stale ON left by an aborted run
    stops it before it moves; it then waits ``start_window_s`` (the partner may be started that
    much later and still see it OFF), goes HOME and passes a first sync point with the partner.
    The dwells let the partner's input scan see each level. The waits are there for a partner
    that is late: the playback checks each program against its partner ``late_s`` late at every
    sync point as well as on time.
    """

    out_do: Port = Field(11, description="DO this arm pulses at each sync point")
    in_di: Port = Field(11, description="DI wired to the partner's out_do")
    timeout_s: float = Field(
        30.0, gt=0, le=600, description="how long to wait for the partner, seconds"
    )
    dwell_s: float = Field(
        0.1, gt=0, le=10, description="wait after each level seen before changing it, seconds"
    )
    start_window_s: float = Field(
        5.0,
        ge=0,
        le=60,
        description="how much later than this arm's program the partner's may be started, seconds",
    )
    late_s: float = Field(
        10.0,
        gt=0,
        le=600,
        description="how late the partner may be at any sync point, seconds: the playback also "
        "runs this arm's program against the partner pausing this long before each of its "
        "hand-shake outputs, and fails an arm that then moves or grips past a sync point before "
        "the partner reached it (a hand-shake wait missing)",
    )

    @model_validator(mode="after")
    def _late_within_timeout(self) -> "Handshake":
        if self.late_s >= self.timeout_s:
            raise ValueError(
                f"late_s {self.late_s:g} s must be below timeout_s {self.timeout_s:g} s: a "
                "partner that late is an alarm, not a late partner"
            )
        return self


def _check_joints(name: str, joints: tuple[float, ...]) -> None:
    """Joints (controller convention) inside the arm's limits, with a degree to spare."""
    described = from_fanuc(np.array(joints, dtype=float))
    for k, (value, (lo, hi)) in enumerate(zip(described, LIMITS_DEG, strict=True)):
        if not lo + 1.0 <= value <= hi - 1.0:
            raise ValueError(
                f"{name} J{k + 1} is {value:.1f} deg in the description convention (controller "
                f"J3 = description J3 - J2), outside the limits {lo:.0f}..{hi:.0f} less 1 deg"
            )


class ArmCell(TsregModel):
    """One arm: base placement, its FANUC frames, program name, home and park poses."""

    program: str = Field(pattern=r"^[A-Z][A-Z0-9_]{0,35}$", description="/PROG name")
    base_xyz: CellPoint = Field(description="base plate centre in world, metres")
    base_yaw_deg: Degrees = Field(0.0, description="rotation of the base about world z, degrees")
    world_height: float = Field(
        0.330,
        ge=0.0,
        le=1.0,
        description="FANUC robot world origin above the base plate, metres (J2 axis line)",
    )
    uframe: int = Field(1, ge=1, le=9, description="UFRAME_NUM; its origin is the cell world")
    utool: int = Field(1, ge=1, le=10, description="UTOOL_NUM of the gripper")
    home_deg: Joints = Field(
        (0.0, 0.0, 0.0, 0.0, -90.0, 0.0),
        description="start/end joint position, controller convention (J3 against the horizontal)",
    )
    park_deg: Joints | None = Field(
        None,
        description="where the arm waits out of the shared space while the other arm works, "
        "controller convention (default: home_deg)",
    )
    gripper: GripperIO = GripperIO()
    handshake: Handshake = Handshake()

    def park(self) -> tuple[float, float, float, float, float, float]:
        """The park pose (home unless one is set), controller convention, degrees."""
        return self.home_deg if self.park_deg is None else self.park_deg

    @model_validator(mode="after")
    def _one_meaning_per_input(self) -> "ArmCell":
        sensors = {self.gripper.closed_di: "closed_di", self.gripper.opened_di: "opened_di"}
        shared = sensors.get(self.handshake.in_di)
        if shared is not None:
            raise ValueError(
                f"handshake.in_di DI[{self.handshake.in_di}] is also gripper.{shared}: the "
                "gripper's own sensor would answer the partner's hand-shake; wire them apart"
            )
        return self

    @model_validator(mode="after")
    def _joints_in_limits(self) -> "ArmCell":
        _check_joints("home_deg", self.home_deg)
        if self.park_deg is not None:
            _check_joints("park_deg", self.park_deg)
        return self


class Speeds(TsregModel):
    """Motion speeds and blending of the generated programs."""

    joint_percent: float = Field(30.0, ge=1, le=100, description="J moves, % of max joint speed")
    linear_mm_s: float = Field(
        200.0, ge=1, le=MAX_LINEAR_MM_S, description="L moves in free space, mm/sec"
    )
    contact_mm_s: float = Field(
        80.0, ge=1, le=MAX_LINEAR_MM_S, description="L moves while holding / near the object"
    )
    cnt: int = Field(50, ge=0, le=100, description="CNT value of the blended moves")


class Workspace(TsregModel):
    """Box the TCP must stay in (world, metres) and the table it must stay above.

    The default TCP clearance, 2 mm, is what a rigid parallel gripper needs: its TCP is the
    fingertip centre, the user frame is taught to about a millimetre and the table is flat to
    about another, and the pads must not drag on the table; a rope grasped at its centre (5 mm up)
    or a cloth hem (3 mm) is still within reach of the jaws.
    """

    lower: CellPoint = (0.0, -0.80, 0.0)
    upper: CellPoint = (0.95, 0.80, 0.65)
    table_z: float = Field(0.0, ge=-1.0, le=1.0, description="table top, metres")
    table_clearance: float = Field(
        0.002, ge=0, le=0.1, description="lowest TCP (fingertip) height above the table, metres"
    )

    @model_validator(mode="after")
    def _ordered(self) -> "Workspace":
        if any(lo >= hi for lo, hi in zip(self.lower, self.upper, strict=True)):
            raise ValueError(f"workspace lower {self.lower} must be below upper {self.upper}")
        return self


class ToolShape(TsregModel):
    """The gripper's envelope for the collision check: a body capsule from the flange towards the
    TCP, then the fingers down to the TCP (metres)."""

    body_radius: float = Field(0.035, gt=0, le=0.2, description="gripper body capsule radius")
    finger_length: float = Field(
        0.06, gt=0, le=0.5, description="fingers: from the body's end to the TCP"
    )
    finger_radius: float = Field(0.012, gt=0, le=0.1, description="finger capsule radius")
    symmetric: bool = Field(
        True,
        description="the jaws look the same after a half turn about the tool axis (a parallel "
        "gripper): the plan may grasp at R or R + 180 deg, whichever turns the wrist less",
    )


class Clearances(TsregModel):
    """Smallest distances the playback accepts between the arms' envelopes, metres."""

    arms: float = Field(
        0.05, ge=0, le=1.0, description="between any link, wrist or gripper of the two arms"
    )
    table: float = Field(
        0.02,
        ge=0,
        le=1.0,
        description="between the table and any link, the wrist or the gripper body (the "
        "fingertips are held to workspace.table_clearance)",
    )


class Tolerances(TsregModel):
    """What the playback check accepts."""

    stretch: float = Field(
        0.01, ge=0, le=0.5, description="largest demanded stretch, fraction above 1"
    )
    compression: float = Field(
        0.02,
        ge=0,
        le=0.5,
        description="largest cloth-edge compression at release, fraction below 1",
    )
    capture_radius: float = Field(
        0.02, gt=0, le=0.1, description="a closing gripper takes the nearest node within this, m"
    )
    final_shape: float = Field(
        0.02,
        gt=0,
        le=1.0,
        description="largest mean distance of the played-back object from the last warp target, "
        "metres (the default is the capture radius: a next grasp finds its node)",
    )
    wrist_twist_deg: float = Field(
        120.0,
        ge=90.0,
        le=360.0,
        description="largest turn of the jaws about the tool axis in one move: holding the "
        "object, or open towards a Cartesian position (half-turn symmetric jaws never need more "
        "than 90 deg: the plan turns each key frame by the half turn nearest the one before)",
    )


class Cell(TsregModel):
    """The two-arm table cell; ``tsreg plan`` and ``tsreg simulate`` read it from cell.yaml."""

    left: ArmCell = ArmCell(program="TSREG_L", base_xyz=(0.0, 0.42, 0.0))
    right: ArmCell = ArmCell(program="TSREG_R", base_xyz=(0.0, -0.42, 0.0))
    tcp_mm: tuple[
        Annotated[float, Field(ge=-500.0, le=500.0)],
        Annotated[float, Field(ge=-500.0, le=500.0)],
        Annotated[float, Field(ge=0.0, le=1000.0)],
        Degrees,
        Degrees,
        Degrees,
    ] = Field(
        (0.0, 0.0, 180.0, 0.0, 0.0, 0.0),
        description="gripper tool frame (UTOOL) on the flange: X, Y, Z mm, W, P, R deg",
    )
    tool_shape: ToolShape = ToolShape()
    speeds: Speeds = Speeds()
    workspace: Workspace = Workspace()
    clearances: Clearances = Clearances()
    tolerances: Tolerances = Tolerances()
    rope_radius: float = Field(
        0.005, gt=0, le=0.05, description="rope radius / cloth half thickness, m"
    )

    def arm(self, name: Arm) -> ArmCell:
        """The cell entry of arm ``name``."""
        return self.left if name == "left" else self.right

    @model_validator(mode="after")
    def _distinct_programs(self) -> "Cell":
        if self.left.program == self.right.program:
            raise ValueError(f"left and right program names must differ, both {self.left.program}")
        return self

    @model_validator(mode="after")
    def _fingers_within_the_tool(self) -> "Cell":
        reach = float(np.linalg.norm(self.tcp_mm[:3])) / 1000.0
        if self.tool_shape.finger_length >= reach:
            raise ValueError(
                f"tool_shape.finger_length {self.tool_shape.finger_length} m must be shorter "
                f"than the TCP's distance from the flange, {reach:.3f} m"
            )
        return self
