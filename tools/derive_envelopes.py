"""Derive the LR Mate 200iD/7L's link capsules from the ROS-Industrial description's collision
meshes: writes tsreg_cli/kinematics/link_envelopes.py and the meshes' hull vertices,
tsreg_cli/kinematics/data/lrmate200id7l_hulls.npz (package data: the exact arm-arm distance of
tsreg_cli.kinematics.hull_distance measures them; licence note in data/NOTICE.md).

    .venv/bin/python tools/derive_envelopes.py [--mirror GIT_DIR] [--commit SHA] [--check]

The source is ros-industrial/fanuc (a clone or bare mirror, ``--mirror``), package
fanuc_lrmate200id_support (BSD-3-Clause, Copyright (c) 2012-2015 TU Delft Robotics Institute),
at commit 8fee5e3 unless ``--commit`` says otherwise: urdf/lrmate200id7l_macro.xacro names each
link's collision mesh and gives the joint origins and axes (checked against
tsreg_cli.kinematics.links, whose frames the capsules are in); the meshes are binary STL in the
link frames, metres. Per link (or per piece of a link cut by a plane, the upper arm), the convex
hull's vertices are enclosed by the smallest-volume capsule found
(tsreg_cli.kinematics.capsule_fit); its ends are rounded to 0.1 mm and its radius is the largest
distance of a vertex from the rounded segment, rounded up. ``--check`` re-derives and fails if the
committed files differ.
"""

import argparse
import io
import subprocess
import sys
import xml.etree.ElementTree as ET
from pathlib import Path
from typing import NamedTuple

import numpy as np

from tsreg_cli.arrays import FloatArray
from tsreg_cli.kinematics.capsule_fit import (
    HalfSpace,
    LinkCapsule,
    hull_piece,
    rounded,
    smallest_capsule,
)
from tsreg_cli.kinematics.links import JOINT_AXES, JOINT_ORIGINS

ROOT = Path(__file__).resolve().parents[1]
MODULE = ROOT / "tsreg_cli" / "kinematics" / "link_envelopes.py"
FIXTURE = ROOT / "tsreg_cli" / "kinematics" / "data" / "lrmate200id7l_hulls.npz"
MIRROR = Path("/work/.mirror/ros-industrial+fanuc/repo")
COMMIT = "8fee5e30e535378758ace26dfdffb8ab0403e23c"
PACKAGE = "fanuc_lrmate200id_support"
MACRO = f"{PACKAGE}/urdf/lrmate200id7l_macro.xacro"
DECIMALS = 4
"""Decimals of a metre of the committed numbers, 0.1 mm (radii are rounded up)."""

LINKS = ("base_link", "link_1", "link_2", "link_3", "link_4", "link_5", "link_6")


class Spec(NamedTuple):
    """How a link is enveloped: its name in tsreg and the half-spaces it is cut into."""

    name: str
    pieces: tuple[HalfSpace | None, ...]


# The upper arm's hull is a slab (x about +/-68 mm, y up to +/-113.5 mm): one capsule along it
# needs a 120 mm radius, 52 mm beyond its faces; its two halves either side of the arm's plane
# (y = 0) take 80 mm each. The forearm and the J1 casting cut in two take more volume than whole.
SPECS = (
    Spec("base", (None,)),
    Spec("turret", (None,)),
    Spec("upper arm", (HalfSpace((0.0, 1.0, 0.0), 0.0), HalfSpace((0.0, -1.0, 0.0), 0.0))),
    Spec("elbow", (None,)),
    Spec("forearm", (None,)),
    Spec("wrist", (None,)),
    Spec("flange", (None,)),
)


def git_show(mirror: Path, commit: str, path: str) -> bytes:
    """The bytes of ``path`` at ``commit`` of the git directory ``mirror``."""
    done = subprocess.run(
        ["git", "--git-dir", str(mirror), "show", f"{commit}:{path}"],
        capture_output=True,
        check=True,
    )
    return done.stdout


