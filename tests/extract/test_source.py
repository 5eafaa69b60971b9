"""The frame source: colour and depth paired nearest first within the tolerance, each image at
most once; arms and markers in time order; frames yielded soon after they were read.
"""

import numpy as np
import pytest

from tests.extract.streams import (
    MS,
    NS,
    TOPICS,
    Stream,
    camera_info,
    colour_image,
    depth_image,
    pose,
    stream,
    transforms,
)
from tsreg_cli.errors import ExtractError
from tsreg_cli.extract.source import Frame, Mark, Stamps, read_frames
from tsreg_cli.models.extract_config import CameraTopics

PERIOD = 100 * MS


def _frames(rec: Stream, tolerance_ms: float = 50.0, stamps: Stamps = "log") -> list[Frame]:
    return [e for e in read_frames(rec, TOPICS, tolerance_ms, stamps) if isinstance(e, Frame)]


def _partner(frame: Frame) -> int | None:
    """The number of the depth image a frame was paired with, None if none."""
    return int(frame.images().depth[0, 0]) if frame.paired else None


def _nearest_first(colours: list[int], depths: list[int], tolerance: int) -> dict[int, int]:
    """Reference pairing of whole streams: colour index -> depth index."""
    pairs: dict[int, int] = {}
    for _, i, j in sorted((abs(c - d), i, j) for i, c in enumerate(colours)
                          for j, d in enumerate(depths) if abs(c - d) <= tolerance):  # fmt: skip
        if i not in pairs and j not in pairs.values():
            pairs[i] = j
    return pairs


def test_depth_logged_after_colour_pairs_every_frame() -> None:
    colours = [k * PERIOD for k in range(30)]
    frames = _frames(stream(colours, [t + 12 * MS for t in colours]))
    assert [f.stamp_ns for f in frames] == colours
    assert [_partner(f) for f in frames] == list(range(1, 31))


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_jittered_stamps_pair_each_colour_with_its_own_depth(seed: int) -> None:
    rng = np.random.default_rng(seed)
    colours = [k * PERIOD + int(rng.uniform(-5, 5) * MS) for k in range(40)]
    depths = [t + int(rng.uniform(-35, 35) * MS) for t in colours]
    frames = _frames(stream(colours, depths))
    assert [_partner(f) for f in frames] == list(range(1, 41))


