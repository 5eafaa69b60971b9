"""Ordering a rope that crosses itself from one frame: its skeleton's strand pieces
(:mod:`tsreg_cli.extract.skeleton`) linked into one rope, the way that runs most smoothly.

Each piece's ends have a position and a way out. Linking one piece's exit to another's entry
costs the gap between them and the turning it takes at both ends; the order of all pieces with
the least cost (found exactly, by dynamic programming over the subsets of pieces) is the rope.
At a crossing the two strands run straight on, so they pair up; the link over the crossing
runs at the upper strand's height and takes the crossing's points, the one under it bridges the
hidden part straight.
"""

import itertools
from typing import NamedTuple

import numpy as np

from tsreg_cli.arrays import FloatArray
from tsreg_cli.extract.skeleton import pieces, skeleton

END_M = 0.03  # the end direction of a piece is fitted over this much of it
MAX_GAP_M = 0.10  # pieces farther apart than this are not linked
MAX_TURN = np.radians(100.0)  # ... nor when the link turns more than this at either end
TURN_SCALE = np.radians(20.0)  # a link turning this much at an end costs as much as 1 cm of gap
BRIDGE_STEP_M = 0.005  # vertices along a link


class End(NamedTuple):
    """A piece's end: where it is and the way out of the piece there (unit, table plane)."""

    position: FloatArray  # (3,)
    outward: FloatArray  # (3,)


def piece_ends(strands: list[FloatArray], points: FloatArray) -> list[tuple[End, End]]:
    """Both ends (first point, last point) of every piece (L, 3). The way out is the main
    direction of the points (K, 3) seen along the piece's last ``END_M``: the voxel means
    zigzag across a strand, the points do not."""
    from scipy.spatial import cKDTree

    vertices = np.vstack(strands)
    owner = np.concatenate([np.full(len(p), i) for i, p in enumerate(strands)])
    offset = np.concatenate([[0], np.cumsum([len(p) for p in strands])[:-1]])
    _, nearest = cKDTree(vertices).query(points)
    out = []
    for i, piece in enumerate(strands):
        s = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(piece, axis=0), axis=1))])
        mine = owner[nearest] == i
        along = s[nearest[mine] - offset[i]]
        reach = min(END_M, s[-1] / 2)
        inner = [
            piece[int(np.searchsorted(s, reach))],
            piece[int(np.searchsorted(s, s[-1] - reach))],
        ]
        first = _end_of(points[mine][along <= reach], piece[0], inner[0])
        last = _end_of(points[mine][along >= s[-1] - reach], piece[-1], inner[1])
        out.append((first, last))
    return out


def _end_of(near: FloatArray, tip: FloatArray, inner: FloatArray) -> End:
    """The end at ``tip`` (3,): outward is away from ``inner`` (3,), a vertex short of it."""
    flat = np.array([1.0, 1.0, 0.0])
    if len(near) >= 3:
        rel = (near - near.mean(axis=0)) * flat
        direction = np.linalg.svd(rel, full_matrices=False)[2][0] * flat
    else:
        direction = (tip - inner) * flat
    if direction @ ((tip - inner) * flat) < 0:
        direction = -direction
    return End(tip, direction / max(float(np.linalg.norm(direction)), 1e-12))


def _angle(a: FloatArray, b: FloatArray) -> float:
    return float(np.arccos(np.clip(a @ b, -1.0, 1.0)))


def link_cost(exit_end: End, entry_end: End) -> float:
    """Cost of running on from a piece's exit end into another's entry end: the gap in cm
    plus the turning at both ends, squared (in units of ``TURN_SCALE``)."""
    (p, out_p), (q, out_q) = exit_end, entry_end
    gap = (q - p) * np.array([1.0, 1.0, 0.0])
    length = float(np.linalg.norm(gap))
    if length > MAX_GAP_M:
        return np.inf
    if length < 1e-6:
        turns = [_angle(out_p, -out_q)]
    else:
        d = gap / length
        turns = [_angle(out_p, d), _angle(d, -out_q)]
    if max(turns) > MAX_TURN:
        return np.inf
    return length / 0.01 + float(sum((t / TURN_SCALE) ** 2 for t in turns))


State = tuple[int, int, int]  # (pieces visited as a bit mask, last piece, the end it left by)


