"""A rope's skeleton in one frame: the spanning tree of its voxel means, cut into strand pieces
where strands cross.

Seen from above, a rope that crosses itself is an X: the upper strand runs on over the crossing,
the lower one is hidden under it. The spanning tree of the voxel means then branches there (a
junction: three or more arms, each longer than a noise spur). Cutting the tree around every
junction leaves pieces that are single strands; :mod:`tsreg_cli.extract.crossing` links them
back into one rope.
"""

import itertools
from typing import NamedTuple

import numpy as np

from tsreg_cli.arrays import FloatArray, IntArray

SPUR_M = 0.025  # a leaf branch shorter than this is noise on the strand, not an arm
MERGE_M = 0.015  # crossings found this close are one
MIN_PIECE_M = 0.015  # pieces shorter than this (between two near junctions) are dropped
CONTACT_M = 0.016  # two parts of the tree this near each other (horizontally) ...
APART_M = 0.06  # ... and this far apart along it are two strands that cross or touch


class Skeleton(NamedTuple):
    coarse: FloatArray  # (V, 3) voxel means
    edges: IntArray  # (E, 2) the spanning tree's edges (noise spurs removed)
    junctions: list[FloatArray]  # (3,) the centre of each crossing


def _tree(coarse: FloatArray) -> list[set[int]]:
    from scipy.sparse.csgraph import minimum_spanning_tree
    from scipy.spatial.distance import cdist

    mst = minimum_spanning_tree(cdist(coarse, coarse)).tocoo()
    adjacency: list[set[int]] = [set() for _ in range(len(coarse))]
    for a, b in zip(mst.row, mst.col, strict=True):
        adjacency[int(a)].add(int(b))
        adjacency[int(b)].add(int(a))
    return adjacency


def _branch(adjacency: list[set[int]], start: int, first: int) -> list[int]:
    """Nodes from ``start`` through ``first`` on to the next node whose degree is not 2."""
    out, previous, current = [start, first], start, first
    while len(adjacency[current]) == 2:
        previous, current = current, next(n for n in adjacency[current] if n != previous)
        out.append(current)
    return out


def _length(coarse: FloatArray, nodes: list[int]) -> float:
    return float(np.sum(np.linalg.norm(np.diff(coarse[nodes], axis=0), axis=1)))


def _prune(coarse: FloatArray, adjacency: list[set[int]]) -> list[set[int]]:
    """The tree without leaf branches shorter than ``SPUR_M`` that hang off a branching node."""
    while True:
        spurs = []
        for leaf in (i for i, a in enumerate(adjacency) if len(a) == 1):
            nodes = _branch(adjacency, leaf, next(iter(adjacency[leaf])))
            if len(adjacency[nodes[-1]]) >= 3 and _length(coarse, nodes) < SPUR_M:
                spurs.append(nodes[:-1])
        if not spurs:
            return adjacency
        for nodes in spurs[:1]:  # one at a time: removing a spur can turn a fork into a path
            end = nodes[-1]
            for a, b in itertools.pairwise(nodes):
                adjacency[a].discard(b)
                adjacency[b].discard(a)
            joint = next(iter(adjacency[end] - set(nodes)), None)
            if joint is not None:
                adjacency[end].discard(joint)
                adjacency[joint].discard(end)


def _clusters(coarse: FloatArray, adjacency: list[set[int]]) -> list[list[int]]:
    """Branching nodes, grouped when a branch shorter than ``MERGE_M`` joins them."""
    forks = [i for i, a in enumerate(adjacency) if len(a) >= 3]
    group = {f: k for k, f in enumerate(forks)}
    for f in forks:
        for n in adjacency[f]:
            nodes = _branch(adjacency, f, n)
            other = nodes[-1]
            if other in group and _length(coarse, nodes) < MERGE_M:
                old, new = group[other], group[f]
                for key, value in group.items():
                    if value == old:
                        group[key] = new
    return [[f for f in forks if group[f] == g] for g in sorted(set(group.values()))]


