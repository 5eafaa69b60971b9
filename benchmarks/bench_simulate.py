"""Playback speed: simulated seconds per wall second for a 60-node rope handled by two arms.

Baseline, measured in the same run: the same playback stepped at a fixed 1 kHz (kinematic
samples every millisecond and the rope updated at every one of them, as a fixed-step simulator
would do). Prints both against real time and their ratio. Both run on one core with one BLAS
thread (benchmarks/results.py ``single_core``).
"""

import os
import sys
import time
from pathlib import Path

os.environ["OMP_NUM_THREADS"] = "1"
os.environ["OPENBLAS_NUM_THREADS"] = "1"

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from benchmarks.results import single_core, verdict, window
from tsreg_cli.fanuc import parse_ls, write_ls
from tsreg_cli.models.cell import Cell
from tsreg_cli.models.nodes import KeyFrame, NodeSet
from tsreg_cli.models.report import PlaybackReport
from tsreg_cli.models.warp import Warp, WarpStep
from tsreg_cli.plan import plan_programs
from tsreg_cli.plan.gate import warp_goal
from tsreg_cli.simulate import play_back

NODES = 60
LENGTH = 0.55
H = 0.005
PULL = 0.05


def _rope() -> NodeSet:
    t = np.linspace(0.0, 1.0, 400)
    xy = np.column_stack([0.55 + 0.07 * np.sin(2 * np.pi * t), -0.22 + 0.44 * t])
    arc = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(xy, axis=0), axis=1))])
    # resample to NODES nodes of equal spacing, then scale to LENGTH
    s = np.linspace(0.0, arc[-1], NODES)
    pts = np.column_stack([np.interp(s, arc, xy[:, 0]), np.interp(s, arc, xy[:, 1])])
    centre = pts.mean(axis=0)
    pts = centre + (pts - centre) * (LENGTH / arc[-1])
    return NodeSet(nodes=[(float(x), float(y), H) for x, y in pts])


def _frames(arm: str, grasp: tuple[float, float], place: tuple[float, float]) -> list[KeyFrame]:
    rows = [
        ("approach", grasp, 0.08, "open"),
        ("grasp", grasp, 0.0, "closed"),
        ("lift", grasp, 0.02, "closed"),
        ("place", place, 0.0, "closed"),
        ("release", place, 0.0, "open"),
        ("retreat", place, 0.08, "open"),
    ]
    return [
        KeyFrame.model_validate(
            {
                "arm": arm,
                "label": label,
                "position": (xy[0], xy[1], H + dz),
                "wpr_deg": (180.0, 0.0, 0.0),
                "gripper": state,
            }
        )
        for label, xy, dz, state in rows
    ]


def scene() -> tuple[Warp, NodeSet]:
    """Step 1: both arms pull the S-shaped rope straight along y; step 2: the right arm alone
    pulls the straight rope 5 cm along its length."""
    rope = _rope()
    nodes = np.array(rope.nodes)
    straight_y = np.linspace(-LENGTH / 2, LENGTH / 2, NODES) * 0.995
    target1 = NodeSet(nodes=[(0.55, float(y), H) for y in straight_y])
    bent = np.array(target1.nodes) - [0.0, PULL, 0.0]
    target2 = NodeSet(nodes=[tuple(map(float, p)) for p in bent])
    step1 = WarpStep(
        before=rope,
        target=target1,
        grasp_nodes={"right": 0, "left": NODES - 1},
        train_grasp_nodes={"right": 0, "left": NODES - 1},
        anchor=0,
        keyframes=_frames("right", tuple(nodes[0, :2]), (0.55, straight_y[0]))
        + _frames("left", tuple(nodes[-1, :2]), (0.55, straight_y[-1])),
        iterations=0,
        converged=True,
    )
    step2 = WarpStep(
        before=target1,
        target=target2,
        grasp_nodes={"right": 0},
        train_grasp_nodes={"right": 0},
        anchor=0,
        keyframes=_frames("right", (0.55, straight_y[0]), (0.55, straight_y[0] - PULL)),
        iterations=0,
        converged=True,
    )
    return Warp(space="tangent", steps=[step1, step2]), rope


def best_rate(fn: object, repeats: int) -> tuple[float, float]:
    """(simulated seconds, best wall seconds) of ``repeats`` calls."""
    walls, simulated = [], 0.0
    for _ in range(repeats):
        start = time.perf_counter()
        report = fn()  # type: ignore[operator]
        walls.append(time.perf_counter() - start)
        simulated = report.duration_s
    return simulated, min(walls)


def main() -> None:
    cell = Cell()
    warp, rope = scene()
    programs = {
        arm: parse_ls(write_ls(p))[0] for arm, p in plan_programs(warp, cell).programs.items()
    }
    goal = warp_goal(warp)

    def ours() -> PlaybackReport:
        return play_back(programs, cell, rope, goal).report

    def fixed_step() -> PlaybackReport:
        return play_back(programs, cell, rope, goal, dt=0.001, lazy=False).report

    with single_core() as threads, window() as load:
        report = ours()
        assert report.verdict == "pass", report.violations
        sim, wall = best_rate(ours, 5)
        sim_b, wall_b = best_rate(fixed_step, 2)
    print(
        f"Playback speed (`benchmarks/bench_simulate.py`): a {NODES}-node rope, two arms, "
        f"{len(warp.steps)} steps, {sim:.1f} s of motion; {threads}. Playback "
        f"{report.verdict}, stretch {report.max_stretch:.2%}, final shape "
        f"{report.final_mean_distance * 1000:.1f} mm from the target.\n"
    )
    print("| playback | speed (x real time) | wall, best (ms) |")
    print("| :--- | ---: | ---: |")
    print(f"| tsreg simulate | {sim / wall:.1f} | {wall * 1000:.0f} |")
    print(f"| fixed step, 1 kHz (the baseline) | {sim_b / wall_b:.1f} | {wall_b * 1000:.0f} |")
    print(f"\nRatio against the fixed step: {(sim / wall) / (sim_b / wall_b):.1f}x. Aim >= 50x "
          f"real time: {verdict(sim / wall >= 50, load[0])}.")  # fmt: skip


if __name__ == "__main__":
    main()