def test_each_depth_image_pairs_once_with_its_nearest_colour() -> None:
    colours = [k * PERIOD // 3 for k in range(30)]  # 30 Hz colour, 10 Hz depth
    depths = [colours[k] + 4 * MS for k in range(0, 30, 3)]
    frames = _frames(stream(colours, depths))
    partners = [_partner(f) for f in frames]
    assert partners[::3] == list(range(1, 11))
    assert all(p is None for k, p in enumerate(partners) if k % 3)


def test_a_colour_frame_without_depth_partner_is_reported_unpaired() -> None:
    colours = [k * PERIOD for k in range(5)]
    depths = [t for k, t in enumerate(colours) if k != 2]
    # Within 150 ms the lone frame could take a neighbour's depth image: nearest first, it
    # must not.
    frames = _frames(stream(colours, depths), tolerance_ms=150.0)
    assert [_partner(f) for f in frames] == [1, 2, None, 3, 4]
    with pytest.raises(ExtractError, match=r"stream\.bag: no depth image on "
                       r"/camera/depth_registered/image_raw within 150\.0 ms of the colour "
                       r"frame at 0\.200 s"):  # fmt: skip
        frames[2].images()


@pytest.mark.parametrize("seed", [3, 4, 5, 6])
def test_streamed_pairing_is_the_pairing_of_the_whole_recording(seed: int) -> None:
    rng = np.random.default_rng(seed)
    colours = sorted(k * PERIOD + int(rng.uniform(-20, 20) * MS) for k in range(60)
                     if rng.random() > 0.15)  # fmt: skip
    depths = sorted(k * PERIOD + int(rng.uniform(-80, 80) * MS) for k in range(60)
                    if rng.random() > 0.15)  # fmt: skip
    want = _nearest_first(colours, depths, 50 * MS)
    got = {i: p - 1 for i, f in enumerate(_frames(stream(colours, depths)))
           if (p := _partner(f)) is not None}  # fmt: skip
    assert got == want
    assert 0 < len(want) < len(colours)  # the case has pairs and lone frames


def test_frames_are_yielded_once_the_tolerance_has_passed() -> None:
    """A frame is yielded with the first message read past its stamp plus the tolerance, so
    only the images of about one tolerance are held.
    """
    colours = [k * PERIOD for k in range(200)]
    rec = stream(colours, [t + 12 * MS for t in colours])
    for event in read_frames(rec, TOPICS, 50.0, "log"):
        if isinstance(event, Frame):
            assert rec.read[-2] <= event.stamp_ns + 50 * MS < rec.read[-1]


def test_arms_are_the_last_messages_at_or_before_the_frame() -> None:
    rec = stream([0, PERIOD], [0, PERIOD], markers={PERIOD + MS: "state"})
    rec.add(TOPICS.right_pose, 0, pose(0.1))  # logged after the image, same stamp
    rec.add(TOPICS.right_gripper, 0, NS(data=True))
    rec.add(TOPICS.right_pose, 60 * MS, pose(0.2))
    rec.add(TOPICS.right_pose, PERIOD + 2 * MS, pose(0.3))
    events = list(read_frames(rec, TOPICS, 50.0, "log"))
    assert [type(e) for e in events] == [Frame, Frame, Mark]
    first, second, mark = events
    assert first.arms.right.pose is not None and first.arms.right.pose.position[0] == 0.1
    assert first.arms.right.closed is True and first.arms.left.pose is None
    assert second.arms.right.pose is not None and second.arms.right.pose.position[0] == 0.2
    assert isinstance(mark, Mark) and mark.arms.right.pose is not None
    assert mark.arms.right.pose.position[0] == 0.2


def test_a_marker_comes_after_the_frames_logged_before_it() -> None:
    colours = [k * PERIOD for k in range(4)]
    rec = stream(colours, colours, markers={PERIOD + MS: "state", 3 * PERIOD: "right/grasp"})
    order = [e.stamp_ns if isinstance(e, Frame) else e.marker.text
             for e in read_frames(rec, TOPICS, 50.0, "log")]  # fmt: skip
    # The key frame marker is logged after the frame with its stamp.
    assert order == [0, PERIOD, "state", 2 * PERIOD, 3 * PERIOD, "right/grasp"]


def test_images_carry_the_camera_and_its_pose() -> None:
    frame = _frames(stream([0], [0]))[0]
    images = frame.images(stride=1)
    assert images.camera.fx == 500.0 and images.stride == 1
    np.testing.assert_allclose(images.world_from_camera[:3, 3], [0.5, 0.0, 0.9])
    np.testing.assert_allclose(images.world_from_camera[:3, :3], np.diag([1.0, -1.0, -1.0]))
    assert images.colour.tolist() == [[[200, 30, 30]]]


def test_an_invalid_transform_is_one_error_line() -> None:
    rec = stream([0], [0])
    bad = rec.log[1].payload.transforms[0].transform.rotation
    bad.x = bad.y = bad.z = bad.w = 0.0
    want = r"^stream\.bag: /tf_static: transform world -> cam: quaternion \(0, 0, 0, 0\) is not"
    with pytest.raises(ExtractError, match=want + r" a rotation$"):
        list(read_frames(rec, TOPICS, 50.0, "log"))


def test_header_stamps_pair_what_log_times_do_not() -> None:
    """Depth logged 70 ms after colour (more than the tolerance), stamped alike by the driver."""
    colours = [k * PERIOD for k in range(1, 11)]
    late = [t + 70 * MS for t in colours]
    rec = stream(colours, late, headers=(colours, colours))
    assert [_partner(f) for f in _frames(rec, stamps="header")] == list(range(1, 11))
    # By log time each depth image is 30 ms from the next colour image: the wrong partner.
    assert [_partner(f) for f in _frames(rec, stamps="log")] == [None, *range(1, 10)]


def test_images_without_header_stamps_are_one_error_line() -> None:
    colours = [k * PERIOD for k in range(1, 4)]
    rec = stream(colours, colours, headers=([0, 0, 0], [0, 0, 0]))
    want = r"^stream\.bag: /camera/rgb/image_color: the image logged at 0\.100 s has no header "
    with pytest.raises(ExtractError, match=want + r"stamp; pair by log time instead"):
        _frames(rec, stamps="header")


def test_a_silent_depth_stream_holds_no_frame_past_a_second() -> None:
    colours = [k * PERIOD for k in range(1, 60)]
    rec = stream(colours, colours[:5])  # the depth driver stops after half a second
    for event in read_frames(rec, TOPICS, 50.0, "header"):
        if isinstance(event, Frame):
            assert rec.read[-1] <= event.log_ns + 1000 * MS + PERIOD
    assert sum(f.paired for f in _frames(stream(colours, colours[:5]), stamps="header")) == 5


def test_the_camera_pose_can_come_from_tf() -> None:
    """The latest /tf at or before each frame; /tf_static need not be there."""
    rec = stream([PERIOD, 3 * PERIOD], [PERIOD, 3 * PERIOD])
    rec.log = [m for m in rec.log if m.topic != TOPICS.tf_static]
    del rec.topics[TOPICS.tf_static]
    first, moved = transforms(), transforms()
    moved.transforms[0].transform.translation.x = 0.6
    rec.add(TOPICS.tf, PERIOD - MS, first)
    rec.add(TOPICS.tf, 2 * PERIOD, moved)
    poses = [f.images().world_from_camera[0, 3] for f in _frames(rec)]
    assert poses == [0.5, 0.6]


def test_two_cameras_pair_within_each_camera() -> None:
    second = CameraTopics(colour="/cam2/rgb", depth="/cam2/depth", camera_info="/cam2/info")
    topics = TOPICS.model_copy(update={"cameras": [*TOPICS.cameras, second]})
    rec = stream([PERIOD, 2 * PERIOD], [PERIOD, 2 * PERIOD])
    rec.add(second.camera_info, 0, camera_info())
    for n, t in enumerate([PERIOD + 20 * MS, 2 * PERIOD + 20 * MS], start=7):
        rec.add(second.colour, t, colour_image(t))
        rec.add(second.depth, t + 5 * MS, depth_image(n, t + 5 * MS))
    frames = [e for e in read_frames(rec, topics, 50.0, "header") if isinstance(e, Frame)]
    by_camera = {k: [_partner(f) for f in frames if f.camera == k] for k in (0, 1)}
    assert by_camera == {0: [1, 2], 1: [7, 8]}
