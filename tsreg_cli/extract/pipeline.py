"""`extract`: one pass over a recording, joining the four pieces.

The frame source (:mod:`~tsreg_cli.extract.source`) yields frames and markers in the order they
were logged. Each ``state`` marker takes the last frame of each camera logged before it through
the per-state function (:mod:`~tsreg_cli.extract.state`), which fuses the cameras' points; the
frames between states go through the tracker (:mod:`~tsreg_cli.extract.track`), decoded at
reduced resolution and only when tracking is on: each frame of the first camera is registered
with the latest points of every camera. At the end the markers, the states' nodes and the arms at
each marker are assembled into node sets and the demonstration
(:mod:`~tsreg_cli.extract.assembly`). Each piece gets only the part of the configuration it
needs.
"""

from collections.abc import Callable
from pathlib import Path
from typing import NamedTuple, TypeVar

import numpy as np

from tsreg_cli.arrays import FloatArray
from tsreg_cli.errors import RecordingError
from tsreg_cli.extract.assembly import StateNodes, assemble
from tsreg_cli.extract.cloud import voxel_means
from tsreg_cli.extract.plot import StateView, state_view
from tsreg_cli.extract.points import Seeing, check_colour, tracking_points
from tsreg_cli.extract.reader import open_recording
from tsreg_cli.extract.source import Frame, Images, Mark, frame_label, read_frames
from tsreg_cli.extract.state import Previous, state_nodes
from tsreg_cli.extract.track import Tracker, restart_tracker, track_frame
from tsreg_cli.models.extract_config import ExtractConfig
from tsreg_cli.models.nodes import Demonstration, NodeSet
from tsreg_cli.polyline import arc_length

T = TypeVar("T")
Progress = Callable[[int, int], None]  # (colour frames read, colour frames in the recording)


class Extraction(NamedTuple):
    states: list[NodeSet]
    names: list[str]  # state_<k>, one per state
    demonstration: Demonstration | None
    views: list[StateView]  # what `--plot` draws: each state seen by each camera
    frames: int  # colour frames read, all cameras
    tracked_frames: int  # frames the tracker registered
    paired: int  # colour frames with a depth image within the sync tolerance


class _Gathered(NamedTuple):
    """What the pass has gathered so far."""

    frames: int = 0
    paired: int = 0
    last: tuple[Frame | None, ...] = ()  # each camera's latest colour frame
    seen: tuple[FloatArray | None, ...] = ()  # each camera's latest tracking points
    states: tuple[StateNodes, ...] = ()
    views: tuple[StateView, ...] = ()
    marks: tuple[Mark, ...] = ()
    tracker: Tracker | None = None  # None: tracking is off or no state yet


class _Setup(NamedTuple):
    cfg: ExtractConfig
    seeing: Seeing
    where: str


def extract(
    path: Path, cfg: ExtractConfig, progress: Progress = lambda done, total: None
) -> Extraction:
    """Node sets of every recorded state and, if key frames were marked, the demonstration."""
    with open_recording(path) as rec:
        setup = _Setup(cfg, Seeing.of(cfg), str(rec.path))
        total = sum(rec.count(c.colour) for c in cfg.topics.cameras)
        cameras = len(cfg.topics.cameras)
        gathered = _Gathered(last=(None,) * cameras, seen=(None,) * cameras)
        events = read_frames(rec, cfg.topics, cfg.sync_tolerance_ms, cfg.sync_stamps)
        for event in events:
            if isinstance(event, Mark):
                gathered = _on_mark(setup, gathered, event)
                continue
            gathered = _on_frame(setup, gathered, event)
            if gathered.frames % 10 == 0:
                progress(gathered.frames, max(total, gathered.frames))
        progress(gathered.frames, max(total, gathered.frames))
    return _result(setup, gathered)


def _replaced(items: tuple[T, ...], k: int, value: T) -> tuple[T, ...]:
    return (*items[:k], value, *items[k + 1 :])


