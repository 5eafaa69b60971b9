"""The object in the playback: a small frozen :class:`Scene` moved by the grippers.

:func:`follow` brings the object up to date with the grippers (lazily, by their travel) and
measures the stretch they demand; :func:`close_gripper` takes the nearest node, and
:func:`open_gripper` releases it, measuring a cloth edge's compression. The object itself is
:mod:`tsreg_cli.simulate.rope`.
"""

import itertools
import math
from typing import Literal, NamedTuple

import numpy as np

from tsreg_cli.arrays import FloatArray
from tsreg_cli.models.cell import Arm, Cell
from tsreg_cli.models.nodes import NodeSet
from tsreg_cli.simulate.rope import (
    TAUT,
    RopeParams,
    RopeState,
    demanded_ratio,
    rest_lengths,
    rope_state,
    settle,
    step,
)
from tsreg_cli.tangent.spatial import needs_height

Held = dict[int, tuple[float, float, float]]
"""Node -> the position (metres, world) a gripper or a pin holds it at."""


class Worst(NamedTuple):
    """The largest value of a measure so far, the arm it is blamed on and when (seconds)."""

    value: float
    arm: Arm
    time: float


class ObjectModel(NamedTuple):
    """What stays fixed while the object is played back."""

    kind: Literal["rope", "cloth_edge"]
    params: RopeParams
    cumulative: FloatArray  # (n,) rest arc length from node 0 to each node, metres
    pinned: Held
    capture_radius: float  # metres
    max_move: float  # metres a held node moves at most in one rope step
    lazy_move: float  # metres the grippers travel before the rope is brought up to date
    lazy: bool  # False: bring it up to date at every sample
    target: FloatArray  # (n, 3) the shape the plan leaves the object in, metres (compression)


class Scene(NamedTuple):
    """The object and what holds it at one time."""

    rope: RopeState
    previous: dict[Arm, FloatArray]  # each TCP (3,) m when the rope was last brought up to date
    holding: dict[Arm, int]  # arm -> the node its gripper holds
    stretch: Worst  # largest distance / arc length between consecutive held nodes
    compression: Worst  # largest 1 - that ratio when a gripper released a cloth edge


def object_model(
    start: NodeSet, cell: Cell, *, lazy: bool, target: NodeSet | None = None
) -> ObjectModel:
    """The object ``start`` at rest, on the cell's table, gripped within the capture radius.

    target : the shape the plan is to leave it in (default: as it lies). Where it or ``start``
    is layered or leaves the table plane (:func:`~tsreg_cli.tangent.spatial.needs_height`) the
    object is played back in the 3-D model (:mod:`tsreg_cli.simulate.rope`).
    """
    nodes = np.array(start.nodes, dtype=float)
    goal = nodes if target is None else np.array(target.nodes, dtype=float)
    layers = needs_height(nodes) or needs_height(goal)
    rest = rest_lengths(nodes)
    pinned = {i: (nodes[i, 0], nodes[i, 1], nodes[i, 2]) for i in start.pinned}
    return ObjectModel(
        kind=start.kind,
        params=RopeParams(rest, cell.rope_radius, cell.workspace.table_z, layers=layers),
        cumulative=np.concatenate([[0.0], np.cumsum(rest)]),
        pinned=pinned,
        capture_radius=cell.tolerances.capture_radius,
        max_move=min(rest),
        lazy_move=0.5 * min(rest),
        lazy=lazy,
        target=goal,
    )


def start_scene(start: NodeSet, tcp: dict[Arm, FloatArray]) -> Scene:
    """The object as it lies, nothing held, nothing measured yet, the grippers at ``tcp``."""
    rope = rope_state(np.array(start.nodes, dtype=float))
    return Scene(rope, tcp, {}, Worst(1.0, "left", 0.0), Worst(0.0, "left", 0.0))


def held_nodes(model: ObjectModel, holding: dict[Arm, int], tcp: dict[Arm, FloatArray]) -> Held:
    """Pinned nodes where they are, held nodes at their gripper's TCP."""
    held = dict(model.pinned)
    for arm, node in holding.items():
        p = tcp[arm]
        held[node] = (float(p[0]), float(p[1]), float(p[2]))
    return held


