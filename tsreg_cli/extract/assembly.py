"""The demonstration from the states' nodes, the operator's markers and the arms at each marker
(pure: no I/O). Key frames between two ``state`` markers form one step (see
:mod:`tsreg_cli.extract.markers`); each takes its arm's pose and gripper at its marker.
"""

from collections.abc import Sequence
from typing import NamedTuple

from tsreg_cli.arrays import FloatArray
from tsreg_cli.errors import RecordingError
from tsreg_cli.extract.arms import Arms
from tsreg_cli.extract.geometry import wpr_deg
from tsreg_cli.extract.markers import KeyMark, parse
from tsreg_cli.extract.source import Mark
from tsreg_cli.models.extract_config import Curve, Topics
from tsreg_cli.models.nodes import Demonstration, KeyFrame, NodeSet, ObjectKind, Step


class StateNodes(NamedTuple):
    stamp_ns: int  # of the state's colour frame
    nodes: FloatArray  # (n, 3) world, metres


class Assembly(NamedTuple):
    states: list[NodeSet]  # one per state marker, in time order
    demonstration: Demonstration | None  # None when no key frames were marked


def assemble(
    states: Sequence[StateNodes],
    marks: Sequence[Mark],
    *,
    kind: ObjectKind,
    curve: Curve,
    topics: Topics,
    where: str,
) -> Assembly:
    """The node sets and, if there are key frames, the demonstration.

    ``states`` are the nodes of the ``state`` markers among ``marks``, in order. A bad marker
    sequence or a key frame with no pose or gripper message before it is an RecordingError that
    starts with ``where`` (the recording).
    """
    state_marks, steps = parse([m.marker for m in marks], f"{where}: {topics.marker}")
    if len(state_marks) != len(states):
        raise ValueError(f"{len(states)} states' nodes for {len(state_marks)} state markers")
    pinned = [i % curve.nodes for i in curve.pinned]
    sets = [
        NodeSet(kind=kind, stamp_ns=s.stamp_ns, pinned=pinned,
                nodes=[(float(x), float(y), float(z)) for x, y, z in s.nodes])
        for s in states
    ]  # fmt: skip
    if not steps:
        return Assembly(sets, None)
    arms = {m.marker.stamp_ns: m.arms for m in marks}
    demo = Demonstration(
        steps=[
            Step(before=sets[step.before], after=sets[step.before + 1],
                 keyframes=[_key_frame(k, arms[k.stamp_ns], topics, where) for k in step.keys])
            for step in steps
        ]
    )  # fmt: skip
    return Assembly(sets, demo)


def _key_frame(mark: KeyMark, arms: Arms, topics: Topics, where: str) -> KeyFrame:
    state = arms.of(mark.arm)
    at = f"at or before {mark.stamp_ns * 1e-9:.3f} s"
    if state.pose is None:
        raise RecordingError(f"{where}: no {getattr(topics, f'{mark.arm}_pose')} message {at}")
    if state.closed is None:
        raise RecordingError(f"{where}: no {getattr(topics, f'{mark.arm}_gripper')} message {at}")
    return KeyFrame(
        arm=mark.arm,
        label=mark.label,
        position=state.pose.position,
        wpr_deg=wpr_deg(state.pose.orientation),
        gripper="closed" if state.closed else "open",
    )