def _on_frame(setup: _Setup, gathered: _Gathered, frame: Frame) -> _Gathered:
    last: tuple[Frame | None, ...] = _replaced(gathered.last, frame.camera, frame)
    gathered = gathered._replace(
        frames=gathered.frames + 1, paired=gathered.paired + frame.paired, last=last
    )
    tracker = gathered.tracker
    if tracker is None or not frame.paired:
        return gathered
    tracking = setup.cfg.tracking
    images = frame.images(tracking.pixel_stride)
    check_colour(images, setup.seeing, f"{setup.where}: {frame_label(frame.stamp_ns)}")
    points = tracking_points(images, setup.seeing, tracking.voxel_m)
    seen: tuple[FloatArray | None, ...] = _replaced(gathered.seen, frame.camera, points)
    gathered = gathered._replace(seen=seen)
    if frame.camera != 0:
        return gathered
    if len(seen) > 1:
        points = voxel_means(np.vstack([p for p in seen if p is not None]), tracking.voxel_m)
    return gathered._replace(tracker=track_frame(tracker, points, frame.arms, tracking))


def _state_frames(setup: _Setup, gathered: _Gathered, mark: Mark) -> list[Frame]:
    cameras = setup.cfg.topics.cameras
    for frame, cam in zip(gathered.last, cameras, strict=True):
        if frame is None:
            raise RecordingError(
                f"{setup.where}: state marker at {mark.marker.stamp_ns * 1e-9:.3f} s has no "
                f"colour frame on {cam.colour} before it"
            )
    return [f for f in gathered.last if f is not None]


def _on_mark(setup: _Setup, gathered: _Gathered, mark: Mark) -> _Gathered:
    gathered = gathered._replace(marks=(*gathered.marks, mark))
    if mark.marker.text.strip() != "state":
        return gathered
    cfg, index = setup.cfg, len(gathered.states)
    frames = _state_frames(setup, gathered, mark)
    label = f"{setup.where}: state {index} ({frame_label(frames[0].stamp_ns)})"
    views: list[Images] = [f.images() for f in frames]
    for images in views:
        check_colour(images, setup.seeing, label)
    nodes = state_nodes(
        views, setup.seeing, min_points=cfg.min_pixels, cleanup=cfg.cleanup, curve=cfg.curve,
        flat=cfg.kind == "cloth_edge", previous=_previous(gathered), label=label,
    )  # fmt: skip
    tracker = restart_tracker(gathered.tracker, nodes) if cfg.tracking.enabled else None
    names = [f"state_{index}"] + [f"state_{index}.camera{k}" for k in range(1, len(views))]
    return gathered._replace(
        states=(*gathered.states, StateNodes(frames[0].stamp_ns, nodes)),
        views=(*gathered.views, *(state_view(n, v, nodes) for n, v in zip(names, views,
                                                                          strict=True))),
        tracker=tracker,
    )  # fmt: skip


def _previous(gathered: _Gathered) -> Previous | None:
    if not gathered.states:
        return None
    tracked = gathered.tracker.nodes if gathered.tracker is not None else None
    # The object keeps its length: one state ordered wrong must not mislead the next.
    length = float(np.median([arc_length(s.nodes) for s in gathered.states]))
    return Previous(gathered.states[-1].nodes, tracked, length)


def _result(setup: _Setup, gathered: _Gathered) -> Extraction:
    cfg = setup.cfg
    sets, demo = assemble(gathered.states, gathered.marks, kind=cfg.kind, curve=cfg.curve,
                          topics=cfg.topics, where=setup.where)  # fmt: skip
    tracked = gathered.tracker.registered if gathered.tracker is not None else 0
    names = [f"state_{k}" for k in range(len(sets))]
    return Extraction(sets, names, demo, list(gathered.views), gathered.frames, tracked,
                      gathered.paired)  # fmt: skip
