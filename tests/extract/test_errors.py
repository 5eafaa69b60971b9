"""Bad recordings end in one clear ExtractError line, and the command leaves nothing behind."""

from pathlib import Path
from typing import Any

import numpy as np
import pytest
from typer.testing import CliRunner

from tests.extract.recordings import replace, write, write_tampered
from tsreg_cli.cli import app
from tsreg_cli.errors import ExtractError
from tsreg_cli.extract import extract
from tsreg_cli.models.extract_config import ColourThresholds, ExtractConfig


def _fails(path: Path, match: str, cfg: ExtractConfig = ExtractConfig()) -> None:  # noqa: B008
    with pytest.raises(ExtractError, match=match) as err:
        extract(path, cfg)
    assert "\n" not in str(err.value)


def test_missing_topic_lists_the_topics_there_are(tmp_path: Path) -> None:
    path = write_tampered(tmp_path / "r", lambda k, m: None if k == "camera_info" else m)
    _fails(path, r"/camera/rgb/camera_info \(camera_info\) is not in the recording; it has: .*"
                 r"/camera/rgb/image_color")  # fmt: skip


def test_no_object_pixels_names_the_frame_and_thresholds(tmp_path: Path) -> None:
    path = write(tmp_path / "r", "ros2-mcap")
    cfg = ExtractConfig(colour=ColourThresholds(hue_deg=(100.0, 110.0)))
    _fails(path, r"state 0 \(frame at .* s\): 0 object points .* hue 100-110 deg", cfg)


def test_truncated_file(tmp_path: Path) -> None:
    path = write(tmp_path / "r.bag", "ros1")
    data = path.read_bytes()
    path.write_bytes(data[: len(data) // 2])
    _fails(path, r"r\.bag: ")


def test_not_a_recording(tmp_path: Path) -> None:
    path = tmp_path / "x.mcap"
    path.write_bytes(b"not an mcap file at all")
    _fails(path, r"x\.mcap: not a readable MCAP file")


def test_unknown_encoding(tmp_path: Path) -> None:
    def mutate(key: str, msg: Any) -> Any:
        return replace(msg, encoding="yuv422") if key == "colour" else msg

    _fails(write_tampered(tmp_path / "r", mutate), r"unknown colour encoding 'yuv422'")


def test_camera_info_inconsistent_with_image(tmp_path: Path) -> None:
    def mutate(key: str, msg: Any) -> Any:
        return replace(msg, width=320, height=240) if key == "camera_info" else msg

    _fails(
        write_tampered(tmp_path / "r", mutate),
        r"image is 640 x 480 but the camera info says 320 x 240",
    )


def test_depth_all_zero(tmp_path: Path) -> None:
    def mutate(key: str, msg: Any) -> Any:
        return replace(msg, data=np.zeros_like(msg.data)) if key == "depth" else msg

    _fails(write_tampered(tmp_path / "r", mutate), r"no depth readings \(all zero or NaN\)")


def test_marker_sequence_without_after_state(tmp_path: Path) -> None:
    def mutate(key: str, msg: Any) -> Any:
        if key == "marker" and msg.data == "state":
            return None if _seen.setdefault("state", 0) else _count(msg)
        return msg

    _seen: dict[str, int] = {}

    def _count(msg: Any) -> Any:
        _seen["state"] = 1
        return msg

    path = write_tampered(tmp_path / "r", mutate, name="train")
    _fails(path, r"key frame markers after the last state marker")


def test_unknown_marker_label(tmp_path: Path) -> None:
    def mutate(key: str, msg: Any) -> Any:
        return (
            replace(msg, data="right/wave") if key == "marker" and msg.data == "right/lift" else msg
        )

    _fails(write_tampered(tmp_path / "r", mutate, name="train"), r"marker 'right/wave'")


def test_command_reports_one_line_and_writes_nothing(tmp_path: Path) -> None:
    path = write_tampered(tmp_path / "r", lambda k, m: None if k == "depth" else m)
    out = tmp_path / "out"
    result = CliRunner().invoke(app, ["extract", str(path), "--out", str(out)])
    assert result.exit_code == 2  # a recording without its depth topic: malformed
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("tsreg extract: error: ")
    assert not out.exists() or not any(out.iterdir())
