"""Reading validated files and writing outputs atomically; the only file I/O of the stages.

Every failure becomes an :class:`InputFileError` whose message names the file, the field and
what was expected, one line per problem.
"""

import json
import os
import shutil
import tempfile
import uuid
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any, TypeVar

from pydantic import BaseModel, ValidationError

from tsreg_cli.errors import InputFileError, OutputFileError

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


def _read_data(path: Path) -> Any:
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise InputFileError(f"{path}: no such file") from None
    except IsADirectoryError:
        raise InputFileError(f"{path}: is a directory, expected a file") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise InputFileError(f"{path}: cannot read: {exc}") from None
    if path.suffix.lower() in {".yaml", ".yml"}:
        import yaml  # only YAML files pay for it (12 ms of a command's start-up)

        try:
            return yaml.safe_load(text)
        except yaml.YAMLError as exc:
            raise InputFileError(f"{path}: not valid YAML: {exc}".replace("\n", " ")) from None
    try:
        return json.loads(text)
    except json.JSONDecodeError as exc:
        raise InputFileError(
            f"{path}: not valid JSON: {exc.msg} at line {exc.lineno} column {exc.colno}"
        ) from None


def load_model(path: Path, model: type[M]) -> M:
    """Read a JSON (or YAML, by suffix) file and validate it as ``model``."""
    data = _read_data(path)
    try:
        return model.model_validate(data)
    except ValidationError as err:
        message = describe_validation_error(path, err)
        other = _recognised_as(data, model)
        if other:
            message = f"{path}: this is a {other} file; expected a {model.__name__}\n{message}"
        raise InputFileError(message) from None


def _recognised_as(data: Any, expected: type[BaseModel]) -> str:
    """The name of another tsreg file model ``data`` validates as, or ''."""
    from tsreg_cli.models import FILE_MODELS

    for name, candidate in FILE_MODELS.items():
        if candidate is expected:
            continue
        try:
            candidate.model_validate(data)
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


def write_bytes(path: Path, data: bytes) -> None:
    """Write ``data`` to ``path`` atomically (temporary file in the same folder, then rename)."""
    tmp = path.parent / f".{path.name}.{uuid.uuid4().hex}.tmp"
    try:
        if path.is_dir():
            raise IsADirectoryError(21, "is a directory")
        path.parent.mkdir(parents=True, exist_ok=True)
        # os.open with 0o666 lets the umask decide the mode, as for any file a command writes
        # (mkstemp would leave every output readable by its owner only).
        fd = os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666)
        with os.fdopen(fd, "wb") as fh:
            fh.write(data)
        os.replace(tmp, path)
    except OSError as exc:
        tmp.unlink(missing_ok=True)
        raise OutputFileError(f"{path}: cannot write: {exc.strerror or exc}") from None
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise


def save_model(path: Path, model: BaseModel) -> None:
    """Write a model as canonical JSON, atomically."""
    write_text(path, dump_model(model))


@contextmanager
def atomic_directory(path: Path) -> Iterator[Path]:
    """Yield a temporary sibling folder; on success its files replace those of ``path``.

    Files already in ``path`` that the block did not write are kept; on any exception nothing in
    ``path`` changes and the temporary folder is removed.
    """
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent))
    try:
        yield tmp
        path.mkdir(parents=True, exist_ok=True)
        for item in sorted(tmp.rglob("*")):
            if item.is_file():
                dest = path / item.relative_to(tmp)
                dest.parent.mkdir(parents=True, exist_ok=True)
                os.replace(item, dest)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
