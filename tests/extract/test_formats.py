"""The same scene read from every recording format and image encoding gives the same nodes."""

from pathlib import Path

import numpy as np
import pytest

from tests.extract.recordings import scene, write
from tsreg_cli.extract import extract
from tsreg_cli.models.extract_config import Curve, ExtractConfig
from tsreg_cli.sample import Format, ImageOptions
from tsreg_cli.sample.scenes import PIN

CONFIG = ExtractConfig(curve=Curve(reference_point=PIN, pinned=[0]))


def _nodes(path: Path) -> np.ndarray:
    result = extract(path, CONFIG)
    assert len(result.states) == 1
    return np.array(result.states[0].nodes)


def test_three_formats_give_the_same_nodes(tmp_path: Path) -> None:
    ros1 = _nodes(write(tmp_path / "a.bag", "ros1"))
    others: list[tuple[Format, str]] = [
        ("ros2-sqlite3", "b"),
        ("ros2-mcap", "c"),
        ("mcap", "d.mcap"),
    ]
    for fmt, name in others:
        np.testing.assert_array_equal(_nodes(write(tmp_path / name, fmt)), ros1)


@pytest.mark.parametrize(
    "images",
    [
        ImageOptions(colour="bgr8", row_padding=12),
        ImageOptions(big_endian=True, row_padding=8),
        ImageOptions(depth="32FC1", big_endian=True),
    ],
    ids=["bgr8-padded", "bigendian-padded", "32FC1-bigendian"],
)
def test_encodings_decode_to_the_same_nodes(tmp_path: Path, images: ImageOptions) -> None:
    plain = _nodes(write(tmp_path / "plain", "ros2-mcap"))
    other = _nodes(write(tmp_path / "other", "ros2-mcap", images=images))
    if images.depth == "16UC1":
        np.testing.assert_array_equal(other, plain)
    else:
        # 16UC1 rounds depth to whole millimetres and 32FC1 does not, so the point sets differ;
        # both must still meet the accuracy bound against the truth.
        truth = scene("test_2")[0].states[0]
        for nodes in (plain, other):
            assert np.mean(np.linalg.norm(nodes - truth, axis=1)) < 0.005


def test_extracted_state_matches_ground_truth(tmp_path: Path) -> None:
    plan, _ = scene("test_2")
    nodes = _nodes(write(tmp_path / "r.bag", "ros1"))
    truth = plan.states[0]
    assert np.mean(np.linalg.norm(nodes - truth, axis=1)) < 0.005
    length = np.sum(np.linalg.norm(np.diff(nodes, axis=0), axis=1))
    assert abs(length - plan.length) / plan.length < 0.02


def test_json_mcap_is_read_with_mcap(tmp_path: Path) -> None:
    from tests.extract.recordings import write_json_mcap

    json_nodes = _nodes(write_json_mcap(tmp_path / "foxglove.mcap"))
    np.testing.assert_array_equal(json_nodes, _nodes(write(tmp_path / "a.bag", "ros1")))
    png_nodes = _nodes(write_json_mcap(tmp_path / "png.mcap", png=True))  # CompressedImage
    np.testing.assert_array_equal(png_nodes, json_nodes)


def test_progress_reports_frames(tmp_path: Path) -> None:
    calls: list[tuple[int, int]] = []
    extract(
        write(tmp_path / "r.bag", "ros1"), CONFIG, lambda done, total: calls.append((done, total))
    )
    assert calls[-1] == (3, 3)
    assert [d for d, _ in calls] == sorted(d for d, _ in calls)
