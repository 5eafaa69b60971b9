"""Layers and what the playback cannot model: the folding experiment's part of a run section."""

import numpy as np

from tsreg_cli.pipeline import RunData
from tsreg_cli.pipeline.folder import ordered_spaces
from tsreg_cli.tangent.spatial import LAYER_LENGTH, layered_length


def layered(run: RunData) -> bool:
    """Whether the run's training lays the object on itself (a fold): its last after-state, or
    else its first space's last target, is layered over :data:`LAYER_LENGTH`."""
    if run.demonstration is not None:
        nodes = np.asarray(run.demonstration.steps[-1].after.nodes)
    else:
        nodes = np.asarray(next(iter(ordered_spaces(run).values())).warp.steps[-1].target.nodes)
    return layered_length(nodes) > LAYER_LENGTH


def layers_table(run: RunData) -> str:
    """Per space: how much of the object the training, the target and the playback lay on
    itself, and how high the target's highest node lies (a top layer one thickness up)."""
    train = (
        layered_length(np.asarray(run.demonstration.steps[-1].after.nodes))
        if run.demonstration is not None
        else float("nan")
    )
    lines = [
        "| space | training layered (cm) | target layered (cm) | played back layered (cm) | "
        "target height range (mm) |",
        "| :--- | ---: | ---: | ---: | ---: |",
    ]
    for space, data in ordered_spaces(run).items():
        target = np.asarray(data.warp.steps[-1].target.nodes)
        final = data.playback.final_layered_length if data.playback is not None else float("nan")
        lines.append(
            f"| {space} | {train * 100:.1f} | {layered_length(target) * 100:.1f} | "
            f"{final * 100:.1f} | {np.ptp(target[:, 2]) * 1000:.1f} |"
        )
    return "\n".join(lines) + "\n"


def limitations_lines(run: RunData) -> list[str]:
    """Markdown bullets: what each space's playback says it cannot model."""
    lines: list[str] = []
    for space, data in ordered_spaces(run).items():
        if data.playback is None or not data.playback.limitations:
            continue
        lines.append(f"- {space}:")
        lines += [f"  - {text}" for text in data.playback.limitations]
    return lines
