"""What several tests read, made once per test run and shared by the tests of every xdist worker.

Each item is a folder named by its key under ``shared/`` in the run's base temporary folder (the
one all workers' folders are in; without xdist, the session's own). The first test to ask for
a key makes it while holding the key's file lock; a test of another worker asking meanwhile waits
for the lock, then reads what was made. Nothing outlives the test run, so a key needs to say
only what is made, not from which version of the code: every run starts empty.

A shared item is read, never changed: a test that needs to change one copies it first.
"""

import fcntl
import os
import pickle
import shutil
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any, TypeVar

import pytest

T = TypeVar("T")

_DONE = ".done"  # in a folder once it is complete


@contextmanager
def _locked(path: Path) -> Iterator[None]:
    fd = os.open(path, os.O_RDWR | os.O_CREAT | os.O_CLOEXEC, 0o644)
    try:
        fcntl.flock(fd, fcntl.LOCK_EX)  # waits for the worker making it, however long
        yield
    finally:
        os.close(fd)  # releases the lock


class Shared:
    """The shared items of one test run (the ``shared`` fixture)."""

    def __init__(self, root: Path) -> None:
        self.root = root
        self._values: dict[str, Any] = {}  # this process's unpickled values

    def folder(self, key: str, make: Callable[[Path], None]) -> Path:
        """The folder of ``key``, filled by ``make(folder)`` if no test has made it yet.

        ``make`` writes into the folder the tests then read, so paths it records stay true. If it
        fails, the folder is removed and the next test asking for ``key`` tries again.
        """
        folder = self.root / key.replace("/", "+")
        if (folder / _DONE).is_file():
            return folder
        with _locked(folder.with_name(folder.name + ".lock")):
            if not (folder / _DONE).is_file():
                shutil.rmtree(folder, ignore_errors=True)
                folder.mkdir()
                try:
                    make(folder)
                except BaseException:
                    shutil.rmtree(folder, ignore_errors=True)
                    raise
                (folder / _DONE).touch()
        return folder

    def value(self, key: str, compute: Callable[[], T]) -> T:
        """``compute()``, computed once per test run and pickled for the other workers."""
        if key not in self._values:

            def make(folder: Path) -> None:
                (folder / "value.pickle").write_bytes(pickle.dumps(compute()))

            path = self.folder(key, make) / "value.pickle"
            self._values[key] = pickle.loads(path.read_bytes())
        value: T = self._values[key]
        return value


def shared_root(factory: pytest.TempPathFactory) -> Path:
    """``shared/`` in the run's base temporary folder: under xdist each worker's basetemp is
    ``<run>/popen-gwN``, and ``<run>`` is shared; alone, the session's basetemp is the run's."""
    base = factory.getbasetemp()
    root = (base.parent if os.environ.get("PYTEST_XDIST_WORKER") else base) / "shared"
    root.mkdir(exist_ok=True)
    return root
