"""A quasi-static inextensible rope (or cloth edge) on a table, moved by grippers.

Friction dominates inertia at the speeds of the arms, so a node moves only when the rope pulls it:
a segment longer than its rest length pulls its far node straight back onto the rest length
("follow the leader", swept outward from every held node), and a slack segment leaves both nodes
where friction holds them. Gravity lowers every free node as far as its neighbours allow and the
table stops it at the rope radius. Bending stiffness straightens the part of the rope that is
being dragged (static friction keeps the resting part as it lies): each dragged interior node
moves a fraction ``bending`` towards the midpoint of its neighbours.

The rope cannot stretch, so how much the grippers *demand* is measured from the held nodes alone,
see :func:`demanded_ratio`. The state is plain Python lists: at 50-60 nodes a sequential sweep in
lists is several times faster than the same sweep over numpy scalars.

With ``layers`` (the 3-D model, for goals that leave the table plane) the object also rests on
itself: gravity lowers a node no lower than one diameter above any part of the object under it
(a layer laid on another stays on it, a crossing stays over), and friction holds resting nodes:
a part lifted by a gripper hangs from it down to the first resting node it reaches (the fold
line), and the resting nodes beyond stay where they lie instead of being dragged along.
"""

import itertools
import math
from typing import NamedTuple

import numpy as np

from tsreg_cli.arrays import FloatArray
from tsreg_cli.polyline import segment_lengths


class RopeParams(NamedTuple):
    """rest : (n-1,) rest lengths, m; radius : lowest centre height above the table, m."""

    rest: list[float]
    radius: float
    table_z: float
    bending: float = 0.15
    slip: float = 1e-4  # metres a node must be dragged before bending acts on it
    layers: bool = False  # the 3-D model: layers rest on layers, a cloth edge peels (see step)


class RopeState(NamedTuple):
    """Node coordinates as three lists (metres, world)."""

    x: list[float]
    y: list[float]
    z: list[float]

    def array(self) -> FloatArray:
        """(n, 3) nodes."""
        return np.column_stack([self.x, self.y, self.z])


def rope_state(nodes: FloatArray) -> RopeState:
    """(n, 3) nodes -> a state (copied)."""
    return RopeState(
        [float(v) for v in nodes[:, 0]],
        [float(v) for v in nodes[:, 1]],
        [float(v) for v in nodes[:, 2]],
    )


def rest_lengths(nodes: FloatArray) -> list[float]:
    """(n, 3) nodes -> the n-1 segment lengths, metres."""
    return [float(v) for v in segment_lengths(nodes)]


TAUT = 0.99
"""A span whose held ends are this close to its arc length apart is pulled straight."""

RESIDUAL = 1e-4
"""Sweeps stop once no segment next to a held node is over-long by more (metres) ..."""

MAX_ROUNDS = 6
"""... or after this many forward-and-back rounds (a span demanded longer than it is)."""


def _sweeps(s: RopeState, p: RopeParams, fixed: list[bool], rounds: int) -> None:
    """Follow-the-leader sweeps, forward then back, until no segment is over-long.

    Each pull moves the far node of an over-long segment straight back onto its rest length
    (inlined: this loop is the playback's hot path).
    """
    x, y, z = s
    n = len(x)
    rest = p.rest
    sqrt = math.sqrt
    for _ in range(rounds):
        for i in range(n - 1):
            j = i + 1
            if fixed[j]:
                continue
            dx, dy, dz = x[j] - x[i], y[j] - y[i], z[j] - z[i]
            d = sqrt(dx * dx + dy * dy + dz * dz)
            if d > rest[i]:
                k = rest[i] / d
                x[j], y[j], z[j] = x[i] + dx * k, y[i] + dy * k, z[i] + dz * k
        worst = 0.0
        for i in range(n - 2, -1, -1):
            j = i + 1
            dx, dy, dz = x[i] - x[j], y[i] - y[j], z[i] - z[j]
            d = sqrt(dx * dx + dy * dy + dz * dz)
            if d > rest[i]:
                if fixed[i]:
                    worst = max(worst, d - rest[i])
                    continue
                k = rest[i] / d
                x[i], y[i], z[i] = x[j] + dx * k, y[j] + dy * k, z[j] + dz * k
        if worst < RESIDUAL:
            break


RESTING = 1e-4
"""Metres above its support within which a node rests on it (and friction holds it)."""


def _hanging(
    s: RopeState,
    p: RopeParams,
    held: dict[int, tuple[float, float, float]],
    h: int,
    step_dir: int,
    resting: list[bool],
) -> range:
    """The nodes hanging from held node ``h`` towards ``step_dir``: those before the first
    resting node within reach of it along the object (its fold line), or up to the next held
    node or the end when none is."""
    n = len(s.x)
    arc = 0.0
    k = h + step_dir
    while 0 <= k < n and k not in held:
        arc += p.rest[min(k, k - step_dir)]
        if resting[k] and math.dist(held[h], (s.x[k], s.y[k], s.z[k])) <= arc:
            break
        k += step_dir
    return range(h + step_dir, k, step_dir)


def _friction_held(
    s: RopeState, p: RopeParams, held: dict[int, tuple[float, float, float]]
) -> list[int]:
    """Nodes that friction holds where they rest while grippers lift the object: every resting
    node except those hanging from a held node (a lifted part peels off the table only up to the
    first resting node it reaches; the rest stays put)."""
    floors = supports(s, p).tolist()
    resting = [z <= f + RESTING for z, f in zip(s.z, floors, strict=True)]
    free = set(held)
    for h in held:
        for step_dir in (-1, 1):
            free.update(_hanging(s, p, held, h, step_dir, resting))
    return [i for i, r in enumerate(resting) if r and i not in free]