RINGS_M = ((0.012, 0.022), (0.022, 0.034))  # annuli (inner, outer radius) arms are counted on
ARM_GAP = np.radians(18.0)  # points on the ring this far apart (angle) are two arms
OPPOSITE = np.radians(45.0)  # an X's arms come in pairs this near opposite


def arms(points_xy: FloatArray, centre: FloatArray, ring: tuple[float, float]) -> FloatArray:
    """Directions (radians) of the strands leaving ``centre`` (2,): the clusters of the points
    (K, 2) on the ring ``inner <= r < outer`` around it."""
    rel = points_xy - centre
    r = np.hypot(rel[:, 0], rel[:, 1])
    on = rel[(r >= ring[0]) & (r < ring[1])]
    if len(on) < 6:
        return np.zeros(0)
    angle = np.sort(np.arctan2(on[:, 1], on[:, 0]))
    gaps = np.diff(np.concatenate([angle, [angle[0] + 2 * np.pi]]))
    cuts = np.flatnonzero(gaps > ARM_GAP)
    if len(cuts) == 0:
        return np.zeros(0)  # a blob all round: no strands to tell apart
    out = []
    for a, b in zip(cuts, np.roll(cuts, -1), strict=True):
        members = angle[(np.arange(a + 1, b + 1 + (len(angle) if b <= a else 0))) % len(angle)]
        out.append(np.angle(np.mean(np.exp(1j * members))))
    return np.array(out)


def is_crossing(directions: FloatArray) -> bool:
    """Four arms in two pairs, each pair nearly opposite: two strands running through."""
    if len(directions) != 4:
        return False
    d = np.sort(directions)
    opposite = [abs(abs(float(np.angle(np.exp(1j * (d[k + 2] - d[k]))))) - np.pi) for k in (0, 1)]
    return bool(max(opposite) < OPPOSITE)


def crossings(points: FloatArray, coarse: FloatArray) -> list[FloatArray]:
    """Where strands cross, (3,) each, merged within MERGE_M: the voxel means ``coarse``
    (V, 3) around which the points (K, 3) leave in four arms (two strands running through),
    and the middles of humps, where a strand lies on another."""
    from scipy.spatial import cKDTree

    tree = cKDTree(points[:, :2])
    found = []
    for c in coarse:
        near = points[tree.query_ball_point(c[:2], RINGS_M[-1][1])][:, :2]
        if any(is_crossing(arms(near, c[:2], ring)) for ring in RINGS_M):
            found.append(c)
    return _merged(found + humps(points))


HUMP_CELL_M = 0.01  # the table plane is divided into cells this wide ...
HUMP_RISE = 1.45  # ... and a cell whose surface is this many times the usual height is a hump
HUMP_CELLS = 2  # cells a hump needs (a strand over another rises along several centimetres)


def humps(points: FloatArray) -> list[FloatArray]:
    """The middles (3,) of the places where the seen surface stands higher than a strand lying
    on the table does: one strand on another. The usual height is the median cell's."""
    from scipy.ndimage import label

    cells = np.floor(points[:, :2] / HUMP_CELL_M).astype(np.int64)
    cells -= cells.min(axis=0)
    shape = tuple(cells.max(axis=0) + 1)
    flat = np.ravel_multi_index((cells[:, 0], cells[:, 1]), shape)
    order = np.argsort(flat)
    keys, starts = np.unique(flat[order], return_index=True)
    heights = np.array([np.median(z) for z in np.split(points[order, 2], starts[1:])])
    high = np.zeros(shape, dtype=bool)
    high.flat[keys[heights > HUMP_RISE * np.median(heights)]] = True
    groups, count = label(high, structure=np.ones((3, 3)))
    out = []
    for g in range(1, count + 1):
        members = np.flatnonzero(groups.ravel() == g)
        if len(members) >= HUMP_CELLS:
            inside = np.isin(flat, members)
            out.append(points[inside].mean(axis=0))
    return out


def skeleton(points: FloatArray, voxel: float) -> Skeleton:
    """The spanning tree of the points' voxel means and where the strands cross."""
    from tsreg_cli.extract.cloud import voxel_means

    coarse = voxel_means(points, voxel)
    if len(coarse) < 3:
        return Skeleton(coarse, np.zeros((0, 2), dtype=np.int64), [])
    adjacency = _tree(coarse)
    edges = np.array([(a, b) for a, nb in enumerate(adjacency) for b in nb if a < b],
                     dtype=np.int64).reshape(-1, 2)  # fmt: skip
    return Skeleton(coarse, edges, crossings(points, coarse))


