"""`tsreg extract --inspect`: what a recording holds, so that its config can be written.

One pass over every message: each topic's type, count and rate; each image topic's encoding,
size and frame; the camera infos and the transforms; the time offsets between every colour and
depth stream (by header stamp and by log time) and how many colour images a depth image within
the tolerance pairs; the operator's markers and whether they form steps.
"""

from collections import defaultdict
from typing import Any, NamedTuple

import numpy as np

from tsreg_cli.errors import ExtractError, RecordingError
from tsreg_cli.extract.geometry import intrinsics, transforms
from tsreg_cli.extract.images import (
    COLOUR,
    DEPTH,
    frame_id,
    header_stamp,
    image_size,
    is_compressed,
)
from tsreg_cli.extract.markers import Marker, parse
from tsreg_cli.extract.reader import RawMessage, Recording
from tsreg_cli.extract.source import IMAGE_TYPES, TYPES
from tsreg_cli.models.extract_config import ExtractConfig

TRANSFORM_TYPES = TYPES["tf"]


class TopicInfo(NamedTuple):
    topic: str
    msgtype: str
    messages: int
    rate_hz: float  # from the log times; 0 with fewer than two messages
    detail: str  # images: encoding, size, frame; camera info: size, focal length, lens


class Offsets(NamedTuple):
    """Depth minus colour time (ms) of each colour image's nearest depth image."""

    median_ms: float
    low_ms: float
    high_ms: float
    within: int  # colour images with a depth image within the tolerance


class PairInfo(NamedTuple):
    colour: str
    depth: str
    colours: int
    header: Offsets | None  # None: the images carry no header stamps
    log: Offsets


class Inspection(NamedTuple):
    path: str
    duration_s: float
    topics: list[TopicInfo]
    pairs: list[PairInfo]
    transforms: list[str]  # parent -> child
    markers: list[tuple[float, str]]  # (s from the start, text)
    steps: str  # what the markers form, or why they do not
    tolerance_ms: float


class _Seen(NamedTuple):
    stamps: dict[str, list[int]]  # topic -> log times
    headers: dict[str, list[int]]  # image topic -> header stamps (0: none)
    first: dict[str, Any]  # topic -> its first decoded message
    edges: dict[str, str]  # child -> parent
    markers: list[Marker]


def inspect_recording(rec: Recording, cfg: ExtractConfig) -> Inspection:
    """What ``rec`` holds; the config gives the marker topic and the sync tolerance."""
    seen = _read(rec, cfg.topics.marker)
    start = min((t[0] for t in seen.stamps.values() if t), default=0)
    end = max((t[-1] for t in seen.stamps.values() if t), default=0)
    topics = [_topic(rec, topic, seen) for topic in sorted(rec.topics)]
    colours = [t for t in sorted(seen.headers) if _role(seen.first[t]) == "colour"]
    depths = [t for t in sorted(seen.headers) if _role(seen.first[t]) == "depth"]
    tolerance = int(cfg.sync_tolerance_ms * 1e6)
    pairs = [_pair(c, d, seen, tolerance) for c in colours for d in _partners(c, depths, seen)]
    ordered = sorted(seen.markers, key=lambda m: m.stamp_ns)
    try:
        states, steps = parse(ordered, f"{rec.path}: {cfg.topics.marker}")
        formed = f"{len(states)} state(s), {len(steps)} step(s)"
    except ExtractError as exc:
        formed = f"they do not form steps: {exc}"
    return Inspection(
        str(rec.path), (end - start) * 1e-9, topics, pairs,
        sorted(f"{p} -> {c}" for c, p in seen.edges.items()),
        [((m.stamp_ns - start) * 1e-9, m.text) for m in ordered], formed, cfg.sync_tolerance_ms,
    )  # fmt: skip


def _read(rec: Recording, marker_topic: str) -> _Seen:
    seen = _Seen(defaultdict(list), defaultdict(list), {}, {}, [])
    for raw in rec.messages(list(rec.topics)):
        seen.stamps[raw.topic].append(raw.stamp_ns)
        msgtype = rec.topics[raw.topic]
        if msgtype in IMAGE_TYPES:
            msg = rec.decode(raw)
            seen.headers[raw.topic].append(header_stamp(msg))
        elif raw.topic == marker_topic:
            msg = rec.decode(raw)
            seen.markers.append(Marker(raw.stamp_ns, str(getattr(msg, "data", ""))))
        elif msgtype in TRANSFORM_TYPES:
            msg = rec.decode(raw)
            seen.edges.update(_edges(rec, raw, msg))
        elif raw.topic not in seen.first:
            msg = rec.decode(raw)
        else:
            continue
        seen.first.setdefault(raw.topic, msg)
    return seen


