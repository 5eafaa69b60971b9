"""What the playback's object model cannot show, named in the report instead of passed over.

The model is a quasi-static chain of nodes (:mod:`tsreg_cli.simulate.rope`) on a table; in the
3-D model it rests on itself too. It has no obstacles, no cloth surface beyond the edge, and a
flat goal's crossings lie in the table plane. :func:`limitations` names each that a playback
meets; :func:`unsupported` is the one that decides a verdict: a target resting on something the
model does not have (a rope laid over a box) cannot be reached in the playback, and a pass
would say nothing about it.
"""

import numpy as np

from tsreg_cli.arrays import FloatArray, IntArray
from tsreg_cli.simulate.rope import RopeParams, RopeState, supports
from tsreg_cli.tangent.spatial import OFF_TABLE

CLOTH_EDGE = (
    "cloth: only its hemmed edge is played back (a chain resting on the table and on itself); "
    "the cloth surface, its shear and its bending stiffness are not, so a flap lifted off the "
    "table hangs as a chain instead of turning about its fold line as a sheet"
)


def unsupported(target: FloatArray, params: RopeParams) -> IntArray:
    """(k,) indices of target nodes (n, 3) resting more than :data:`OFF_TABLE` above anything the
    playback models under them (the table, or the object itself)."""
    t = np.asarray(target, dtype=np.float64)
    below = supports(RopeState(*(t[:, k].tolist() for k in range(3))), params._replace(layers=True))
    out: IntArray = np.flatnonzero(t[:, 2] - below > OFF_TABLE)
    return out


def crossings(nodes: FloatArray) -> int:
    """How often the polyline (n, 3) crosses itself in the table plane (segments not adjacent)."""
    p = np.asarray(nodes, dtype=np.float64)[:, :2]
    a, b = p[:-1], p[1:]
    d = b - a
    count = 0
    for i in range(len(a) - 2):
        r = a[i + 2 :] - a[i]
        s = b[i + 2 :] - a[i]
        side1 = np.sign(d[i, 0] * r[:, 1] - d[i, 1] * r[:, 0])
        side2 = np.sign(d[i, 0] * s[:, 1] - d[i, 1] * s[:, 0])
        e = d[i + 2 :]
        q1 = np.sign(e[:, 0] * (a[i, 1] - a[i + 2 :, 1]) - e[:, 1] * (a[i, 0] - a[i + 2 :, 0]))
        q2 = np.sign(e[:, 0] * (b[i, 1] - a[i + 2 :, 1]) - e[:, 1] * (b[i, 0] - a[i + 2 :, 0]))
        count += int(np.sum((side1 * side2 < 0) & (q1 * q2 < 0)))
    return count


def limitations(kind: str, start: FloatArray, target: FloatArray, params: RopeParams) -> list[str]:
    """Each limitation of the model this playback (of ``start`` towards ``target``, (n, 3) m)
    runs into, one sentence each."""
    found: list[str] = []
    lifted = unsupported(target, params)
    if lifted.size:
        found.append(
            f"obstacles: the target holds {lifted.size} node(s) up to "
            f"{float(np.max(target[lifted, 2])) * 100:.1f} cm above the table on nothing the "
            "playback models (no obstacle, such as a box, is in its scene): it plays them back "
            "falling to the table"
        )
    crossed = max(crossings(start), crossings(target))
    if crossed and not params.layers:
        found.append(
            f"crossings: the object crosses itself {crossed} time(s) on a flat goal, which the "
            "playback models in the table plane: the two strands pass through each other"
        )
    if kind == "cloth_edge":
        found.append(CLOTH_EDGE)
    return found
