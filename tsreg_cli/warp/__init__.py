"""Stage 4, `tsreg warp`: training key frames -> test key frames and target shapes.

``steps`` warps a demonstration step by step (registering each step with
:mod:`tsreg_cli.registration`); ``target`` chooses the tangent target's anchor and integrates
the warped angles; ``keyframes`` moves each arm's key frames; ``reach`` gives the figures a person
checks first; ``plot`` draws a warp (imported on its own: it needs matplotlib). The file is
:mod:`tsreg_cli.models.warp`, the command :mod:`tsreg_cli.commands.warp`.
"""

from tsreg_cli.warp.keyframes import (
    ArmMotion,
    arm_motions,
    cartesian_keyframes,
    moved_step,
    tangent_keyframes,
)
from tsreg_cli.warp.reach import (
    ArmReach,
    StepFigures,
    step_figures,
    warp_summary,
)
from tsreg_cli.warp.steps import (
    StepWarp,
    cartesian_target,
    flipped,
    nearest_node,
    numbered_like,
    test_grasp_node,
    warp_demonstration,
    warp_step,
)
from tsreg_cli.warp.target import AnchorRule, anchor_position, choose_anchor, tangent_target

__all__ = [
    "AnchorRule",
    "ArmMotion",
    "ArmReach",
    "StepFigures",
    "StepWarp",
    "anchor_position",
    "arm_motions",
    "cartesian_keyframes",
    "cartesian_target",
    "choose_anchor",
    "flipped",
    "moved_step",
    "nearest_node",
    "numbered_like",
    "step_figures",
    "tangent_keyframes",
    "tangent_target",
    "test_grasp_node",
    "warp_demonstration",
    "warp_step",
    "warp_summary",
]