def link_pieces(strands: list[FloatArray], points: FloatArray) -> list[tuple[int, bool]] | None:
    """The order (piece, reversed) that runs through all pieces most smoothly: the cheapest
    path visiting each once (dynamic programming over subsets), or None if none is finite."""
    n = len(strands)
    cost = _link_costs(piece_ends(strands, points))
    best: dict[State, tuple[float, State | None]] = {
        (1 << i, i, e): (0.0, None) for i, e in itertools.product(range(n), range(2))
    }
    for mask in range(1, 1 << n):
        for i, e in itertools.product(range(n), range(2)):
            if (mask, i, e) in best:
                _extend(best, cost, (mask, i, e))
    finals = [(best[k][0], k) for k in best if k[0] == (1 << n) - 1]
    if not finals:
        return None
    key: State | None = min(finals)[1]
    order: list[tuple[int, bool]] = []
    while key is not None:
        _, i, e = key
        order.append((i, e == 0))  # left by its first point: run backwards
        key = best[key][1]
    return order[::-1]


def _link_costs(ends: list[tuple[End, End]]) -> FloatArray:
    """cost[i, e, j, f]: from piece i leaving by its end e into piece j entering by end f."""
    n = len(ends)
    cost = np.full((n, 2, n, 2), np.inf)
    for i, e, j, f in itertools.product(range(n), range(2), range(n), range(2)):
        if i != j:
            cost[i, e, j, f] = link_cost(ends[i][e], ends[j][f])
    return cost


def _extend(best: dict[State, tuple[float, State | None]], cost: FloatArray, key: State) -> None:
    """Relax every link out of ``key``: the next piece, entered at one end, left by the other."""
    mask, i, e = key
    here = best[key][0]
    for j, f in itertools.product(range(cost.shape[2]), range(2)):
        if mask >> j & 1 or not np.isfinite(cost[i, e, j, f]):
            continue
        after = (mask | 1 << j, j, 1 - f)
        total = here + cost[i, e, j, f]
        if total < best.get(after, (np.inf, None))[0]:
            best[after] = (total, key)


def linked_path(strands: list[FloatArray], order: list[tuple[int, bool]]) -> FloatArray:
    """One polyline (L, 3) through the pieces in ``order``, straight links between them."""
    parts: list[FloatArray] = []
    for i, backwards in order:
        piece = strands[i][::-1] if backwards else strands[i]
        if parts:
            p, q = parts[-1][-1], piece[0]
            steps = max(int(np.linalg.norm(q - p) / BRIDGE_STEP_M), 1)
            t = np.linspace(0.0, 1.0, steps + 1)[1:-1, None]
            parts.append(p + t * (q - p))
        parts.append(piece)
    return np.vstack(parts)


CUT_M = 0.015  # the tree is cut this far around a crossing
HAIRPIN = np.radians(130.0)  # a piece turning this much within HAIRPIN_M either side of a
HAIRPIN_M = 0.02  # vertex joins two strands lying side by side: it is split there


def split_hairpins(strands: list[FloatArray]) -> list[FloatArray]:
    """Pieces split where they turn back on themselves: the spanning tree joined the ends of
    two strands that lie side by side (a rope cannot turn about so short a radius)."""
    from scipy.ndimage import uniform_filter1d

    out = []
    todo = list(strands)
    while todo:
        piece = todo.pop()
        smooth = uniform_filter1d(piece, 3, axis=0, mode="nearest") if len(piece) > 3 else piece
        s = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(smooth, axis=0), axis=1))])
        turns = np.zeros(len(piece))
        for k in range(len(piece)):
            before = int(np.searchsorted(s, s[k] - HAIRPIN_M))
            after = min(int(np.searchsorted(s, s[k] + HAIRPIN_M)), len(piece) - 1)
            if s[k] - s[before] < 0.5 * HAIRPIN_M or s[after] - s[k] < 0.5 * HAIRPIN_M:
                continue
            a, b = smooth[k] - smooth[before], smooth[after] - smooth[k]
            cos = a[:2] @ b[:2] / max(float(np.linalg.norm(a[:2]) * np.linalg.norm(b[:2])), 1e-12)
            turns[k] = np.arccos(np.clip(cos, -1.0, 1.0))
        k = int(np.argmax(turns))
        if turns[k] < HAIRPIN:
            out.append(piece)
            continue
        todo += [p for p in (piece[:k], piece[k + 1 :]) if len(p) >= 2]
    return out


def crossing_path(points: FloatArray, voxel: float) -> FloatArray | None:
    """The rope's path (L, 3) through its crossings, or None when its skeleton has none (or
    its pieces cannot be linked)."""
    tree = skeleton(points, voxel)
    if not tree.junctions:
        return None
    strands = split_hairpins(pieces(tree, CUT_M))
    if len(strands) < 2 or len(strands) > 10:
        return None
    order = link_pieces(strands, points)
    return None if order is None else linked_path(strands, order)
