"""A rope draped over a box: the shape off the table that the planar tangent space flattens.

One end of a 0.55 m rope is pinned; in training the rope lies straight along +x and the right arm
lays it over a 10 cm box standing across its path, so that it rises over the box, runs across its
top and comes down beyond it. Its end lands 0.39 m from the pin (0.16 m of the rope goes up and
down). The test rope lies gently curved. The planar tangent space copies the test's heights
(all on the table): its target lies flat, 0.55 m long in the plane. The 3-D tangent space gives
the target the training's pitches: it rises over the box and ends where the training's did.
"""

from typing import NamedTuple

import numpy as np

from tsreg_cli.arrays import FloatArray
from tsreg_cli.models.nodes import Demonstration, NodeSet, Step
from tsreg_cli.studies.straightening import arc_rope, straightening_keyframes
from tsreg_cli.tangent.spatial import integrate_spatial

ROPE_LENGTH = 0.55  # metres
NODES = 56
BOX_HEIGHT = 0.10  # metres
BOX_FROM_PIN = 0.12  # metres along +x to the box's near face
BOX_DEPTH = 0.08  # metres along +x, the box's top
SIDE_PITCH_DEG = 70.0  # the rope's slope up and down the box's sides (it sags off the edges)
SHIFT = np.array([-0.08, 0.0, 0.0])  # from the straightening's pin: the free end within reach


class DrapeCase(NamedTuple):
    demonstration: Demonstration
    test: NodeSet
    box_centre: tuple[float, float, float]  # metres, world (the playback has no obstacles)
    box_size: tuple[float, float, float]  # metres along x, y, z


def _rope(turn_deg: float, length: float, n: int) -> FloatArray:
    out: FloatArray = arc_rope(turn_deg, length, n) + SHIFT
    return out


def draped(length: float = ROPE_LENGTH, n: int = NODES) -> FloatArray:
    """Nodes (n, 3), metres: the rope from the pin along +x, over the box, down beyond it."""
    s = np.linspace(0.0, length, n)
    side = (BOX_HEIGHT) / np.sin(np.radians(SIDE_PITCH_DEG))
    marks = np.cumsum([BOX_FROM_PIN, side, BOX_DEPTH, side])
    pitch_deg = np.select(
        [s < marks[0], s < marks[1], s < marks[2], s < marks[3]],
        [0.0, SIDE_PITCH_DEG, 0.0, -SIDE_PITCH_DEG],
        0.0,
    )
    start = _rope(0.0, length, n)[0]
    yaw = np.zeros(n)
    lengths = np.full(n - 1, length / (n - 1))
    return integrate_spatial(yaw, np.radians(pitch_deg), lengths, 0, start)


def _state(nodes: FloatArray) -> NodeSet:
    return NodeSet(nodes=[(float(x), float(y), float(z)) for x, y, z in nodes], pinned=[0])


def rope_drape(test_turn_deg: float = -60.0) -> DrapeCase:
    """Training: the straight rope laid over the box; test: a rope turned ``test_turn_deg`` (to
    -y: it lies beside the box, not through it)."""
    before = _rope(0.0, ROPE_LENGTH, NODES)
    after = draped()
    step = Step(
        before=_state(before), after=_state(after), keyframes=straightening_keyframes(before, after)
    )
    x0 = float(before[0, 0]) + BOX_FROM_PIN + BOX_DEPTH / 2
    # the box reaches 5 mm past the training rope to -y (it lies across the box) and 15 cm to +y
    centre = (x0, float(before[0, 1]) + 0.0725, BOX_HEIGHT / 2)
    test = _state(_rope(test_turn_deg, ROPE_LENGTH, NODES))
    return DrapeCase(Demonstration(steps=[step]), test, centre, (BOX_DEPTH, 0.155, BOX_HEIGHT))
