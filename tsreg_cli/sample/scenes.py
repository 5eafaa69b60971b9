"""The scenes of the shipped recordings: rope straightening, rope knotting, cloth unfolding."""

from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace
from typing import Literal, NamedTuple

import numpy as np

from tsreg_cli.arrays import FloatArray
from tsreg_cli.polyline import cumulative_length
from tsreg_cli.sample.camera import Camera
from tsreg_cli.sample.curves import smooth_through
from tsreg_cli.sample.meshes import Mesh, box, merge
from tsreg_cli.sample.objects import (
    ClothLayout,
    RopeState,
    rope_between,
    rope_centreline,
    rope_from_angles,
    rope_from_xy,
    rope_mesh,
    rope_nodes,
)
from tsreg_cli.sample.timeline import FramePlan, Grasp, jaw_yaw, rest_frames, step_frames

NODES = 50  # nodes per true state in the sidecars (the extract default)
ROPE_LENGTH = 0.55


@dataclass(frozen=True)
class ScenePlan:
    kind: Literal["rope", "cloth_edge"]
    description: str
    static: Mesh  # table, clutter, clamp
    frames: tuple[FramePlan, ...]
    states: tuple[FloatArray, ...]  # true nodes (NODES, 3) per ``state`` marker, in order
    pinned: tuple[int, ...]
    length: float  # true length of the rope or the hemmed edge
    camera: Camera
    more_cameras: tuple[Camera, ...] = ()  # further cameras, each with its own namespace

    @property
    def cameras(self) -> tuple[Camera, ...]:
        return (self.camera, *self.more_cameras)


def table_and_clutter(extra: list[Mesh]) -> Mesh:
    """The table top at z = 0, and things that lie on it but are not the object."""
    parts = [
        box(np.array([0.55, 0.0, -0.02]), np.array([1.8, 1.8, 0.04]), 0.0, (0.62, 0.56, 0.47)),
        box(np.array([0.33, 0.44, 0.03]), np.array([0.12, 0.08, 0.06]), 0.3, (0.15, 0.25, 0.6)),
        box(np.array([0.86, -0.42, 0.02]), np.array([0.1, 0.1, 0.04]), -0.2, (0.2, 0.5, 0.25)),
        box(np.array([0.9, 0.2, 0.001]), np.array([0.21, 0.15, 0.002]), 0.1, (0.86, 0.86, 0.84)),
        # A red pen outside the work area: only the region of interest keeps it out.
        box(np.array([0.88, 0.44, 0.0075]), np.array([0.13, 0.015, 0.015]), 0.4, (0.8, 0.1, 0.08)),
    ]
    return merge(parts + extra)


def _rope_step(
    before: RopeState, after: RopeState, held_index: float, transport: int, linear: bool = False
) -> list[FramePlan]:
    """One arm takes the rope at ``held_index`` (fraction of its length) and lays it anew.

    In between, the rope either keeps its length with blended headings (``linear`` False) or
    every point moves straight to where it ends up (knotting, where headings wind up).
    """
    held_s = held_index * before.length
    anchor_end = held_index < 0.5
    xy0, xy1 = before.xy(), after.xy()

    def xy_at(alpha: float) -> FloatArray:
        if linear:
            return (1 - alpha) * xy0 + alpha * xy1
        return rope_between(before, after, alpha, anchor_end)

    def point(alpha: float, lift: float) -> FloatArray:
        line = rope_centreline(xy_at(alpha), held_s, lift)
        s = cumulative_length(line[:, :2])
        return np.array([np.interp(held_s, s, line[:, d]) for d in range(3)])

    def heading(state: RopeState) -> float:
        s = np.linspace(0.0, state.length, len(state.angles))
        return float(np.interp(held_s, s, state.angles))

    grasp_xy = point(0.0, 0.0)
    arm: Literal["left", "right"] = "left" if grasp_xy[1] > 0 else "right"
    yaw0 = jaw_yaw(heading(before))
    yaw1 = yaw0 + (np.degrees(heading(after) - heading(before)) + 180.0) % 360.0 - 180.0
    grasp = Grasp(arm, point, yaw0, float(yaw1))
    return step_frames(
        lambda alpha, lift: rope_mesh(rope_centreline(xy_at(alpha), held_s, lift)),
        [grasp],
        transport,
    )


def _observed_only(frames: Sequence[FramePlan]) -> tuple[FramePlan, ...]:
    """The state frames, and the frames in which an arm holds the object but no key frame is
    marked: what a test recording that observes the object (and no demonstration) holds."""
    return tuple(
        f
        for f in frames
        if "state" in f.markers or (not f.markers and any(a.closed for a in f.arms.values()))
    )


class RopeMoves(NamedTuple):
    """How one arm moves a rope from each state to the next."""

    held: Sequence[float]  # where the arm holds it in each step, fraction of its length
    frames: int | Sequence[int]  # frames while the rope moves, for every step or per step
    linear: bool = False  # carry the held point in a straight line (else along an arc)