def read_stl(raw: bytes) -> FloatArray:
    """Binary STL -> (t, 3, 3) triangle vertices (float32 values as float64)."""
    count = int(np.frombuffer(raw, "<u4", 1, 80)[0])
    if len(raw) != 84 + 50 * count:
        raise ValueError(f"not a binary STL of {count} triangles: {len(raw)} bytes")
    record = np.dtype([("normal", "<f4", 3), ("vertices", "<f4", (3, 3)), ("attribute", "<u2")])
    out: FloatArray = np.frombuffer(raw, record, count, 84)["vertices"].astype(np.float64)
    return out


def _numbers(text: str | None) -> list[float]:
    return [float(v) for v in (text or "0 0 0").split()]


def read_macro(xacro: bytes) -> tuple[dict[str, str], FloatArray, FloatArray]:
    """The collision mesh path of each link and the six joints' origins and axes.

    Refuses a collision or joint origin with a rotation or a collision offset: the capsules are
    fitted in the mesh's frame, which must be the link's.
    """
    tree = ET.parse(io.BytesIO(xacro))
    meshes: dict[str, str] = {}
    for link in tree.iter("link"):
        name = link.get("name", "").replace("${prefix}", "")
        collision = link.find("collision")
        if collision is None:
            continue
        origin = collision.find("origin")
        if origin is not None and any(_numbers(origin.get(k)) != [0, 0, 0] for k in ("xyz", "rpy")):
            raise ValueError(f"{name}'s collision mesh is offset from the link frame")
        mesh = collision.find("geometry/mesh")
        assert mesh is not None
        meshes[name] = mesh.get("filename", "").replace(f"package://{PACKAGE}/", f"{PACKAGE}/")
    origins, axes = [], []
    for k in range(1, 7):
        joint = next(j for j in tree.iter("joint") if j.get("name") == f"${{prefix}}joint_{k}")
        origin, axis = joint.find("origin"), joint.find("axis")
        assert origin is not None and axis is not None
        if _numbers(origin.get("rpy")) != [0, 0, 0]:
            raise ValueError(f"joint_{k} has a rotated origin")
        origins.append(_numbers(origin.get("xyz")))
        axes.append(_numbers(axis.get("xyz")))
    return meshes, np.array(origins), np.array(axes)


def hull_vertices(triangles: FloatArray) -> FloatArray:
    """(t, 3, 3) triangles -> (n, 3) the distinct vertices of their convex hull."""
    from scipy.spatial import ConvexHull

    points = np.unique(triangles.reshape(-1, 3), axis=0)
    out: FloatArray = points[np.sort(ConvexHull(points).vertices)]
    return out


def principal_axes(points: FloatArray) -> FloatArray:
    """(n, 3) -> (3, 3) the points' principal directions, the longest first."""
    _, vectors = np.linalg.eigh(np.cov((points - points.mean(axis=0)).T))
    out: FloatArray = vectors.T[::-1]
    return out


def derive(hulls: dict[str, FloatArray]) -> list[LinkCapsule]:
    """The capsules of every link from its hull vertices (link frame, metres)."""
    out = []
    for link, (name, pieces) in enumerate(zip(LINKS, SPECS, strict=True)):
        for piece in pieces.pieces:
            points = hull_piece(hulls[name], piece)
            fit = rounded(smallest_capsule(points, principal_axes(points)), points, DECIMALS)
            start = (float(fit.start[0]), float(fit.start[1]), float(fit.start[2]))
            end = (float(fit.end[0]), float(fit.end[1]), float(fit.end[2]))
            out.append(LinkCapsule(pieces.name, link, start, end, fit.radius, piece))
    return out


def _point(p: tuple[float, ...]) -> str:
    return "(" + ", ".join(f"{v + 0.0:.4f}" for v in p) + ")"


