"""`tsreg extract --inspect`: what a user needs to write a config, read off the recording."""

import re
from pathlib import Path

from typer.testing import CliRunner

from tests.extract.seeded import recording
from tests.shared import Shared
from tsreg_cli.cli import app
from tsreg_cli.extract.inspect import inspect_recording, report
from tsreg_cli.extract.reader import open_recording
from tsreg_cli.models.extract_config import ExtractConfig


def test_inspect_reports_topics_encodings_offsets_and_markers(shared: Shared) -> None:
    path, _ = recording(shared, "timing/stamp-offset", 11)  # 21 ms stamped, 37 ms logged
    before = sorted(path.parent.rglob("*"))
    result = CliRunner().invoke(app, ["extract", "--inspect", str(path)])
    assert result.exit_code == 0, result.stderr
    text = result.stdout
    assert re.search(r"/camera/rgb/image_color +sensor_msgs/msg/Image +3 msgs +10\.0 Hz +rgb8, "
                     r"640 x 480, frame camera_rgb_optical_frame", text)  # fmt: skip
    assert "/camera/depth_registered/image_raw  sensor_msgs/msg/Image  3 msgs" in text
    assert "640 x 480, fx 525, fy 525, no distortion" in text
    assert "header stamps: median +21.0 ms (from +21.0 to +21.0), 3 of 3 colour images pair" in text
    assert "log times: median +37.0 ms (from +37.0 to +37.0), 3 of 3 colour images pair" in text
    assert "transforms: world -> camera_rgb_optical_frame" in text
    assert "markers: 1, 1 state(s), 0 step(s)" in text
    assert sorted(path.parent.rglob("*")) == before  # nothing written


def test_inspect_sees_compressed_images_a_lens_and_tf(shared: Shared) -> None:
    for key in ("encoding/jpeg", "lens/plumb-bob", "tf/tf-chain"):
        path, _ = recording(shared, key, 11)
        with open_recording(path) as rec:
            text = "\n".join(report(inspect_recording(rec, ExtractConfig())))
        if key == "encoding/jpeg":
            assert "sensor_msgs/msg/CompressedImage  3 msgs  10.0 Hz  rgb8; jpeg compressed" in text
            assert "/camera/depth_registered/image_raw/compressedDepth:" in text
        elif key == "lens/plumb-bob":
            assert "plumb_bob distortion" in text
        else:
            assert "camera_link -> camera_rgb_optical_frame, world -> camera_link" in text


def test_inspect_says_why_markers_do_not_form_steps(tmp_path: Path) -> None:
    from tests.extract.recordings import replace, write_tampered

    def mutate(key: str, msg: object) -> object:
        return replace(msg, data="left/wave") if key == "marker" else msg

    path = write_tampered(tmp_path / "r", mutate)
    with open_recording(path) as rec:
        ins = inspect_recording(rec, ExtractConfig())
    assert ins.markers[0][1] == "left/wave"
    assert ins.steps.startswith("they do not form steps: ") and "'left/wave'" in ins.steps


def test_inspect_writes_nothing_and_refuses_out(tmp_path: Path, shared: Shared) -> None:
    path, _ = recording(shared, "encoding/bgra8", 11)
    result = CliRunner().invoke(
        app, ["extract", "--inspect", str(path), "--out", str(tmp_path / "o")]
    )
    assert result.exit_code == 2 and "--inspect writes nothing: --out" in result.stderr
    result = CliRunner().invoke(app, ["extract", str(path)])
    assert result.exit_code == 2 and "--out is needed" in result.stderr