def rope_scene(
    description: str,
    states: list[RopeState],
    moves: RopeMoves,
    pinned: tuple[int, ...],
    extra: list[Mesh],
    rest: int,
    cameras: tuple[Camera, ...] = (),
) -> ScenePlan:
    """A rope laid out as ``states[0]``, then moved by one arm into each next state, holding it
    at the point ``moves.held[k]`` of its length; at rest ``rest`` frames before each state marker.
    ``cameras``: who records it (default: the one Kinect above the table).
    """
    held, transport, linear = moves
    moving = [transport] * len(held) if isinstance(transport, int) else list(transport)
    frames = rest_frames(rope_mesh(rope_centreline(states[0].xy(), 0.0, 0.0)), rest)
    for before, after, h, t in zip(states[:-1], states[1:], held, moving, strict=True):
        frames += _rope_step(before, after, h, t, linear)
        frames += rest_frames(rope_mesh(rope_centreline(after.xy(), 0.0, 0.0)), rest)
    return ScenePlan(
        "rope",
        description,
        table_and_clutter(extra),
        tuple(frames),
        tuple(rope_nodes(s.xy(), NODES) for s in states),
        pinned,
        states[0].length,
        cameras[0] if cameras else Camera(),
        cameras[1:],
    )


# Rope straightening: one end clamped at PIN, the rope laid out towards -y.
PIN = (0.62, 0.27)
_STRAIGHT_BENDS = {
    "train": [0.0, -25.0, -50.0, -65.0],
    "test_1": [0.0, 12.0, 22.0, 18.0],
    "test_2": [0.0, -55.0, 0.0, 55.0, 0.0],
    "test_3": [0.0, -10.0, -25.0, -60.0, -110.0],
    # a second demonstration: the rope curled about as strongly as test_3 before it is pulled
    "train_2": [0.0, -15.0, -30.0, -70.0, -115.0],
}


def _clamp() -> Mesh:
    return box(np.array([PIN[0], PIN[1] + 0.02, 0.012]), np.array([0.05, 0.03, 0.024]), 0.0,
               (0.3, 0.3, 0.32))  # fmt: skip


def straighten(name: str, transport: int = 8, rest: int = 2) -> ScenePlan:
    """Rope straightening: curved by ``_STRAIGHT_BENDS[name]`` (degrees off -y along the rope).

    A training demonstration (``train``, ``train_2``) pulls the free end until the rope lies
    straight along -y; a test scene holds only the curved rope.
    """
    bends = np.radians(_STRAIGHT_BENDS[name])
    curved = rope_from_angles(PIN, -np.pi / 2 + bends, ROPE_LENGTH)
    if not name.startswith("train"):
        return rope_scene(
            f"rope straightening, test scene {name}",
            [curved],
            RopeMoves([], transport),
            (0,),
            [_clamp()],
            3,
        )
    straight = rope_from_angles(PIN, np.full(4, -np.pi / 2), ROPE_LENGTH)
    return rope_scene(
        "rope straightening, training: the right arm pulls the free end straight",
        [curved, straight],
        RopeMoves([0.97], transport),
        (0,),
        [_clamp()],
        rest,
    )


# Rope knotting: the end at KNOT_START stays; each step lays the free end anew. Headings
# (degrees, -90 = along -y) at arc lengths (m): a loop, the end through it, then tightened.
_KNOT_HEADINGS = [
    [(0.0, -90.0), (0.55, -90.0)],
    [(0.0, -90.0), (0.22, -90.0), (0.42, 180.0), (0.55, 180.0)],
    [(0.0, -90.0), (0.22, -90.0), (0.42, 180.0), (0.47, 180.0), (0.52, 330.0), (0.55, 330.0)],
    [(0.0, -90.0), (0.25, -90.0), (0.40, 180.0), (0.44, 180.0), (0.48, 320.0), (0.55, 320.0)],
    [(0.0, -90.0), (0.27, -90.0), (0.40, 180.0), (0.43, 180.0), (0.47, 330.0), (0.55, 330.0)],
]
_KNOT_HELD = [0.96, 0.96, 0.96, 0.96]
KNOT_START = (0.56, 0.26)
KNOT_CENTRE = (0.56, 0.0)


def knot_state(index: int) -> RopeState:
    ctrl = np.array(_KNOT_HEADINGS[index])
    s = np.linspace(0.0, ROPE_LENGTH, 400)
    angles = np.radians(np.interp(s, ctrl[:, 0], ctrl[:, 1]))
    if index == 0:
        angles = angles + np.radians(8.0) * np.sin(2 * np.pi * s / ROPE_LENGTH)
    return rope_from_angles(KNOT_START, angles, ROPE_LENGTH)


def knot_loop_start() -> FloatArray:
    """The closed-loop knotting test rope's true nodes (NODES, 3): from KNOT_START along -y,
    bowed 30 degrees to +x (slack enough that the first step does not drag it far)."""
    s = np.linspace(0.0, 1.0, 400)
    rope = rope_from_angles(KNOT_START, np.radians(-90.0 + 30.0 * np.sin(np.pi * s)), ROPE_LENGTH)
    return rope_nodes(rope.xy(), NODES)


