"""Reading validated files and writing outputs atomically; the only file I/O of the stages.

Every failure becomes one line naming the file: an :class:`InputFileError` (exit 2) for an
input that cannot be read or does not validate, with the field and what was expected, one line
per problem; an :class:`OutputFileError` for an output that cannot be written, naming the
output (never its hidden temporary); a :class:`UsageError` for an output that would overwrite
an input. Inputs are validated strictly: a number must be a JSON number (not a string, not a
boolean), a key may appear once per object. The pieces live in :mod:`tsreg_cli.files`.
"""

import json
import os
import shutil
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import TypeVar

from pydantic import BaseModel, ValidationError

from tsreg_cli.errors import InputFileError
from tsreg_cli.files.guard import (
    MARKER,
    MARKER_TEXT,
    check_file,
    check_folder,
    make_parents,
    protect,
    real,
    refuse_inputs,
)
from tsreg_cli.files.install import install
from tsreg_cli.files.locks import output_lock
from tsreg_cli.files.names import (
    check_length,
    os_error,
    remove_stale,
    shown,
    temporary,
    track,
    untrack,
)
from tsreg_cli.files.reading import parse_json, parse_yaml, read_text

__all__ = [
    "MARKER",
    "atomic_directory",
    "atomic_entry",
    "check_writable",
    "describe_validation_error",
    "dump_model",
    "load_model",
    "save_model",
    "write_bytes",
    "write_text",
]

M = TypeVar("M", bound=BaseModel)


def _field_path(loc: tuple[int | str, ...]) -> str:
    out = ""
    for part in loc:
        out += f"[{part}]" if isinstance(part, int) else (f".{part}" if out else str(part))
    return out or "(top level)"


def describe_validation_error(path: Path, err: ValidationError) -> str:
    """One line per problem: ``file: field: what was wrong``."""
    lines = []
    for e in err.errors(include_url=False):
        lines.append(f"{path}: {_field_path(tuple(e['loc']))}: {e['msg']}")
    return "\n".join(lines)


def _json_text(path: Path) -> str:
    """The file's content as checked JSON text (YAML converted), ready for strict validation."""
    text = read_text(path)
    if path.suffix.lower() in {".yaml", ".yml"}:
        # default=str: a YAML date where tsreg expects text is that text
        return json.dumps(parse_yaml(text, path), default=str)
    parse_json(text, path)
    return text


def load_model(path: Path, model: type[M]) -> M:
    """Read a JSON (or YAML, by suffix) file and validate it as ``model``, strictly."""
    protect(path)
    text = _json_text(path)
    try:
        return model.model_validate_json(text, strict=True)
    except ValidationError as err:
        message = describe_validation_error(path, err)
        other = _recognised_as(text, model)
        if other:
            message = f"{path}: this is a {other} file; expected a {model.__name__}\n{message}"
        raise InputFileError(message) from None


def _recognised_as(text: str, expected: type[BaseModel]) -> str:
    """The name of another tsreg file model ``text`` validates as, or ''.

    An empty object names no model: it validates as any whose fields all have defaults (a
    Cell), which says nothing about what the file was meant to be."""
    from tsreg_cli.models import FILE_MODELS

    if json.loads(text) in ({}, None):
        return ""

    for name, candidate in FILE_MODELS.items():
        if candidate is expected:
            continue
        try:
            candidate.model_validate_json(text, strict=True)
        except ValidationError:
            continue
        return name
    return ""


def dump_model(model: BaseModel) -> str:
    """The canonical JSON text of a model: indented, key order of the model, newline at the end."""
    return model.model_dump_json(indent=2) + "\n"


def write_text(path: Path, text: str) -> None:
    """Write ``text`` to ``path`` through a temporary file in the same folder, then rename."""
    write_bytes(path, text.encode("utf-8"))


def _create(path: Path, data: bytes) -> None:
    # os.open with 0o666 lets the umask decide the mode, as for any file a command writes
    # (mkstemp would leave every output readable by its owner only).
    fd = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_EXCL | os.O_CLOEXEC, 0o666)
    with os.fdopen(fd, "wb") as fh:
        fh.write(data)


def check_writable(path: Path) -> None:
    """What :func:`write_bytes` checks before writing: call it for every file of a group
    before writing the first, so that a refused one leaves none of them written."""
    refuse_inputs(path)
    check_file(path)


def write_bytes(path: Path, data: bytes) -> None:
    """Write ``data`` to ``path`` atomically (temporary file in the same folder, then rename).

    A symbolic link is written through; anything but a regular file at ``path`` is refused.
    """
    check_writable(path)
    target = real(path)
    tmp = temporary(target)
    try:
        target.parent.mkdir(parents=True, exist_ok=True)
        if shown(target.parent) == target.parent:  # not inside a folder being built
            remove_stale(target)
        _create(tmp, data)
        install(tmp, target)
    except OSError as exc:
        tmp.unlink(missing_ok=True)
        raise os_error(path, exc) from None
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise


def save_model(path: Path, model: BaseModel) -> None:
    """Write a model as canonical JSON, atomically."""
    write_text(path, dump_model(model))


def _prepare(path: Path) -> Path:
    """The real destination of an output entry, checked, with its folder created."""
    refuse_inputs(path)
    check_length(path)
    target = real(path)
    make_parents(target, path)
    return target


@contextmanager
def _staging(path: Path, target: Path, shown_as: Path) -> Iterator[Path]:
    remove_stale(target)
    tmp = temporary(target)
    try:
        tmp.mkdir()
    except OSError as exc:
        raise os_error(path, exc) from None
    track(tmp, shown_as)
    try:
        yield tmp
    finally:
        untrack(tmp)
        shutil.rmtree(tmp, ignore_errors=True)


@contextmanager
def atomic_directory(path: Path) -> Iterator[Path]:
    """Yield a temporary sibling folder; on success it replaces ``path`` whole, in one rename.

    ``path`` must be absent, empty or a folder tsreg wrote (it holds :data:`MARKER`, which
    the new folder gets too): its old files, including those the block did not write, are
    gone once the new folder is in place. On any exception, or a kill, ``path`` is as it was.
    """
    target = _prepare(path)
    check_folder(path, replaced=True)
    with output_lock(target, path), _staging(path, target, path) as tmp:
        yield tmp
        try:
            _create(tmp / MARKER, MARKER_TEXT.encode())
            install(tmp, target)
        except OSError as exc:
            raise os_error(path, exc) from None


@contextmanager
def atomic_entry(path: Path) -> Iterator[Path]:
    """Yield a private folder; what the block writes at ``folder / path.name`` (a file or a
    folder) then replaces ``path`` in one rename. The rest of ``path``'s folder is kept."""
    target = _prepare(path)
    with output_lock(target, path), _staging(path, target, path.parent) as tmp:
        yield tmp
        if not os.path.lexists(tmp / path.name):
            raise FileNotFoundError(f"{path}: nothing was written to put in place")
        try:
            install(tmp / path.name, target)
        except OSError as exc:
            raise os_error(path, exc) from None
