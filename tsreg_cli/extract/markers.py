"""The operator's key-frame markers: ``state`` records the object at rest; ``<arm>/<label>``
records one arm's key frame. Key frames between two ``state`` markers form one step. A recording
without any key frame observes a test object: it may hold several states (the object after each
executed step, for closed-loop runs).
"""

from dataclasses import dataclass

from tsreg_cli.errors import RecordingError
from tsreg_cli.extract.arms import ARMS

LABELS = ("approach", "grasp", "lift", "place", "release", "retreat")


@dataclass(frozen=True)
class Marker:
    stamp_ns: int
    text: str


@dataclass(frozen=True)
class KeyMark:
    stamp_ns: int
    arm: str
    label: str


@dataclass(frozen=True)
class StepMarks:
    before: int  # index of the state before the step
    keys: tuple[KeyMark, ...]


def parse(markers: list[Marker], where: str) -> tuple[list[int], list[StepMarks]]:
    """State stamps and steps from the markers in time order; a bad sequence is one error line."""
    states: list[int] = []
    steps: list[StepMarks] = []
    current: list[KeyMark] = []
    empty: list[str] = []  # where a state followed a state with no key frames between
    for m in sorted(markers, key=lambda m: m.stamp_ns):
        text = m.text.strip()
        at = f"{where}: marker {text!r} at {m.stamp_ns * 1e-9:.3f} s"
        if text != "state":
            current.append(_key_mark(m.stamp_ns, text, at, bool(states), current))
            continue
        if states and not current:
            empty.append(at)
        if current:
            steps.append(StepMarks(len(states) - 1, tuple(current)))
        states.append(m.stamp_ns)
        current = []
    if empty and (steps or current):
        raise RecordingError(
            f"{empty[0]}: no key frames since the previous state marker, a step needs some"
        )
    _check_complete(where, states, current, steps)
    return states, steps


def _key_mark(stamp_ns: int, text: str, at: str, after_state: bool, step: list[KeyMark]) -> KeyMark:
    """The key frame ``text`` (``<arm>/<label>``) marked at ``at``, checked against its step."""
    arm, _, label = text.partition("/")
    if arm not in ARMS or label not in LABELS:
        raise RecordingError(
            f"{at}: expected 'state' or '<arm>/<label>' with arm in {ARMS}, label in {LABELS}"
        )
    if not after_state:
        raise RecordingError(f"{at}: key frame before the first state marker")
    done = [k.label for k in step if k.arm == arm]
    if label in done or (done and LABELS.index(label) < LABELS.index(done[-1])):
        raise RecordingError(
            f"{at}: out of order for the {arm} arm after {done}, expected order {LABELS}"
        )
    return KeyMark(stamp_ns, arm, label)


def _check_complete(
    where: str, states: list[int], left_over: list[KeyMark], steps: list[StepMarks]
) -> None:
    if left_over:
        raise RecordingError(
            f"{where}: {len(left_over)} key frame markers after the last state marker: the step "
            "has no after state"
        )
    if not states:
        raise RecordingError(f"{where}: no 'state' marker, so no object state to extract")
    for number, step in enumerate(steps, start=1):
        for arm in ARMS:
            labels = [k.label for k in step.keys if k.arm == arm]
            if labels and "grasp" not in labels:
                raise RecordingError(
                    f"{where}: step {number}: the {arm} arm has no grasp key frame"
                )
