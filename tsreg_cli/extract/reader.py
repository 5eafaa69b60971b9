"""Opening a recording: ROS 1 bags, ROS 2 bag folders and MCAP files through rosbags' AnyReader
(with a typestore for bags that carry no message definitions), non-ROS MCAP through `mcap`.
"""

import base64
import json
import re
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from types import SimpleNamespace
from typing import Any, Protocol

from tsreg_cli.errors import RecordingError


@dataclass(frozen=True)
class RawMessage:
    topic: str
    stamp_ns: int  # log time
    payload: Any  # what ``Recording.decode`` turns into a message


class Recording(Protocol):
    path: Path
    topics: dict[str, str]  # topic -> message type

    def messages(self, topics: list[str]) -> Iterator[RawMessage]: ...

    def decode(self, raw: RawMessage) -> Any: ...

    def count(self, topic: str) -> int: ...


class _RosRecording:
    def __init__(self, path: Path, reader: Any) -> None:
        self.path, self._reader = path, reader
        self.topics = {c.topic: c.msgtype for c in reader.connections}

    def count(self, topic: str) -> int:
        return sum(c.msgcount for c in self._reader.connections if c.topic == topic)

    def messages(self, topics: list[str]) -> Iterator[RawMessage]:
        conns = [c for c in self._reader.connections if c.topic in topics]
        try:
            for conn, stamp, data in self._reader.messages(connections=conns):
                yield RawMessage(conn.topic, int(stamp), (data, conn.msgtype))
        except Exception as exc:  # rosbags raises many types on damaged data
            raise RecordingError(f"{self.path}: cannot read messages: {_why(exc)}") from None

    def decode(self, raw: RawMessage) -> Any:
        data, msgtype = raw.payload
        try:
            return self._reader.deserialize(data, msgtype)
        except Exception as exc:
            raise RecordingError(
                f"{self.path}: cannot decode a {msgtype} message on {raw.topic}: {_why(exc)}"
            ) from None


def _namespace(value: Any) -> Any:
    if isinstance(value, dict):
        return SimpleNamespace(**{k: _namespace(v) for k, v in value.items()})
    if isinstance(value, list):
        return [_namespace(v) for v in value]
    return value


class _JsonMcapRecording:
    """An MCAP file of JSON-encoded messages (e.g. Foxglove schemas); bytes fields are base64."""

    def __init__(self, path: Path, reader: Any) -> None:
        self.path, self._reader = path, reader
        summary = reader.get_summary()
        schemas = summary.schemas if summary else {}
        self.topics = {
            ch.topic: (schemas[ch.schema_id].name if ch.schema_id in schemas else "")
            for ch in (summary.channels.values() if summary else [])
        }

    def count(self, topic: str) -> int:
        summary = self._reader.get_summary()
        if summary is None or summary.statistics is None:
            return 0
        ids = [c.id for c in summary.channels.values() if c.topic == topic]
        return sum(summary.statistics.channel_message_counts.get(i, 0) for i in ids)

    def messages(self, topics: list[str]) -> Iterator[RawMessage]:
        try:
            for _, channel, message in self._reader.iter_messages(topics=topics):
                yield RawMessage(channel.topic, int(message.log_time), message.data)
        except Exception as exc:
            raise RecordingError(f"{self.path}: cannot read messages: {_why(exc)}") from None

    def decode(self, raw: RawMessage) -> Any:
        try:
            data = json.loads(raw.payload)
        except ValueError as exc:
            raise RecordingError(f"{self.path}: {raw.topic}: not JSON: {exc}") from None
        if (
            isinstance(data, dict)
            and isinstance(data.get("data"), str)
            and ("width" in data or "format" in data)
        ):  # RawImage, CompressedImage: bytes as base64
            data["data"] = base64.b64decode(data["data"])
        return _namespace(data)


def _why(exc: BaseException) -> str:
    """The reason in an exception, as one line (library errors nest tuples in their args)."""

    def flat(value: object) -> list[str]:
        if isinstance(value, tuple | list):
            return [t for v in value for t in flat(v)]
        if isinstance(value, BaseException):
            return flat(value.args) or [type(value).__name__]
        return [str(value)]

    text = ": ".join(t for t in flat(exc.args) if t) or type(exc).__name__
    # rosbags formats nested reasons as tuples ("damaged: ('Header could not be read',)")
    text = re.sub(r"\(\s*(['\"])(.*?)\1\s*,?\s*\)", r"\2", text)
    return " ".join(text.split())


def _mcap_profile(path: Path) -> str:
    from mcap.reader import make_reader

    with path.open("rb") as stream:
        header = make_reader(stream).get_header()
        return str(header.profile)


RECORDING_KINDS = "a ROS 1 .bag, a ROS 2 bag folder (with metadata.yaml) or an .mcap file"


def check_recording_path(path: Path) -> None:
    """Refuse, in one line, what cannot be a recording before a reader library sees it (cheap:
    `run` checks every recording so before its first stage)."""
    try:
        exists, is_dir, is_file = path.exists(), path.is_dir(), path.is_file()
    except OSError as exc:  # e.g. a name longer than the file system allows
        raise RecordingError(f"{path}: cannot be opened: {exc.strerror or exc}") from None
    if not exists:
        raise RecordingError(f"{path}: no such recording")
    if is_dir:
        if not (path / "metadata.yaml").is_file():
            what = (
                "an empty folder" if not any(path.iterdir()) else "a folder without metadata.yaml"
            )
            raise RecordingError(f"{path}: {what}, not a ROS 2 bag; expected {RECORDING_KINDS}")
        return
    if is_file and path.suffix == ".db3":
        raise RecordingError(f"{path}: a .db3 file alone is not a ROS 2 bag: give its folder")
    if not is_file or path.suffix not in {".bag", ".mcap"}:
        raise RecordingError(f"{path}: not a recording; expected {RECORDING_KINDS}")


@contextmanager
def open_recording(path: Path) -> Iterator[Recording]:
    """Open any supported recording; every failure is one :class:`RecordingError` line."""
    check_recording_path(path)
    if path.suffix == ".mcap":
        try:
            profile = _mcap_profile(path)
        except Exception as exc:
            raise RecordingError(f"{path}: not a readable MCAP file: {_why(exc)}") from None
        if profile not in {"ros1", "ros2"}:
            from mcap.reader import make_reader

            with path.open("rb") as stream:
                try:
                    recording = _JsonMcapRecording(path, make_reader(stream))
                except Exception as exc:
                    raise RecordingError(f"{path}: not a readable MCAP file: {_why(exc)}") from None
                yield recording
            return
    from rosbags.highlevel import AnyReader
    from rosbags.typesys import Stores, get_typestore

    try:
        reader = AnyReader([path], default_typestore=get_typestore(Stores.ROS2_HUMBLE))
        reader.open()
    except Exception as exc:  # rosbags raises many types on damaged files
        raise RecordingError(f"{path}: not a readable recording: {_why(exc)}") from None
    try:
        yield _RosRecording(path, reader)
    finally:
        reader.close()
