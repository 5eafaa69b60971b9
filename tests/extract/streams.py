"""In-memory recordings of tiny messages (1 x 1 pixel images) for the frame source tests.

A depth image's one reading is its number in the stream (1, 2, ...), so a test can see which
depth image a frame was paired with.
"""

from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path
from types import SimpleNamespace
from typing import Any

import numpy as np

from tsreg_cli.extract.reader import RawMessage
from tsreg_cli.models.extract_config import Topics

TOPICS = Topics()
CAMERA = TOPICS.cameras[0]
MS = 1_000_000
NS = SimpleNamespace  # a message: its fields as attributes


def camera_info() -> Any:
    return NS(width=1, height=1, k=[500.0, 0.0, 0.0, 0.0, 500.0, 0.0, 0.0, 0.0, 1.0])


def transforms() -> Any:
    tf = NS(header=NS(frame_id="world"), child_frame_id="cam",
            transform=NS(translation=NS(x=0.5, y=0.0, z=0.9),
                         rotation=NS(x=1.0, y=0.0, z=0.0, w=0.0)))  # fmt: skip
    return NS(transforms=[tf])


def header(stamp_ns: int, frame_id: str = "cam") -> Any:
    return NS(frame_id=frame_id, stamp=NS(sec=stamp_ns // 10**9, nanosec=stamp_ns % 10**9))


def colour_image(stamp_ns: int = 1) -> Any:
    return NS(header=header(stamp_ns), width=1, height=1, step=3, encoding="rgb8",
              is_bigendian=0, data=bytes([200, 30, 30]))  # fmt: skip


def depth_image(number: int, stamp_ns: int = 1) -> Any:
    data = np.array([number], "<f4").tobytes()
    return NS(header=header(stamp_ns), width=1, height=1, step=4, encoding="32FC1",
              is_bigendian=0, data=data)  # fmt: skip


def pose(x: float) -> Any:
    return NS(pose=NS(position=NS(x=x, y=0.0, z=0.1), orientation=NS(x=1.0, y=0.0, z=0.0, w=0.0)))


@dataclass
class Stream:
    """A recording (see ``tsreg_cli.extract.reader.Recording``) of the messages in ``log``.

    They are handed out in time order (in the order added at equal stamps); ``read`` lists the
    stamps handed out so far.
    """

    log: list[RawMessage] = field(default_factory=list)
    path: Path = Path("stream.bag")
    topics: dict[str, str] = field(default_factory=dict)  # topic -> message type
    read: list[int] = field(default_factory=list)

    def count(self, topic: str) -> int:
        return sum(m.topic == topic for m in self.log)

    def messages(self, topics: list[str]) -> Iterator[RawMessage]:
        for m in sorted(self.log, key=lambda m: m.stamp_ns):
            if m.topic in topics:
                self.read.append(m.stamp_ns)
                yield m

    def decode(self, raw: RawMessage) -> Any:
        return raw.payload

    def add(self, topic: str, stamp_ns: int, msg: Any) -> None:
        self.log.append(RawMessage(topic, stamp_ns, msg))
        self.topics[topic] = type(msg).__name__


def stream(
    colour_ns: list[int],
    depth_ns: list[int],
    markers: dict[int, str] | None = None,
    headers: tuple[list[int], list[int]] | None = None,
) -> Stream:
    """Camera info and transforms first, then the images and markers logged at the given times
    (by default one ``state`` marker a second after the last image). The images' header stamps
    are ``headers`` (colour, depth), by default their log times.
    """
    rec = Stream()
    start = min([*colour_ns, *depth_ns]) - 10 * MS
    rec.add(CAMERA.camera_info, start, camera_info())
    rec.add(TOPICS.tf_static, start, transforms())
    colour_headers, depth_headers = headers or (colour_ns, depth_ns)
    for t, h in zip(colour_ns, colour_headers, strict=True):
        rec.add(CAMERA.colour, t, colour_image(h))
    for n, (t, h) in enumerate(zip(depth_ns, depth_headers, strict=True), start=1):
        rec.add(CAMERA.depth, t, depth_image(n, h))
    end = max([*colour_ns, *depth_ns]) + 1000 * MS
    for t, text in (markers if markers is not None else {end: "state"}).items():
        rec.add(TOPICS.marker, t, NS(data=text))
    return rec
