"""The link capsules enclose the description's collision meshes: every hull vertex lies inside its
link's capsules at any configuration, and a capsule clearance never exceeds the hulls' distance.

The meshes' hull vertices are package data (tsreg_cli/kinematics/data, ROS-Industrial
fanuc_lrmate200id_support, BSD-3-Clause: data/NOTICE.md); the link frames the vertices are moved
by are the tabulated chain's (tests/kinematics/chain.py), independent of tsreg's.
"""

import numpy as np
import pytest

from tests.kinematics.chain import chain_frames, chain_tool0
from tests.kinematics.hulls import hull_distance, hulls_at, link_hulls
from tsreg_cli.arrays import FloatArray
from tsreg_cli.fanuc.frames import base_in_world
from tsreg_cli.kinematics.capsule_fit import (
    Fit,
    HalfSpace,
    containing_radius,
    hull_piece,
    rounded,
    segment_point_distance,
    smallest_capsule,
)
from tsreg_cli.kinematics.link_envelopes import LINK_CAPSULES, SOURCE_COMMIT
from tsreg_cli.kinematics.links import link_capsules, link_frames
from tsreg_cli.kinematics.lrmate import LIMITS_DEG
from tsreg_cli.kinematics.solver import forward
from tsreg_cli.models.cell import Cell
from tsreg_cli.simulate.collision import segment_distance

HULLS = link_hulls()


def _random_joints(rng: np.random.Generator, n: int) -> FloatArray:
    out: FloatArray = rng.uniform(LIMITS_DEG[:, 0], LIMITS_DEG[:, 1], size=(n, 6))
    return out


def test_link_frames_are_the_description_chain() -> None:
    q = _random_joints(np.random.default_rng(3), 40)
    frames = link_frames(q)
    np.testing.assert_allclose(frames[:, 0], np.broadcast_to(np.eye(4), (40, 4, 4)))
    for m in range(len(q)):
        np.testing.assert_allclose(frames[m, 1:], np.array(chain_frames(q[m])), atol=1e-12)
    # tool0 by the chain is the flange that py-opw-kinematics (the planner's solver) reaches
    tool0 = np.array([chain_tool0(row) for row in q])
    np.testing.assert_allclose(forward(q, np.eye(4)), tool0, atol=1e-9)


def test_every_hull_vertex_lies_inside_its_links_capsules() -> None:
    q = _random_joints(np.random.default_rng(20), 150)
    capsules = link_capsules(q)
    links = np.array([c.link for c in LINK_CAPSULES])
    worst = np.full(7, -np.inf)
    for m in range(len(q)):
        for k, vertices in enumerate(hulls_at(HULLS, q[m], np.eye(4))):
            own = np.flatnonzero(links == k)
            start, end = capsules.start[m, own], capsules.end[m, own]
            gap = segment_distance(vertices[:, None], vertices[:, None], start, end)
            excess = np.min(gap - capsules.radius[own], axis=1)  # the nearest of the link's
            worst[k] = max(worst[k], float(excess.max()))
    assert np.all(worst <= 1e-12), worst * 1000


def test_each_capsule_contains_its_piece_of_the_hull_and_the_pieces_cover_it() -> None:
    # a vertex check alone leaves a link cut in two open between its pieces: the piece's corners
    # where the hull's edges cross the plane must be inside too, and so must the hull's faces
    from scipy.spatial import ConvexHull

    rng = np.random.default_rng(8)
    for k, hull in enumerate(HULLS):
        own = [c for c in LINK_CAPSULES if c.link == k]
        assert own, f"link {k} has no capsule"
        for c in own:
            points = hull_piece(hull, c.piece)
            d = segment_point_distance(points, np.array(c.start), np.array(c.end))
            assert d.max() <= c.radius
        faces = hull[ConvexHull(hull).simplices]  # (f, 3, 3) triangles
        weights = rng.dirichlet(np.ones(3), size=len(faces))
        surface = np.einsum("fk,fkj->fj", weights, faces)
        excess = np.min(
            [
                segment_point_distance(surface, np.array(c.start), np.array(c.end)) - c.radius
                for c in own
            ],
            axis=0,
        )
        assert excess.max() <= 0.0
        # every point of the link's bounding box lies in some capsule's half-space
        low, high = hull.min(axis=0), hull.max(axis=0)
        probe = rng.uniform(low, high, size=(2000, 3))
        inside = np.zeros(len(probe), dtype=bool)
        for c in own:
            if c.piece is None:
                inside[:] = True
            else:
                inside |= probe @ np.array(c.piece.normal) <= c.piece.offset
        assert inside.all()


def test_the_numbers_come_from_the_named_description() -> None:
    assert SOURCE_COMMIT.startswith("8fee5e3")
    assert {c.link for c in LINK_CAPSULES} == set(range(7))
    # rounded to 0.1 mm as the generator writes them
    for c in LINK_CAPSULES:
        values = np.array([*c.start, *c.end, c.radius])
        np.testing.assert_allclose(values, np.round(values, 4), atol=1e-12)