def _merged(centres: list[FloatArray]) -> list[FloatArray]:
    """Centres closer than ``MERGE_M`` (horizontally) merged into their mean."""
    groups: list[list[FloatArray]] = []
    for c in centres:
        home = next(
            (g for g in groups if np.linalg.norm(np.mean(g, axis=0)[:2] - c[:2]) < MERGE_M), None
        )
        if home is None:
            groups.append([c])
        else:
            home.append(c)
    return [np.mean(g, axis=0) for g in groups]


def _cut(tree: Skeleton, centres: list[FloatArray], cut_m: float) -> list[set[int]]:
    """The tree's adjacency without the nodes within ``cut_m`` (horizontally) of a centre."""
    coarse = tree.coarse
    keep = np.ones(len(coarse), dtype=bool)
    for centre in centres:
        keep &= np.linalg.norm(coarse[:, :2] - centre[:2], axis=1) > cut_m
    adjacency: list[set[int]] = [set() for _ in range(len(coarse))]
    for a, b in tree.edges:
        if keep[a] and keep[b]:
            adjacency[int(a)].add(int(b))
            adjacency[int(b)].add(int(a))
    return adjacency


def pieces(tree: Skeleton, cut_m: float) -> list[FloatArray]:
    """The strands (each (L, 3), voxel means in order) left when the tree is cut within
    ``cut_m`` (horizontally) of every crossing, and again at any branching a piece still has
    (a crossing the geometry did not show); pieces shorter than ``MIN_PIECE_M`` are dropped.
    """
    coarse, centres = tree.coarse, list(tree.junctions)
    for _ in range(4):
        adjacency = _prune(coarse, _cut(tree, centres, cut_m))
        forks = [coarse[c].mean(axis=0) for c in _clusters(coarse, adjacency)]
        if not forks:
            break
        centres += forks
    out = []
    for members in _components(adjacency):
        edges = np.array([(a, b) for a in members for b in adjacency[a] if a < b],
                         dtype=np.int64).reshape(-1, 2)  # fmt: skip
        path = _longest_path(coarse, np.array(sorted(members)), edges)
        if len(path) >= 2 and _length(coarse, path) >= MIN_PIECE_M:
            out.append(coarse[path])
    return out


def _components(adjacency: list[set[int]]) -> list[set[int]]:
    """The connected node sets of at least two nodes."""
    seen: set[int] = set()
    out = []
    for start in range(len(adjacency)):
        if start in seen or not adjacency[start]:
            continue
        members, todo = {start}, [start]
        while todo:
            for n in adjacency[todo.pop()] - members:
                members.add(n)
                todo.append(n)
        seen |= members
        out.append(members)
    return out


def _longest_path(coarse: FloatArray, members: IntArray, edges: IntArray) -> list[int]:
    """The longest path (node indices) through the sub-tree on ``members``."""
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import shortest_path

    if len(members) == 1:
        return [int(members[0])]
    local = {int(m): k for k, m in enumerate(members)}
    inner = [
        (local[int(a)], local[int(b)]) for a, b in edges if int(a) in local and int(b) in local
    ]
    rows, cols = zip(*inner, strict=True)
    weights = np.linalg.norm(coarse[members[list(rows)]] - coarse[members[list(cols)]], axis=1)
    graph = coo_matrix((weights, (rows, cols)), shape=(len(members), len(members)))
    d0 = shortest_path(graph, directed=False, indices=0)
    a = int(np.argmax(np.where(np.isfinite(d0), d0, -1)))
    da, pred = shortest_path(graph, directed=False, indices=a, return_predecessors=True)
    b = int(np.argmax(np.where(np.isfinite(da), da, -1)))
    order = [b]
    while order[-1] != a:
        order.append(int(pred[order[-1]]))
    return [int(members[k]) for k in order[::-1]]
