"""Reading an input file's text, bounded, and parsing it as JSON or YAML, strictly.

Every problem is an :class:`InputFileError` naming the file: not a regular file (a device
such as /dev/zero would be read forever), larger than :data:`MAX_INPUT_BYTES`, not UTF-8,
not valid JSON/YAML, a key given twice in one object, nesting deeper than Python can parse, or
an integer of more than :data:`MAX_INT_DIGITS` digits.
"""

import json
import os
import stat
from pathlib import Path
from typing import Any

from tsreg_cli.errors import InputFileError

MAX_INPUT_BYTES = 256 * 2**20
"""The largest JSON/YAML input read (a 100,000-node NodeSet is about 7 MB)."""

MAX_INT_DIGITS = 30
"""Longer integers are refused: no field needs them (ROS nanoseconds have 19 digits)."""

MAX_YAML_NODES = 10_000_000
"""YAML aliases may repeat a subtree; the expanded document must stay below this many nodes."""

_KINDS = (
    (stat.S_ISDIR, "a directory"),
    (stat.S_ISCHR, "a character device"),
    (stat.S_ISBLK, "a block device"),
    (stat.S_ISSOCK, "a socket"),
    (stat.S_ISFIFO, "a FIFO"),
)


def file_kind(mode: int) -> str:
    """What a non-regular file is, in words (``a character device``)."""
    return next((name for test, name in _KINDS if test(mode)), "not a regular file")


def read_bounded(path: Path, *, limit: int, expected: str, what: str, pipes: bool) -> bytes:
    """The bytes of ``path``, a regular file (or a pipe, when ``pipes``) of at most ``limit``
    bytes; the messages say ``expected <expected>`` of another kind of file and name ``what``
    (``a JSON or YAML file``) when it is too large."""
    try:
        mode = os.stat(path).st_mode
        if not (stat.S_ISREG(mode) or (pipes and stat.S_ISFIFO(mode))):
            raise InputFileError(f"{path}: is {file_kind(mode)}, expected {expected}")
        with open(path, "rb") as fh:
            data = fh.read(limit + 1)
    except FileNotFoundError:
        raise InputFileError(f"{path}: no such file") from None
    except OSError as exc:
        raise InputFileError(f"{path}: cannot read: {exc.strerror or exc}") from None
    if len(data) > limit:
        raise InputFileError(
            f"{path}: larger than {limit // 2**20} MiB, the most tsreg reads of {what}"
        )
    return data


def read_text(path: Path) -> str:
    """The UTF-8 text of ``path``: a regular file or a pipe, at most MAX_INPUT_BYTES."""
    data = read_bounded(
        path, limit=MAX_INPUT_BYTES, expected="a file", what="a JSON or YAML file", pipes=True
    )
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise InputFileError(f"{path}: not UTF-8 text (byte {exc.start})") from None


class _RefusedError(ValueError):
    """A problem the parsers' hooks found; the message is the whole line after the path."""


def _unique_keys(pairs: list[tuple[str, Any]]) -> dict[str, Any]:
    seen: dict[str, Any] = {}
    for key, value in pairs:
        if key in seen:
            raise _RefusedError(f"duplicate key {key!r} in one object (give each key once)")
        seen[key] = value
    return seen


def _bounded_int(text: str) -> int:
    digits = len(text.lstrip("-"))
    if digits > MAX_INT_DIGITS:
        raise _RefusedError(f"an integer of {digits} digits (at most {MAX_INT_DIGITS})")
    return int(text)


def parse_json(text: str, path: Path) -> Any:
    """The JSON value of ``text`` (the contents of ``path``)."""
    try:
        return json.loads(text, object_pairs_hook=_unique_keys, parse_int=_bounded_int)
    except json.JSONDecodeError as exc:
        raise InputFileError(
            f"{path}: not valid JSON: {exc.msg} at line {exc.lineno} column {exc.colno}"
        ) from None
    except _RefusedError as exc:
        raise InputFileError(f"{path}: not valid JSON: {exc}") from None
    except RecursionError:
        raise InputFileError(f"{path}: not valid JSON: nested too deeply") from None


def parse_yaml(text: str, path: Path) -> Any:
    """The YAML value of ``text`` (the contents of ``path``); one document."""
    # PyYAML is imported only by the commands that read YAML (12 ms of a start-up).
    from tsreg_cli.files.yaml_reading import parse_strict_yaml

    return parse_strict_yaml(text, path)
