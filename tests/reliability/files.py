"""The workspace of a reliability case: good inputs, corrupt variants of them, odd paths, and a
snapshot that tells whether anything at all changed."""

import hashlib
import json
import os
import shutil
import stat
from collections.abc import Callable
from pathlib import Path
from typing import Any

REPO = Path(__file__).resolve().parents[2]
RECORDING = REPO / "sample_data" / "rope_straighten" / "test_1"  # a ROS 2 bag folder
DEMO_FILES = (
    "demo.json",
    "train.nodes.json",
    "test.nodes.json",
    "tangent.warp.json",
    "tangent.registration.json",
)


def populate(root: Path, demo: Path) -> None:
    """The files `tsreg demo` wrote, and a copy of a shipped ROS 2 recording."""
    for name in DEMO_FILES:
        shutil.copy(demo / name, root / name)
    shutil.copytree(RECORDING, root / "rec")


def variant(root: Path, source: str, name: str, edit: Callable[[Any], None]) -> Path:
    """``root/name``: the JSON of ``root/source`` changed by ``edit`` (in place)."""
    data = json.loads((root / source).read_text())
    edit(data)
    path = root / name
    path.write_text(json.dumps(data))
    return path


def write(root: Path, name: str, content: str | bytes) -> Path:
    path = root / name
    if isinstance(content, bytes):
        path.write_bytes(content)
    else:
        path.write_text(content)
    return path


def snapshot(root: Path) -> dict[str, str]:
    """Every entry under ``root`` (hidden ones included): a regular file's hash, else its type.

    Equal snapshots before and after a failed command: inputs untouched, nothing written,
    no temporary, lock or folder left behind."""
    found = {}
    for path in sorted(root.rglob("*")):
        mode = os.lstat(path).st_mode
        key = str(path.relative_to(root))
        if stat.S_ISREG(mode):
            found[key] = hashlib.sha256(path.read_bytes()).hexdigest()
        else:
            found[key] = stat.filemode(mode)[0]
    return found
