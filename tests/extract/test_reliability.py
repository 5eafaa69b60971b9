"""Bad recordings and bad extract configs: one line naming the file and what was expected,
the exit code docs/errors.md gives, no traceback, nothing written."""

from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from typer.testing import CliRunner

from tests.extract.recordings import write, write_tampered
from tsreg_cli.cli import app

Case = Callable[[Path], tuple[Path, Path | None]]  # tmp -> (recording, config or None)


def _folder_without_metadata(tmp: Path) -> tuple[Path, Path | None]:
    bag = write(tmp / "bag", "ros2-sqlite3")
    (bag / "metadata.yaml").unlink()
    return bag, None


def _empty_folder(tmp: Path) -> tuple[Path, Path | None]:
    (tmp / "empty").mkdir()
    return tmp / "empty", None


def _json_file(tmp: Path) -> tuple[Path, Path | None]:
    (tmp / "nodes.json").write_text('{"kind": "rope"}')
    return tmp / "nodes.json", None


def _long_name(tmp: Path) -> tuple[Path, Path | None]:
    return tmp / ("r" * 300 + ".bag"), None


def _zero_quaternion(tmp: Path) -> tuple[Path, Path | None]:
    def mutate(key: str, msg: Any) -> Any:
        if key == "tf_static":
            q = msg.transforms[0].transform.rotation
            q.x = q.y = q.z = q.w = 0.0
        return msg

    return write_tampered(tmp / "r", mutate), None


def _truncated(tmp: Path) -> tuple[Path, Path | None]:
    path = write(tmp / "r.bag", "ros1")
    data = path.read_bytes()
    path.write_bytes(data[: len(data) * 2 // 3])
    return path, None


def _config(text: str, suffix: str = ".yaml") -> Case:
    def case(tmp: Path) -> tuple[Path, Path | None]:
        (tmp / f"extract{suffix}").write_text(text)
        return write(tmp / "r", "ros2-mcap"), tmp / f"extract{suffix}"

    return case


CASES: dict[str, tuple[Case, int, str]] = {
    "ros2 folder without metadata.yaml": (_folder_without_metadata, 2, r"bag: a folder without "
                                          r"metadata\.yaml, not a ROS 2 bag; expected a ROS 1"),
    "empty folder": (_empty_folder, 2, r"empty: an empty folder, not a ROS 2 bag"),
    "json file": (_json_file, 2, r"nodes\.json: not a recording; expected a ROS 1 \.bag"),
    "proc file": (lambda tmp: (Path("/proc/cpuinfo"), None), 2, r"/proc/cpuinfo: not a recording"),
    "300-character name": (_long_name, 2, r"r{300}\.bag: cannot be opened: File name too long"),
    "zero quaternion": (_zero_quaternion, 2, r"/tf_static: transform world -> "
                        r"camera_rgb_optical_frame: quaternion \(0, 0, 0, 0\) is not a rotation"),
    "truncated bag": (_truncated, 2, r"r\.bag: "),
    "voxel 10 m": (_config("cleanup: {voxel_m: 10}"), 2, r"cleanup\.voxel_m: Input should be "
                   r"less than or equal to 0\.01"),
    "1e8 nodes": (_config('{"curve": {"nodes": 1e8}}', ".json"), 2,
                  r"curve\.nodes: Input should be a valid integer"),
    "10^8 nodes": (_config('{"curve": {"nodes": 100000000}}', ".json"), 2,
                   r"curve\.nodes: Input should be less than or equal to 1000"),
    "bins of 10 m": (_config("curve: {bin_m: 10}"), 2, r"curve\.bin_m: Input should be less than"),
    "voxel as coarse as the bins": (_config("cleanup: {voxel_m: 0.01}"), 2,
                                    r"cleanup\.voxel_m 0\.01 m must be finer than curve\.bin_m"),
    "reversed region": (_config("region: {x: [0.85, 0.25]}"), 2,
                        r"region\.x: \(0\.85, 0\.25\) is reversed or empty: give \(low, high\)"),
    "reversed depth range": (_config("depth_range_m: [4.0, 0.4]"), 2,
                             r"depth_range_m: \(4, 0\.4\) is reversed or empty"),
}  # fmt: skip


@pytest.mark.parametrize("name", sorted(CASES))
def test_one_line_the_exit_code_and_nothing_written(tmp_path: Path, name: str) -> None:
    case, code, want = CASES[name]
    recording, config = case(tmp_path)
    out = tmp_path / "out"
    args = ["extract", str(recording), "--out", str(out)]
    result = CliRunner().invoke(app, [*args, *(["--config", str(config)] if config else [])])
    assert result.exit_code == code, result.stderr
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("tsreg extract: error: "), result.stderr
    assert "Traceback" not in result.stderr and "('" not in lines[0]
    import re

    assert re.search(want, lines[0]), lines[0]
    assert not out.exists()


def test_a_truncated_bag_names_what_it_could_not_read(tmp_path: Path) -> None:
    recording, _ = _truncated(tmp_path)
    result = CliRunner().invoke(app, ["extract", str(recording), "--out", str(tmp_path / "o")])
    line = result.stderr.strip()
    assert result.exit_code == 2 and ("not a readable recording" in line or "cannot" in line)


def test_bounds_hold_for_every_entry_point(tmp_path: Path) -> None:
    """The same config refused by `extract` is refused by `run` (exit 2, naming the field)."""
    bad = tmp_path / "extract.yaml"
    bad.write_text("region: {y: [0.4, -0.4]}")
    train = write(tmp_path / "train", "ros2-mcap", name="train")
    result = CliRunner().invoke(
        app, ["run", str(train), str(train), "--out", str(tmp_path / "o"), "--config", str(bad)]
    )
    assert result.exit_code == 2
    assert "region.y: (0.4, -0.4) is reversed" in result.stderr
    assert np.all([not (tmp_path / "o").exists()])
