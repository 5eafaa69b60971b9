"""Pipeline runs that several tests read, made once per test run for every xdist worker
(tests/shared.py); a test that reads one is in the run's xdist_group, so one worker makes it."""

import subprocess
import sys
from pathlib import Path
from typing import NamedTuple

import pytest

from tests.shared import Shared

REPO = Path(__file__).resolve().parents[2]
TSREG = Path(sys.executable).with_name("tsreg")
TRAIN = "sample_data/rope_straighten/train.bag"
TEST = "sample_data/rope_straighten/test_2.mcap"

STRAIGHTEN_TEST_2 = pytest.mark.xdist_group("run/rope_straighten/test_2")


class CommandRun(NamedTuple):
    out: Path  # the run folder
    stderr: str
    exit_code: int


def straighten_test_2(shared: Shared) -> CommandRun:
    """`tsreg run` of the straightening pair test_2 from the repository's root with relative
    recording paths (summary.json records them), as README and pipelines.mk show it, into a
    folder named ``rope_straighten/test_2``."""

    def make(folder: Path) -> None:
        out = folder / "rope_straighten" / "test_2"
        run = subprocess.run(
            [str(TSREG), "run", TRAIN, TEST, "--out", str(out)],
            cwd=REPO,
            capture_output=True,
            text=True,
            check=False,
        )
        (folder / "stderr.txt").write_text(run.stderr)
        (folder / "exit_code").write_text(str(run.returncode))

    folder = shared.folder("run/rope_straighten/test_2", make)
    return CommandRun(
        folder / "rope_straighten" / "test_2",
        (folder / "stderr.txt").read_text(),
        int((folder / "exit_code").read_text()),
    )