def module_text(capsules: list[LinkCapsule], meshes: dict[str, str], commit: str) -> str:
    """The source of tsreg_cli/kinematics/link_envelopes.py."""
    rows = []
    for c in capsules:
        piece = "None"
        if c.piece is not None:
            piece = f"HalfSpace({_point(c.piece.normal)}, {c.piece.offset:.4f})"
        rows.append(f"    # {meshes[LINKS[c.link]]}")
        rows.append(
            f'    LinkCapsule("{c.name}", {c.link}, {_point(c.start)}, {_point(c.end)}, '
            f"{c.radius:.4f}, {piece}),"
        )
    body = "\n".join(rows)
    title = "The LR Mate 200iD/7L's link capsules, derived from the description's collision meshes."
    return _formatted(f'''"""{title}

Generated by tools/derive_envelopes.py; do not edit, re-run it. Source: ros-industrial/fanuc at
commit {commit[:7]} ({commit}), package {PACKAGE}
(BSD-3-Clause, Copyright (c) 2012-2015 TU Delft Robotics Institute): the collision meshes that
urdf/lrmate200id7l_macro.xacro names. Each capsule contains the convex hull of its link's mesh
(or the hull's part in ``piece``): its radius is the largest distance of a hull vertex from its
segment, rounded up to 0.1 mm. Link frames (tsreg_cli.kinematics.links.link_frames), metres.
"""

from typing import Final

from tsreg_cli.kinematics.capsule_fit import HalfSpace, LinkCapsule

SOURCE: Final = "ros-industrial/fanuc {PACKAGE} (BSD-3-Clause)"
SOURCE_COMMIT: Final = "{commit}"

LINK_CAPSULES: Final = (
{body}
)
"""Every link capsule: name, link (0 base_link .. 6 link_6), segment ends, radius, piece."""
''')


def _formatted(source: str) -> str:
    """``source`` as ruff formats it (the project's style)."""
    done = subprocess.run(
        [sys.executable, "-m", "ruff", "format", "-"],
        input=source.encode(),
        capture_output=True,
        check=False,
    )
    if done.returncode != 0:
        raise RuntimeError(done.stderr.decode())
    return done.stdout.decode()


def fixture_bytes(hulls: dict[str, FloatArray]) -> bytes:
    """The hull vertices of every link as float32 (the STL's own precision), npz."""
    buffer = io.BytesIO()
    arrays = {name: hulls[name].astype(np.float32) for name in LINKS}
    np.savez_compressed(buffer, allow_pickle=False, **arrays)
    return buffer.getvalue()


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--mirror", type=Path, default=MIRROR, help="git directory of the source")
    parser.add_argument("--commit", default=COMMIT)
    parser.add_argument("--check", action="store_true", help="fail if the committed files differ")
    args = parser.parse_args()
    meshes, origins, axes = read_macro(git_show(args.mirror, args.commit, MACRO))
    if not (np.allclose(origins, JOINT_ORIGINS) and np.allclose(axes, JOINT_AXES)):
        print("the description's joints differ from tsreg_cli.kinematics.links", file=sys.stderr)
        return 1
    hulls = {}
    for name in LINKS:
        triangles = read_stl(git_show(args.mirror, args.commit, meshes[name]))
        # float32 exactly as the fixture keeps them
        hulls[name] = hull_vertices(triangles).astype(np.float32).astype(np.float64)
        print(f"{name}: {len(triangles)} triangles, {len(hulls[name])} hull vertices")
    capsules = derive(hulls)
    for c in capsules:
        print(f"  {c.name}: {c.start} - {c.end}, radius {c.radius * 1000:.1f} mm")
    text, fixture = module_text(capsules, meshes, args.commit), fixture_bytes(hulls)
    if args.check:
        same = MODULE.read_text() == text
        stored = np.load(FIXTURE)
        same_fixture = all(np.array_equal(stored[n], hulls[n].astype(np.float32)) for n in LINKS)
        print("up to date" if same and same_fixture else "the committed files differ")
        return 0 if same and same_fixture else 1
    MODULE.write_text(text)
    FIXTURE.parent.mkdir(parents=True, exist_ok=True)
    FIXTURE.write_bytes(fixture)
    print(f"wrote {MODULE.relative_to(ROOT)} and {FIXTURE.relative_to(ROOT)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
