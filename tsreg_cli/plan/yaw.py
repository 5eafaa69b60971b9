"""The yaw of each key frame: R or R + 180 deg, whichever turns the jaws least.

A parallel gripper looks the same after a half turn about its axis, so at every key frame the
jaws close across (or hold) the object along the same line at R as at R + 180: the warp gives
each frame's R only up to a half turn (a demonstration taught with the least wrist turn flips the
jaws against the object between grasp and place whenever the object turns more than 90 deg
there, and the warp carries that over). Each key frame after the first of an episode (the frames
of one arm in one step) therefore takes the half turn nearest the key frame before it, and an
arm still holding from the previous step goes on from where its wrist is: the twist between
consecutive key frames of a held object is at most 90 deg, and their total the least. On a
U-turned rope whose warp asks R -172 deg at the grasp and 0 deg at the place, the jaws turn
8 deg, not 172.

The first key frame's half turn is chosen per episode: of the two, the reachable one whose first
(free) move turns the jaws within the cell's limit; when both are, the one that winds the wrist
(J6) least over the episode and back to HOME.
"""

from collections.abc import Callable, Iterator
from itertools import groupby
from typing import NamedTuple

import numpy as np

from tsreg_cli.arrays import FloatArray
from tsreg_cli.fanuc.frames import base_to_world, tool_matrix
from tsreg_cli.kinematics.lrmate import from_fanuc
from tsreg_cli.kinematics.poses import pose_matrix, wrap_deg
from tsreg_cli.kinematics.solver import forward
from tsreg_cli.models.cell import Arm, Cell
from tsreg_cli.plan.sequence import Grip, Park, Script, Waypoint

Solve = Callable[[Waypoint, FloatArray], tuple[FloatArray, bool]]
"""(waypoint, seed joints) -> (the joints it is reached with, whether without problems)."""


def jaw_turn(arm: Arm, cell: Cell, joints: FloatArray, wp: Waypoint) -> float:
    """Turn about the tool axis, degrees in (-180, 180], from the TCP at ``joints`` (6,) to
    ``wp``'s orientation."""
    here = base_to_world(cell.arm(arm), forward(joints[None], tool_matrix(cell))[0])
    there = pose_matrix(wp.position, wp.wpr_deg)
    relative = here[:3, :3].T @ there[:3, :3]
    return float(np.degrees(np.arctan2(relative[1, 0], relative[0, 0])))


def _turned(wp: Waypoint, offset: float) -> Waypoint:
    w, p, r = (float(v) for v in wp.wpr_deg)
    return wp._replace(wpr_deg=np.array([w, p, float(wrap_deg(np.array(r + offset)))]))


def nearest_half_turn(wp: Waypoint, previous_r: float) -> Waypoint:
    """``wp`` at R or R + 180, whichever is nearer ``previous_r`` (degrees); R on a tie."""
    step = float(wrap_deg(np.array(float(wp.wpr_deg[2]) - previous_r)))
    return _turned(wp, 180.0) if abs(step) > 90.0 + 1e-9 else wp


def chained(episode: list[Waypoint], offset: float, previous_r: float | None) -> list[Waypoint]:
    """The episode's waypoints turned least from one to the next: the first by ``offset`` (or,
    after ``previous_r``, the half turn nearest it), each later one the half turn nearest the
    one before it."""
    out: list[Waypoint] = []
    for wp in episode:
        if out:
            out.append(nearest_half_turn(wp, float(out[-1].wpr_deg[2])))
        elif previous_r is not None:
            out.append(nearest_half_turn(wp, previous_r))
        else:
            out.append(_turned(wp, offset))
    return out


def _episodes(script: Script) -> Iterator[Script]:
    """The script's items grouped by step."""
    for _, items in groupby(script, key=lambda item: item.step):
        yield list(items)


class Trial(NamedTuple):
    """An episode solved with one yaw offset: whether every waypoint is free of problems, the
    jaws' first (free) turn, degrees, and the wrist's travel: |dJ6| summed over the episode and
    back to HOME's J6, degrees."""

    offset: float
    clean: bool
    first_turn: float
    winding: float


def _trial(
    arm: Arm, cell: Cell, episode: list[Waypoint], offset: float, seed: FloatArray, solve: Solve
) -> Trial:
    home_j6 = float(from_fanuc(np.array(cell.arm(arm).home_deg))[5])
    turned = chained(episode, offset, None)
    first = abs(jaw_turn(arm, cell, seed, turned[0]))
    clean, travel = True, 0.0
    for wp in turned:
        reached, ok = solve(wp, seed)
        travel += abs(float(reached[5] - seed[5]))
        seed, clean = reached, clean and ok
    return Trial(offset, clean, first, travel + abs(float(seed[5]) - home_j6))


def _best(trials: list[Trial], limit: float) -> float:
    """The offset of the clean trial within the turn limit that winds the wrist least (else of
    the clean one, else the one turning the jaws least)."""
    ranked = sorted(
        trials, key=lambda t: (not t.clean, t.first_turn > limit, round(t.winding, 6), t.first_turn)
    )
    return ranked[0].offset


def turned_script(arm: Arm, cell: Cell, script: Script, solve: Solve) -> Script:
    """``script`` with each key frame's R turned by the half turn that moves the wrist least:
    the first of an episode as :func:`_best` chooses, the others least from the one before."""
    seed = from_fanuc(np.array(cell.arm(arm).home_deg))
    park = from_fanuc(np.array(cell.arm(arm).park()))
    limit = cell.tolerances.wrist_twist_deg
    holding, last_r = False, 0.0
    out: Script = []
    for items in _episodes(script):
        wps = [item for item in items if isinstance(item, Waypoint)]
        if wps and not holding:
            trials = [_trial(arm, cell, wps, off, seed, solve) for off in (0.0, 180.0)]
            turns = iter(chained(wps, _best(trials, limit), None))
        else:
            turns = iter(chained(wps, 0.0, last_r))
        for item in items:
            if isinstance(item, Waypoint):
                turned = next(turns)
                seed, _ = solve(turned, seed)
                last_r = float(turned.wpr_deg[2])
                out.append(turned)
                continue
            if isinstance(item, Grip):
                holding = item.close
            elif isinstance(item, Park):
                seed = park
            out.append(item)
    return out