def _worse_stretch(
    model: ObjectModel, worst: Worst, holding: dict[Arm, int], held: Held, t: float
) -> Worst:
    """``worst`` or, if larger, the stretch ``held`` demands at ``t``, blamed on a holding arm."""
    ratio, a, b = demanded_ratio(held, model.cumulative)
    if ratio <= worst.value:
        return worst
    arms = [arm for arm, node in holding.items() if node in (a, b)]
    return Worst(ratio, arms[0] if arms else "left", t)


def _drag(model: ObjectModel, scene: Scene, tcp: dict[Arm, FloatArray], moved: float) -> RopeState:
    """The rope stepped along the holding grippers' straight travel from ``scene.previous`` to
    ``tcp``, no held node moving more than ``model.max_move`` in one step."""
    n = max(1, math.ceil(moved / model.max_move))
    rope = scene.rope
    for j in range(1, n + 1):
        f = j / n
        mid = {a: scene.previous[a] + f * (tcp[a] - scene.previous[a]) for a in scene.holding}
        rope = step(rope, model.params, held_nodes(model, scene.holding, mid))
    return rope


def follow(
    model: ObjectModel, scene: Scene, tcp: dict[Arm, FloatArray], t: float, *, now: bool
) -> Scene:
    """The scene with the grippers at ``tcp`` (each (3,) m) at ``t`` seconds, stretch measured.

    The rope is stepped lazily: only once the holding grippers have moved half a segment since it
    last was (every sample when ``model.lazy`` is False), or ``now`` (a gripper is about to act,
    or the playback ends).
    """
    if not scene.holding:
        stretch = scene.stretch
        if model.pinned:
            stretch = _worse_stretch(model, stretch, scene.holding, dict(model.pinned), t)
        return Scene(scene.rope, tcp, scene.holding, stretch, scene.compression)
    moved = max(float(np.linalg.norm(tcp[a] - scene.previous[a])) for a in scene.holding)
    rope, previous = scene.rope, scene.previous
    if not model.lazy or now or moved >= model.lazy_move:
        rope, previous = _drag(model, scene, tcp, moved), tcp
    held = held_nodes(model, scene.holding, tcp)
    stretch = _worse_stretch(model, scene.stretch, scene.holding, held, t)
    return Scene(rope, previous, scene.holding, stretch, scene.compression)


def close_gripper(
    model: ObjectModel, scene: Scene, arm: Arm, tcp: FloatArray
) -> tuple[Scene, int, float]:
    """``arm``'s jaws closed at ``tcp`` (3,) m: it takes the nearest node no gripper holds, if
    within the capture radius. Returns the scene, that node (-1: none) and its distance, m."""
    d = np.linalg.norm(scene.rope.array() - tcp, axis=1)
    d[list(set(scene.holding.values()))] = np.inf
    node = int(np.argmin(d))
    if d[node] <= model.capture_radius:
        return scene._replace(holding={**scene.holding, arm: node}), node, float(d[node])
    return scene, -1, float(d[node])


def _least_ratio(model: ObjectModel, held: Held) -> float:
    """Smallest distance / arc length over consecutive held nodes; in the 3-D model each over the
    same ratio in the target where the target brings them nearer than their arc length (a fold
    lays one corner near the other: that is no compression of the edge)."""
    target = model.target
    ratios = []
    for a, b in itertools.pairwise(sorted(held)):
        arc = float(model.cumulative[b] - model.cumulative[a])
        wanted = min(float(np.linalg.norm(target[b] - target[a])) / arc, 1.0)
        planned = wanted if model.params.layers and wanted < TAUT else 1.0
        ratios.append(math.dist(held[a], held[b]) / arc / planned)
    return min(ratios)


def open_gripper(
    model: ObjectModel, scene: Scene, arm: Arm, tcp: dict[Arm, FloatArray], t: float
) -> Scene:
    """``arm`` lets go at ``t`` seconds: a cloth edge's compression is measured, the rest of the
    object settles."""
    compression = scene.compression
    held = held_nodes(model, scene.holding, tcp)
    if model.kind == "cloth_edge" and len(held) >= 2:
        squeezed = 1.0 - _least_ratio(model, held)
        if squeezed > compression.value:
            compression = Worst(squeezed, arm, t)
    holding = {a: node for a, node in scene.holding.items() if a != arm}
    rope = settle(scene.rope, model.params, held_nodes(model, holding, tcp))
    return scene._replace(rope=rope, holding=holding, compression=compression)
