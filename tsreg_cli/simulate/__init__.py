"""Stage 6, `tsreg simulate`: FANUC programs played back against the object, and the verdict.

``interpreter`` runs both programs as the two controllers would (motions, I/O, frames, timeouts,
the hand-shake between them, registers, IF, CALL), one instruction at a time, with
``registers`` doing the R[] and PR[] arithmetic; ``motion`` samples every motion and
checks reach, joint limits and speeds, the table and the workspace box, the wrist's twist and
blended corners; ``collision`` the two arms' links, wrists and grippers against each other and
the table; ``rope`` is the quasi-static rope or cloth edge, ``scene`` that object taken, moved
and released by the grippers; ``playback`` walks the samples in time with the object and
``verdict`` judges what it saw against the plan's goal: :func:`play_back` is the one route from
programs to a verdict, used by `tsreg plan`'s gate, `tsreg simulate` and `tsreg run`.
``plot`` draws a playback (imported on its own: it needs matplotlib). The report is
:mod:`tsreg_cli.models.report`, the command :mod:`tsreg_cli.commands.simulate`.
"""

from tsreg_cli.simulate.collision import Collisions, collisions, segment_distance
from tsreg_cli.simulate.interpreter import (
    ArmContext,
    ArmState,
    ArmTrace,
    GripEvent,
    Segment,
    Step,
    arm_context,
    execute,
    run_programs,
    start_state,
)
from tsreg_cli.simulate.motion import ArmSamples, Finding, Mount, mount, sample_arm, sample_segment
from tsreg_cli.simulate.playback import Frame, Playback, play_back
from tsreg_cli.simulate.rope import (
    RopeParams,
    RopeState,
    demanded_ratio,
    rest_lengths,
    rope_state,
    settle,
    step,
)
from tsreg_cli.simulate.scene import (
    ObjectModel,
    Scene,
    close_gripper,
    follow,
    object_model,
    open_gripper,
    start_scene,
)
from tsreg_cli.simulate.verdict import Goal, grasp_findings, judged, shape_finding

__all__ = [
    "ArmContext",
    "ArmSamples",
    "ArmState",
    "ArmTrace",
    "Collisions",
    "Finding",
    "Frame",
    "Goal",
    "GripEvent",
    "Mount",
    "ObjectModel",
    "Playback",
    "RopeParams",
    "RopeState",
    "Scene",
    "Segment",
    "Step",
    "arm_context",
    "close_gripper",
    "collisions",
    "demanded_ratio",
    "execute",
    "follow",
    "grasp_findings",
    "judged",
    "mount",
    "object_model",
    "open_gripper",
    "play_back",
    "rest_lengths",
    "rope_state",
    "run_programs",
    "sample_arm",
    "sample_segment",
    "segment_distance",
    "settle",
    "shape_finding",
    "start_scene",
    "start_state",
    "step",
]
