"""The generator is deterministic: a regenerated recording decodes to the shipped one, to within
what a library's rounding changes (tests/sample/compare.py).

Why not byte for byte: a float is the result of a chain of library calls (scipy's rotations,
numpy's trigonometry) whose last bit changes between library versions. With the lock's numpy
2.4 the rope_knot/test_loop recording differs from the shipped one (generated before the lock)
in the last bit of 8 tool-pose values (by 5e-17 to 1e-16), and so in one depth pixel of
614,400: 859 mm for 861, a disparity rounded to the next step. A last-bit difference is below
1e-13 for every value a recording holds (|v| < 1000); a change of the scene itself moves a pose
by micrometres and changes thousands of pixels.
"""

import dataclasses
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from tests.sample.compare import differences, pixels, recording_differences
from tsreg_cli.extract.reader import open_recording
from tsreg_cli.sample import SAMPLES, write_sample

SAMPLE_DATA = Path(__file__).resolve().parents[2] / "sample_data"


@pytest.mark.parametrize("name", ["rope_straighten/test_2", "rope_knot/test_loop"])
def test_regenerated_recording_matches_the_shipped_one(tmp_path: Path, name: str) -> None:
    sample = next(s for s in SAMPLES if f"{s.group}/{s.name}" == name)
    write_sample(sample, tmp_path)
    shipped = SAMPLE_DATA / sample.group / sample.filename
    assert recording_differences(tmp_path / sample.filename, shipped) == []


def _first(path: Path, topic: str) -> Any:
    with open_recording(path) as rec:
        return rec.decode(next(rec.messages([topic])))


def _with(message: Any, path: str, value: Any) -> Any:
    """``message`` with the field at dotted ``path`` replaced by ``value``."""
    head, _, rest = path.partition(".")
    inner = _with(getattr(message, head), rest, value) if rest else value
    return dataclasses.replace(message, **{head: inner})


SHIPPED = SAMPLE_DATA / "rope_straighten" / "test_2.mcap"


def test_a_float_may_differ_in_its_last_bits_but_not_by_a_nanometre() -> None:
    pose = _first(SHIPPED, "/right/tool_pose")
    x = pose.pose.position.x
    assert list(differences(pose, pose)) == []
    last_bits = float(x + 8 * np.spacing(x))
    assert last_bits != x
    assert list(differences(_with(pose, "pose.position.x", last_bits), pose)) == []
    (line,) = differences(_with(pose, "pose.position.x", x + 2e-9), pose)
    assert line.startswith(".pose.position.x: ")
    quaternion = pose.pose.orientation.w
    assert list(differences(_with(pose, "pose.orientation.w", quaternion + 2e-9), pose))


def test_stamps_strings_and_sizes_must_be_equal() -> None:
    image = _first(SHIPPED, "/camera/rgb/image_color")
    stamp = image.header.stamp.nanosec
    assert list(differences(_with(image, "header.stamp.nanosec", stamp + 1), image))
    assert list(differences(_with(image, "header.frame_id", "elsewhere"), image))
    assert list(differences(_with(image, "width", image.width - 1), image))
    info = _first(SHIPPED, "/camera/rgb/camera_info")
    k = info.k.copy()
    k[0] *= 1 + 1e-9  # the focal length, by 5e-7 px
    assert list(differences(_with(info, "k", k), info))


def test_a_pixel_may_differ_by_one_step_of_the_sensor_at_a_few_pixels() -> None:
    depth = _first(SHIPPED, "/camera/depth_registered/image_raw")
    assert depth.encoding == "16UC1"
    mm = pixels(depth)[..., 0].copy()
    seen = np.flatnonzero(mm)

    def image(values: np.ndarray) -> Any:
        return _with(depth, "data", values.astype("<u2").view(np.uint8).ravel())

    assert list(differences(image(mm), depth)) == []
    one = mm.copy()
    one.flat[seen[0]] += 2  # one disparity step at 0.86 m, as numpy 2.4 gave (859 mm for 861)
    assert list(differences(image(one), depth)) == []
    one.flat[seen[0]] += 3  # 5 mm
    assert list(differences(image(one), depth))
    many = mm.copy()
    many.flat[seen[:31]] += 1  # one millimetre at 31 pixels: more than 1 in 10,000
    assert list(differences(image(many), depth))
    hole = mm.copy()
    hole.flat[seen[0]] = 0
    assert list(differences(image(hole), depth))

    colour = _first(SHIPPED, "/camera/rgb/image_color")
    assert colour.encoding == "rgb8"
    data = colour.data.copy()
    data[data.size // 2] += 1 if data[data.size // 2] < 255 else -1
    assert list(differences(_with(colour, "data", data), colour)) == []
    data[data.size // 2 + 3] = (int(data[data.size // 2 + 3]) + 128) % 256  # the next pixel
    assert list(differences(_with(colour, "data", data), colour))