LOOP_TRANSPORT = (2, 2, 8)
"""Frames while the rope moves in the closed-loop scene's steps 1-3: the third lays the end
through the loop, and the extractor's tracker needs the finer steps to keep the crossing apart."""


def knot_loop() -> ScenePlan:
    """Rope knotting, closed loop: the test rope, then the state after steps 1, 2 and 3.

    The states are what the playback leaves when each step is planned on the state before it
    (:mod:`tsreg_cli.sample.loop`); between them one arm moves the rope (only the frames while
    it holds it), but no key frame is marked: the recording observes the object only. The
    state after the last step is not observed: no step is planned on it, and its tight knot,
    the end crossing within 2 cm, is ordered wrongly by the extractor (83 mm off).
    """
    from tsreg_cli.polyline import arc_length
    from tsreg_cli.sample.loop import stored_loop

    played = stored_loop()
    observed = played.states[: len(LOOP_TRANSPORT) + 1]
    states = [rope_from_xy(s[:, :2], arc_length(s[:, :2])) for s in observed]
    plan = rope_scene(
        "rope knotting, closed-loop test scene: the rope before each step, the state the "
        "previous step (planned on the state before it) left in the playback",
        states, RopeMoves(list(played.held[: len(LOOP_TRANSPORT)]), LOOP_TRANSPORT, linear=True),
        (), [], 1,
    )  # fmt: skip
    return replace(plan, frames=_observed_only(plan.frames))


def knot(name: str, transport: int = 8, rest: int = 2) -> ScenePlan:
    """Rope knotting: the training demonstration ties an overhand knot in 4 steps (5 states)."""
    if name == "test_loop":
        return knot_loop()
    if name == "test":
        state = rope_from_xy(
            smooth_through(
                np.array([(3, 25), (-2, 12), (1, 0), (4, -12), (0, -25)], float) * 0.01
                + KNOT_CENTRE,
                ROPE_LENGTH,
                400,
            ),
            ROPE_LENGTH,
        )
        return rope_scene("rope knotting, test scene", [state], RopeMoves([], transport), (), [], 3)
    states = [knot_state(i) for i in range(5)]
    return rope_scene(
        "rope knotting, training: an overhand knot in 4 steps",
        states,
        RopeMoves(_KNOT_HELD, transport),
        (),
        [],
        rest,
    )


_CLOTHS = {
    # near_x, centre_y, depth (x), width (y, the hemmed edge), fold_a, fold_b
    "train": ClothLayout(0.30, 0.0, 0.46, 0.35, 0.12, 0.16),
    "test_rotated": ClothLayout(0.38, 0.0, 0.35, 0.46, 0.18, 0.11),
    "test_wide": ClothLayout(0.30, 0.0, 0.46, 0.42, 0.14, 0.14),
    "test_narrow": ClothLayout(0.30, 0.0, 0.46, 0.28, 0.10, 0.15),
}


def unfold(name: str, transport: int = 8, rest: int = 2) -> ScenePlan:
    """Cloth unfolding: the left arm lays the folded corner back, the right arm holds the other."""
    layout = _CLOTHS[name]
    folded, flat = np.pi, 0.0
    if name != "train":
        return cloth_test(layout, f"cloth unfolding, test scene {name}")

    def angle(alpha: float) -> float:
        return folded + alpha * (flat - folded)

    def corner(side: int) -> Callable[[float, float], FloatArray]:
        return lambda alpha, lift: layout.corner(side, angle(alpha))

    edge0, edge1 = layout.edge_nodes(folded, NODES), layout.edge_nodes(flat, NODES)

    def heading(nodes: FloatArray, end: int) -> float:
        d = nodes[1] - nodes[0] if end == 0 else nodes[-1] - nodes[-2]
        return float(np.arctan2(d[1], d[0]))

    yl0, yl1 = jaw_yaw(heading(edge0, 0)), jaw_yaw(heading(edge1, 0))
    yl1 = yl0 + (yl1 - yl0 + 90.0) % 180.0 - 90.0
    yr = jaw_yaw(heading(edge0, -1))
    grasps = [Grasp("left", corner(1), yl0, yl1), Grasp("right", corner(-1), yr, yr)]
    frames = rest_frames(layout.mesh(folded), rest)
    frames += step_frames(lambda alpha, lift: layout.mesh(angle(alpha)), grasps, transport)
    frames += rest_frames(layout.mesh(flat), rest)
    return ScenePlan(
        "cloth_edge",
        "cloth unfolding, training: the left arm lays the folded corner back",
        table_and_clutter([]),
        tuple(frames),
        (edge0, edge1),
        (),
        layout.width,
        Camera(),
    )


def cloth_test(
    layout: ClothLayout,
    description: str,
    angle: float = np.pi,
    camera: Camera = Camera(),  # noqa: B008
) -> ScenePlan:
    """A test scene: the cloth at rest, its corner folded over by ``angle`` (pi: flat on top)."""
    frames = rest_frames(layout.mesh(angle), 3)
    states: tuple[FloatArray, ...] = (layout.edge_nodes(angle, NODES),)
    return ScenePlan(
        "cloth_edge", description, table_and_clutter([]), tuple(frames), states, (),
        layout.width, camera,
    )  # fmt: skip