NEAR_ALONG = 3
"""Nodes this close along the object are neighbours, not layers: they never hold each other up."""


def supports(s: RopeState, p: RopeParams) -> FloatArray:
    """(n,) the lowest height each node may rest at: the table, or one diameter above the highest
    node of another part of the object under it (in the table plane within a diameter, lower)."""
    nodes = s.array()
    floor = np.full(len(nodes), p.table_z + p.radius)
    diameter = 2.0 * p.radius
    xy = nodes[:, :2]
    near = np.linalg.norm(xy[:, None, :] - xy[None, :, :], axis=2) < diameter
    index = np.arange(len(nodes))
    near &= np.abs(index[:, None] - index[None, :]) >= NEAR_ALONG
    near &= nodes[None, :, 2] < nodes[:, None, 2]
    under = np.where(near, nodes[None, :, 2] + diameter, -np.inf).max(axis=1)
    out: FloatArray = np.maximum(floor, under)
    return out


def _drop(s: RopeState, p: RopeParams, fixed: list[bool]) -> None:
    """Lower free nodes as far as their neighbours and the table allow (z only)."""
    x, y, z = s
    n = len(x)
    floors = supports(s, p).tolist() if p.layers else [p.table_z + p.radius] * n
    for i in range(n):
        if fixed[i]:
            continue
        low = floors[i]
        if i > 0:
            dxy2 = (x[i] - x[i - 1]) ** 2 + (y[i] - y[i - 1]) ** 2
            low = max(low, z[i - 1] - math.sqrt(max(p.rest[i - 1] ** 2 - dxy2, 0.0)))
        z[i] = low
    for i in range(n - 2, -1, -1):
        if fixed[i]:
            continue
        dxy2 = (x[i] - x[i + 1]) ** 2 + (y[i] - y[i + 1]) ** 2
        z[i] = max(z[i], z[i + 1] - math.sqrt(max(p.rest[i] ** 2 - dxy2, 0.0)))


def _bend(s: RopeState, p: RopeParams, fixed: list[bool], before: RopeState) -> None:
    x, y, _ = s
    bx, by, _ = before
    slip2 = p.slip * p.slip
    for i in range(1, len(x) - 1):
        if fixed[i] or (x[i] - bx[i]) ** 2 + (y[i] - by[i]) ** 2 < slip2:
            continue
        x[i] += p.bending * (0.5 * (x[i - 1] + x[i + 1]) - x[i])
        y[i] += p.bending * (0.5 * (y[i - 1] + y[i + 1]) - y[i])


def _taut(s: RopeState, p: RopeParams, held: dict[int, tuple[float, float, float]]) -> None:
    """Between two held nodes (nearly) an arc length apart the rope is a straight line.

    Sequential sweeps straighten a taut span only slowly; this is its shape (nodes spaced in
    proportion to their rest lengths, so a span demanded longer than it is shows as stretched).
    """
    order = sorted(held)
    for a, b in itertools.pairwise(order):
        arc = sum(p.rest[a:b])
        (ax, ay, az), (bx, by, bz) = held[a], held[b]
        if b - a < 2 or math.dist(held[a], held[b]) < TAUT * arc:
            continue
        done = 0.0
        for i in range(a + 1, b):
            done += p.rest[i - 1]
            f = done / arc
            s.x[i], s.y[i], s.z[i] = ax + f * (bx - ax), ay + f * (by - ay), az + f * (bz - az)


def step(
    state: RopeState, params: RopeParams, held: dict[int, tuple[float, float, float]]
) -> RopeState:
    """The rope after its held nodes moved to ``held`` (node -> position, metres)."""
    s = RopeState(list(state.x), list(state.y), list(state.z))
    fixed = [False] * len(s.x)
    for node, (hx, hy, hz) in held.items():
        s.x[node], s.y[node], s.z[node] = hx, hy, hz
        fixed[node] = True
    if params.layers:
        for node in _friction_held(s, params, held):
            fixed[node] = True
    _taut(s, params, held)
    _sweeps(s, params, fixed, 1)
    _drop(s, params, fixed)
    _bend(s, params, fixed, state)
    _sweeps(s, params, fixed, MAX_ROUNDS if len(held) > 1 else 1)
    return s


def settle(
    state: RopeState, params: RopeParams, held: dict[int, tuple[float, float, float]]
) -> RopeState:
    """Let the rope come to rest after a release: gravity, then lengths restored, a few times."""
    s = state
    for _ in range(3):
        s = step(s, params, held)
    return s


def demanded_ratio(
    held: dict[int, tuple[float, float, float]], cumulative: FloatArray
) -> tuple[float, int, int]:
    """Largest distance / arc length over pairs of consecutive held nodes, and that pair.

    cumulative : (n,) arc length from node 0 to each node at rest, metres. Consecutive pairs
    suffice: by the triangle inequality no other pair has a larger ratio.
    """
    order = sorted(held)
    best, pair = 0.0, (-1, -1)
    for a, b in itertools.pairwise(order):
        arc = float(cumulative[b] - cumulative[a])
        if arc <= 0.0:
            continue
        ratio = math.dist(held[a], held[b]) / arc
        if ratio > best:
            best, pair = ratio, (a, b)
    return best, pair[0], pair[1]