def _arm_pair(rng: np.random.Generator) -> tuple[FloatArray, FloatArray]:
    """Joints of the left and right arm turned towards each other (J1 to the middle)."""
    left, right = _random_joints(rng, 1)[0], _random_joints(rng, 1)[0]
    left[0], right[0] = rng.uniform(-120.0, -10.0), rng.uniform(10.0, 120.0)
    left[1:3], right[1:3] = rng.uniform([-30, -30], [100, 120]), rng.uniform([-30, -30], [100, 120])
    return left, right


def test_capsule_clearance_never_exceeds_the_distance_of_the_hulls() -> None:
    # each link pair of two arms at the cell's bases: the capsules enclose the hulls, so their
    # surface distance is at most the hulls' (negative: they may touch); the hull distance is
    # bracketed by GJK, the capsule distance must not exceed its lower end
    cell = Cell()
    bases = base_in_world(cell.left), base_in_world(cell.right)
    rng = np.random.default_rng(11)
    links = np.array([c.link for c in LINK_CAPSULES])
    checked = close = 0
    for _ in range(40):
        joints = _arm_pair(rng)
        caps = [link_capsules(q[None]) for q in joints]
        moved = [
            (c.start[0] @ b[:3, :3].T + b[:3, 3], c.end[0] @ b[:3, :3].T + b[:3, 3])
            for c, b in zip(caps, bases, strict=True)
        ]
        radius = caps[0].radius
        gap = segment_distance(
            moved[0][0][:, None], moved[0][1][:, None], moved[1][0][None], moved[1][1][None]
        )
        gap = gap - radius[:, None] - radius[None, :]
        hulls = [hulls_at(HULLS, q, b) for q, b in zip(joints, bases, strict=True)]
        for i in range(7):
            for j in range(7):
                capsule = float(gap[np.ix_(links == i, links == j)].min())
                if capsule > 0.15:
                    continue  # far apart: nothing to learn, and GJK is slow in Python
                bracket = hull_distance(hulls[0][i], hulls[1][j])
                assert bracket.upper - max(bracket.lower, 0.0) < 1e-8
                assert capsule <= (bracket.lower if bracket.lower > 0.0 else bracket.upper)
                checked += 1
                close += bracket.upper < 0.05
    assert checked >= 40 and close >= 5  # the draw brings links close, some within 50 mm


def test_hull_distance_of_two_cubes() -> None:
    corners = np.array(np.meshgrid([0, 1], [0, 1], [0, 1])).reshape(3, -1).T.astype(float)
    apart = hull_distance(corners, corners + np.array([1.25, 0.5, -0.3]))
    assert apart.lower == pytest.approx(0.25) and apart.upper == pytest.approx(0.25)
    edge = hull_distance(
        corners, corners + np.array([2.0, 2.0, 0.0])
    )  # nearest: two parallel edges
    assert edge.upper == pytest.approx(np.sqrt(2.0))
    overlapping = hull_distance(corners, corners + 0.5)
    assert overlapping.upper == pytest.approx(0.0, abs=1e-12) and overlapping.lower <= 0.0


def test_hull_piece_of_a_cube_is_its_half_with_the_cut_corners() -> None:
    corners = np.array(np.meshgrid([0, 1], [0, 1], [0, 1])).reshape(3, -1).T.astype(float)
    piece = hull_piece(corners, HalfSpace((0.0, 0.0, 1.0), 0.25))
    expected = corners.copy()
    expected[:, 2] = np.minimum(expected[:, 2], 0.25)
    # the four lower corners and the four points where the vertical edges cross z = 0.25; face
    # diagonals add points inside the faces, on the cut
    for p in expected:
        assert np.min(np.linalg.norm(piece - p, axis=1)) < 1e-12
    assert np.all(piece[:, 2] <= 0.25 + 1e-12)
    assert np.all((piece >= -1e-12) & (piece <= 1 + 1e-12))


def test_smallest_capsule_of_a_cylinder_and_its_rounding_stay_conservative() -> None:
    rng = np.random.default_rng(4)
    angle = rng.uniform(0, 2 * np.pi, 400)
    height = rng.uniform(-0.2, 0.2, 400)
    cylinder = np.column_stack([0.05 * np.cos(angle), 0.05 * np.sin(angle), height])
    turn = np.linalg.qr(rng.normal(size=(3, 3)))[0]
    points = cylinder @ turn.T + [0.3, -0.1, 0.2]
    fit = smallest_capsule(points, np.eye(3))
    assert fit.radius == pytest.approx(containing_radius(points, fit.start, fit.end))
    assert 0.05 - 1e-9 <= fit.radius < 0.06  # near the cylinder's own radius
    axis = (fit.end - fit.start) / np.linalg.norm(fit.end - fit.start)
    assert abs(axis @ turn[:, 2]) > 0.99
    coarse = rounded(fit, points, 3)
    assert containing_radius(points, coarse.start, coarse.end) <= coarse.radius
    assert coarse.radius == round(coarse.radius, 3) >= fit.radius
    np.testing.assert_array_equal(coarse.start, np.round(coarse.start, 3))


def test_containing_radius_is_the_farthest_point() -> None:
    fit = Fit(np.zeros(3), np.array([1.0, 0.0, 0.0]), 0.0)
    points = np.array([[0.5, 0.2, 0.0], [-0.3, 0.0, 0.4], [1.0, 0.0, -0.1]])
    assert containing_radius(points, fit.start, fit.end) == pytest.approx(0.5)