def _edges(rec: Recording, raw: RawMessage, msg: Any) -> dict[str, str]:
    try:
        return {child: parent for child, (parent, _) in transforms(msg).items()}
    except (ValueError, AttributeError) as exc:
        raise RecordingError(f"{rec.path}: {raw.topic}: {exc}") from None


def _role(msg: Any) -> str:
    """colour, depth or '' (an image this tool does not read)."""
    if is_compressed(msg):
        return "depth" if "compressedDepth" in str(msg.format) else "colour"
    encoding = str(getattr(msg, "encoding", ""))
    return "colour" if encoding in COLOUR else "depth" if encoding in DEPTH else ""


def _topic(rec: Recording, topic: str, seen: _Seen) -> TopicInfo:
    stamps = seen.stamps.get(topic, [])
    rate = (len(stamps) - 1) / ((stamps[-1] - stamps[0]) * 1e-9) if len(stamps) > 1 and \
        stamps[-1] > stamps[0] else 0.0  # fmt: skip
    msg = seen.first.get(topic)
    return TopicInfo(topic, rec.topics[topic], len(stamps), rate, _detail(msg, rec, topic))


def _detail(msg: Any, rec: Recording, topic: str) -> str:
    if msg is None:
        return ""
    frame = frame_id(msg)
    where = f"{rec.path}: {topic}"
    if hasattr(msg, "encoding") or is_compressed(msg):
        kind = str(msg.format) if is_compressed(msg) else str(msg.encoding)
        width, height = image_size(msg, where)
        return f"{kind}, {width} x {height}, frame {frame or '(none)'}"
    if hasattr(msg, "k") or hasattr(msg, "K"):
        cam = intrinsics(msg, where)
        model = str(getattr(msg, "distortion_model", "") or "")
        lens = f"{model} distortion" if cam.distortion else "no distortion"
        return f"{cam.width} x {cam.height}, fx {cam.fx:g}, fy {cam.fy:g}, {lens}"
    return ""


def _partners(colour: str, depths: list[str], seen: _Seen) -> list[str]:
    """The depth topics in the colour's frame (registered depth), or all when none is."""
    same = [d for d in depths if frame_id(seen.first[d]) == frame_id(seen.first[colour])]
    return same or depths


def _pair(colour: str, depth: str, seen: _Seen, tolerance: int) -> PairInfo:
    headers = seen.headers
    by_header = None
    if all(headers[colour]) and all(headers[depth]):
        by_header = _offsets(headers[colour], headers[depth], tolerance)
    log = _offsets(seen.stamps[colour], seen.stamps[depth], tolerance)
    return PairInfo(colour, depth, len(seen.stamps[colour]), by_header, log)


def _offsets(colours: list[int], depths: list[int], tolerance: int) -> Offsets:
    c, d = np.array(colours, dtype=np.int64), np.sort(np.array(depths, dtype=np.int64))
    right = np.clip(np.searchsorted(d, c), 0, len(d) - 1)
    left = np.clip(right - 1, 0, len(d) - 1)
    nearest = np.where(np.abs(d[left] - c) < np.abs(d[right] - c), d[left], d[right])
    gap = (nearest - c) * 1e-6
    return Offsets(float(np.median(gap)), float(gap.min()), float(gap.max()),
                   int(np.sum(np.abs(gap) <= tolerance * 1e-6)))  # fmt: skip


def report(ins: Inspection) -> list[str]:
    """The inspection as lines of text."""
    lines = [f"{ins.path}: {ins.duration_s:.1f} s, {len(ins.topics)} topics"]
    width = max((len(t.topic) for t in ins.topics), default=0)
    for t in ins.topics:
        extra = f"  {t.detail}" if t.detail else ""
        rate = f"{t.rate_hz:.1f} Hz" if t.messages > 1 else "once"
        lines.append(f"  {t.topic:{width}s}  {t.msgtype}  {t.messages} msgs  {rate}{extra}")
    lines.append(
        f"colour/depth pairs (depth minus colour, nearest; within {ins.tolerance_ms:g} ms):"
    )
    for p in ins.pairs:
        lines.append(f"  {p.colour} + {p.depth}:")
        for name, off in (("header stamps", p.header), ("log times", p.log)):
            if off is None:
                lines.append(f"    {name}: none in the images")
                continue
            lines.append(
                f"    {name}: median {off.median_ms:+.1f} ms (from {off.low_ms:+.1f} to "
                f"{off.high_ms:+.1f}), {off.within} of {p.colours} colour images pair"
            )
    if not ins.pairs:
        lines.append("  none: no colour and depth image topics")
    lines.append(f"transforms: {', '.join(ins.transforms) or 'none'}")
    lines.append(f"markers: {len(ins.markers)}, {ins.steps}")
    lines += [f"  {t:8.3f} s  {text}" for t, text in ins.markers]
    return lines
