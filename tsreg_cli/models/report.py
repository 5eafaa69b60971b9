"""What `plan` writes next to its programs (the manifest) and what `simulate` reports."""

from typing import Annotated, Literal

from pydantic import Field, model_validator

from tsreg_cli.models.base import TsregModel
from tsreg_cli.models.nodes import Arm, NodeSet
from tsreg_cli.models.registration import Space

Millimetres = Annotated[float, Field(ge=-10000.0, le=10000.0)]
Degrees = Annotated[float, Field(ge=-180.0, le=180.0)]
Six = tuple[Millimetres, Millimetres, Millimetres, Degrees, Degrees, Degrees]

J3_CONVENTION = (
    "joint positions in the .LS files use the controller convention (J3 measured against the "
    "horizontal = description J3 - J2); joint limits and reports use the ROS-Industrial "
    "description convention"
)


class ProgramEntry(TsregModel):
    """One arm's program and the frames to teach on its controller."""

    arm: Arm
    program: str = Field(pattern=r"^[A-Z][A-Z0-9_]{0,35}$", description="its /PROG name")
    file: str = Field(
        pattern=r"^[A-Za-z0-9_]{1,36}\.LS$", description="file name inside the plan folder"
    )
    uframe_num: int = Field(ge=1, le=9)
    uframe: Six = Field(
        description="UFRAME: cell world in the robot world, X, Y, Z mm, W, P, R deg"
    )
    utool_num: int = Field(ge=1, le=10)
    utool: Six = Field(description="UTOOL: TCP on the flange, X, Y, Z mm, W, P, R deg")
    line_count: int = Field(ge=1, le=99999)
    positions: int = Field(ge=1, le=9999)


class PlanManifest(TsregModel):
    """The plan folder's table of contents (`manifest.json`)."""

    space: Space
    programs: list[ProgramEntry] = Field(min_length=1, description="one per arm")
    targets: list[NodeSet] = Field(min_length=1, description="the warp's target shape of each step")
    grasp_nodes: list[dict[Arm, Annotated[int, Field(ge=0)]]] = Field(
        description="per step, the test node each grasping arm must take"
    )
    start: NodeSet = Field(description="the test state the first step starts from")
    j3_convention: Literal[J3_CONVENTION] = Field(  # type: ignore[valid-type]
        J3_CONVENTION, description="how the joint values of the programs are to be read"
    )
    forced: bool = Field(description="written with --force despite the problems below")
    problems: list[str] = Field(default_factory=list)

    @model_validator(mode="after")
    def _consistent(self) -> "PlanManifest":
        arms = [entry.arm for entry in self.programs]
        if len(set(arms)) != len(arms):
            raise ValueError(f"programs: one program per arm, got arms {arms}")
        files = [entry.file for entry in self.programs]
        if len(set(files)) != len(files):
            raise ValueError(f"programs: two arms share a file, {files}")
        n = len(self.start.nodes)
        for k, target in enumerate(self.targets):
            if len(target.nodes) != n:
                raise ValueError(f"targets[{k}] has {len(target.nodes)} nodes, start has {n}")
        if len(self.grasp_nodes) != len(self.targets):
            raise ValueError(
                f"grasp_nodes has {len(self.grasp_nodes)} steps, targets {len(self.targets)}"
            )
        for k, grasps in enumerate(self.grasp_nodes):
            bad = {arm: node for arm, node in grasps.items() if node >= n}
            if bad:
                raise ValueError(f"grasp_nodes[{k}]: nodes {bad} beyond the start's {n} nodes")
            missing = set(grasps) - set(arms)
            if missing:
                raise ValueError(f"grasp_nodes[{k}]: no program for the {sorted(missing)} arm")
        return self


ViolationKind = Literal[
    "reach",
    "joint_limit",
    "joint_speed",
    "config_change",
    "table",
    "workspace",
    "grasp_missed",
    "gripper_timeout",
    "handshake_timeout",
    "io",
    "alarm",
    "stretch",
    "compression",
    "collision",
    "link_table",
    "frame",
    "blend",
    "wrist_twist",
    "grasp_missing",
    "final_shape",
    "forced",
    "unmodelled",
    "register",
    "call",
]


class Violation(TsregModel):
    """One problem found while playing the programs back, with the line that caused it."""

    arm: Arm
    program: str
    line: int = Field(ge=0, description="/MN line number (0: before the first line)")
    time_s: float = Field(ge=0)
    kind: ViolationKind
    message: str


class Grasp(TsregModel):
    """A gripper closing on the object."""

    arm: Arm
    line: int
    time_s: float
    node: int = Field(description="node taken (-1: none within the capture radius)")
    program: str = Field("", description="the program the line is in ('': the arm's own)")


class Clearance(TsregModel):
    """The smallest distance between two envelopes over a playback."""

    distance: float = Field(description="metres between the surfaces (< 0: they overlap)")
    time_s: float = Field(ge=0)
    between: str = Field(description="which two: 'left gripper and right forearm', 'right wrist'")


class PlaybackReport(TsregModel):
    """What `tsreg simulate` found when playing a plan back (`REPORT.json`)."""

    verdict: Literal["pass", "fail"]
    kind: Literal["rope", "cloth_edge"]
    duration_s: float = Field(ge=0, description="simulated time until both programs ended")
    feasible: bool = Field(description="every motion reachable, in limits, in speed, in the box")
    max_stretch: float = Field(
        description="largest demanded stretch: held-node distance / arc length between them - 1"
    )
    max_stretch_at: Violation | None = Field(None, description="where the largest stretch was")
    max_compression: float = Field(
        description="cloth edges: largest 1 - distance / arc between held nodes at a release"
    )
    object_length: float = Field(gt=0, description="arc length of the test object, metres")
    target_length_change: float = Field(description="warp target length / object length - 1")
    final_length_change: float = Field(description="played-back final length / object length - 1")
    final_mean_distance: float = Field(
        ge=0, description="mean distance of the final nodes from the last target, metres"
    )
    final_shape_tolerance: float = Field(
        gt=0, description="the cell's tolerance on final_mean_distance, metres"
    )
    arm_clearance: Clearance | None = Field(
        description="smallest distance between the two arms' links, wrists and grippers"
    )
    table_clearance: Clearance | None = Field(
        description="smallest height of a link, wrist or gripper body above the table"
    )
    max_wrist_twist_deg: float = Field(
        ge=0, description="largest turn of the jaws about the tool axis in one move, degrees"
    )
    grasps: list[Grasp]
    violations: list[Violation]
    final: NodeSet = Field(description="the object at the end of the playback")
    target_layered_length: float = Field(
        0.0,
        ge=0,
        description="metres of the last target lying over another part of itself, as a layer "
        "(tsreg_cli.tangent.spatial.layered_length; a fold's top layer)",
    )
    final_layered_length: float = Field(
        0.0, ge=0, description="the same of the played-back object at the end, metres"
    )
    limitations: list[str] = Field(
        default_factory=list,
        description="what the playback's object model cannot show of this case (no obstacles, "
        "crossings of a flat goal in the plane, a cloth as its edge), one sentence each",
    )
