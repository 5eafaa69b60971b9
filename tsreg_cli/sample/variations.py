"""Recordings unlike the shipped ones, as a lab might bring them: streams out of step, compressed
and grey images, distorting lenses, tf trees, ropes crossing themselves, heavy depth noise, cloth
at other angles and hem widths, other cameras, and two cameras where one cannot see everything.

Each :class:`Variation` renders a small recording with any seed; the extract tests and
``benchmarks/extract_accuracy.py`` (the README's accuracy table) use these.
"""

from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from tsreg_cli.models.extract_config import (
    CameraTopics,
    ColourThresholds,
    Curve,
    ExtractConfig,
    Topics,
)
from tsreg_cli.sample.camera import Camera, looking_at, looking_down
from tsreg_cli.sample.catalog import CONFIGS
from tsreg_cli.sample.folding import HalfFold, folding_training
from tsreg_cli.sample.frames import sensor_frames
from tsreg_cli.sample.meshes import gripper
from tsreg_cli.sample.messages import ImageOptions, Streams
from tsreg_cli.sample.objects import ClothLayout, RopeState, rope_from_angles
from tsreg_cli.sample.scenes import (
    KNOT_START,
    PIN,
    ROPE_LENGTH,
    RopeMoves,
    ScenePlan,
    cloth_test,
    knot,
    knot_state,
    rope_scene,
    straighten,
)
from tsreg_cli.sample.sensor import SensorModel
from tsreg_cli.sample.writers import SUFFIX, Format, write_recording

SEEDS = (11, 12, 13)  # noise seeds every variation is measured with
KINECT_D = (0.19, -0.42, 0.0012, -0.0009, 0.21)  # plumb_bob, typical of an uncalibrated Kinect
WIDE_D = (0.35, -0.08, 0.0008, 0.0006, 0.01, 0.62, -0.04, 0.03)  # rational, 90 px at corners


@dataclass(frozen=True)
class Variation:
    """One recording unlike the shipped ones: its scene, how it is recorded, how it is read."""

    group: str  # the scene class (a row group of the accuracy table)
    name: str
    scene: Callable[[], ScenePlan]
    config: ExtractConfig
    images: ImageOptions = field(default_factory=ImageOptions)
    streams: Streams = field(default_factory=Streams)
    sensor: SensorModel = field(default_factory=SensorModel)
    fmt: Format = "ros2-mcap"
    what: str = ""  # one line for the table

    @property
    def key(self) -> str:
        return f"{self.group}/{self.name}"

    def write(self, folder: Path, seed: int) -> tuple[Path, ScenePlan]:
        """Render the recording with ``seed`` into ``folder``; its path and its scene plan."""
        plan = self.scene()
        path = folder / f"{self.name}-{seed}{SUFFIX[self.fmt]}"
        streams = Streams(**{**self.streams.__dict__, "seed": seed})
        frames = sensor_frames(plan, seed, self.sensor)
        write_recording(path, self.fmt, frames, plan.cameras, self.images, streams=streams)
        return path, plan


def _headings(
    start: tuple[float, float], turns: list[tuple[float, float]], rotate: float = 0.0
) -> RopeState:
    """A rope from ``start`` whose heading (degrees) passes through (arc length m, heading)."""
    ctrl = np.array(turns)
    s = np.linspace(0.0, ROPE_LENGTH, 400)
    angles = np.radians(np.interp(s, ctrl[:, 0], ctrl[:, 1]) + rotate)
    return rope_from_angles(start, angles, ROPE_LENGTH)


def _test_rope(state: RopeState, description: str, **scene: object) -> ScenePlan:
    return rope_scene(description, [state], RopeMoves([], 8), (), [], 3, **scene)  # type: ignore[arg-type]


ALPHA = [(0.0, -90.0), (0.2, -90.0), (0.42, 180.0), (0.55, 180.0)]  # one crossing at 90 deg
ALPHA_WIDE = [(0.0, -90.0), (0.18, -90.0), (0.38, 200.0), (0.55, 200.0)]  # ... at 70 deg
EIGHT = [
    (0.0, -80.0),
    (0.12, -80.0),
    (0.30, 190.0),
    (0.36, 190.0),
    (0.50, 420.0),
    (0.55, 420.0),
]  # two loops: crossings at 90 and 69 deg
THREE = [
    (0.0, -90.0),
    (0.10, -90.0),
    (0.25, 170.0),
    (0.30, 170.0),
    (0.45, -100.0),
    (0.55, -100.0),
]  # three crossings at 58-90 deg


def _moved_knot(index: int, rotate: float, start: tuple[float, float]) -> RopeState:
    state = knot_state(index)
    return RopeState(np.asarray(start, float), state.angles + np.radians(rotate), state.length)


def _knot_from_crossing() -> ScenePlan:
    """Knot training whose first recorded state already crosses itself (states 1 to 4)."""
    states = [knot_state(i) for i in range(1, 5)]
    return rope_scene("knotting from a crossed rope", states, RopeMoves([0.96] * 3, 6), (), [], 2)


def _occluded_end(two: bool) -> ScenePlan:
    """A rope whose far part lies under a gripper hovering 6 cm above it, hidden from the camera
    overhead; the second camera (``two``) looks from the robots' side, under the gripper."""
    state = rope_from_angles(PIN, -np.pi / 2 + np.radians([0.0, 20.0, 35.0, 30.0]), ROPE_LENGTH)
    xy = state.xy()
    over = xy[int(0.9 * (len(xy) - 1))]
    hover = gripper(np.array([over[0], over[1], 0.06]), np.pi / 4, closed=False)
    side = Camera(
        world_from_camera=looking_at(np.array([0.20, -0.55, 0.75]), np.array([0.60, -0.10, 0.0])),
        namespace="/camera2",
        frame_id="camera2_rgb_optical_frame",
    )
    cameras = (Camera(), side) if two else (Camera(),)
    return rope_scene(
        "a rope end under a hovering gripper",
        [state],
        RopeMoves([], 8),
        (0,),
        [hover],
        3,
        cameras=cameras,
    )


_ROPE = CONFIGS["rope_straighten"]
_KNOT = CONFIGS["rope_knot"]
_CLOTH = CONFIGS["cloth_unfold"]
_TWO = _ROPE.model_copy(
    update={
        "topics": Topics(
            cameras=[
                CameraTopics(),
                CameraTopics(
                    colour="/camera2/rgb/image_color",
                    depth="/camera2/depth_registered/image_raw",
                    camera_info="/camera2/rgb/camera_info",
                ),
            ]
        )
    }
)
_COMPRESSED = _ROPE.model_copy(
    update={
        "topics": Topics(
            cameras=[
                CameraTopics(
                    colour="/camera/rgb/image_color/compressed",
                    depth="/camera/depth_registered/image_raw/compressedDepth",
                )
            ]
        )
    }
)
_MONO = _KNOT.model_copy(
    update={
        "colour": ColourThresholds(
            hue_deg=(0.0, 360.0), saturation_min=0.0, value_min=0.15, value_max=0.62
        )
    }
)


def _cloth(
    yaw: float, hem: float, width: float, fold: tuple[float, float], angle: float = np.pi
) -> ScenePlan:
    layout = ClothLayout(0.30, 0.0, 0.40, width, fold[0], fold[1], yaw_deg=yaw, hem=hem)
    return cloth_test(layout, f"cloth turned {yaw:g} deg, hem {hem * 1000:g} mm", angle)


def _cloth_config(yaw: float) -> ExtractConfig:
    # Node 0 at the end that was +y before the cloth was turned.
    c, s = np.cos(np.radians(yaw)), np.sin(np.radians(yaw))
    x, y = 0.75 - 0.50, 0.35
    ref = (0.50 + c * x - s * y, c * y + s * x)
    return _CLOTH.model_copy(
        update={
            "curve": _CLOTH.curve.model_copy(
                update={"reference_point": (round(ref[0], 3), round(ref[1], 3))}
            )
        }
    )


def _folding(layout: HalfFold) -> ScenePlan:
    return folding_training(layout, "cloth folding, training on a cloth unlike the shipped one")


def _half_res() -> ScenePlan:
    cam = Camera(width=320, height=240, fx=262.5, fy=262.5, cx=159.5, cy=119.5)
    return _test_rope(
        _headings(KNOT_START, [(0.0, -90.0), (0.2, -60.0), (0.55, -140.0)]),
        "a curved rope seen at 320 x 240",
        cameras=(cam,),
    )


def _tilted() -> ScenePlan:
    cam = Camera(world_from_camera=looking_down(0.40, 0.05, 1.05, tilt_deg=-14.0))
    return _test_rope(
        _headings(KNOT_START, [(0.0, -70.0), (0.3, -120.0), (0.55, -80.0)]),
        "a rope seen by a tilted camera 1.05 m up",
        cameras=(cam,),
    )


def _lens(d: tuple[float, ...], turns: list[tuple[float, float]]) -> ScenePlan:
    return _test_rope(
        _headings(KNOT_START, turns), "a rope through a distorting lens", cameras=(Camera(d=d),)
    )


_NOISY = SensorModel(noise_at_1m=0.004)
_WAVE = [(0.0, -90.0), (0.15, -40.0), (0.3, -130.0), (0.45, -50.0), (0.55, -80.0)]

VARIATIONS: tuple[Variation, ...] = (
    Variation(
        "timing",
        "depth-late",
        lambda: straighten("train", transport=3, rest=1),
        _ROPE,
        streams=Streams(depth_delay_ms=12.0),
        what="training; depth logged 12 ms after colour, same header stamps",
    ),
    Variation(
        "timing",
        "jittered",
        lambda: straighten("train", transport=3, rest=2),
        _ROPE,
        streams=Streams(depth_delay_ms=-8.0, jitter_ms=30.0),
        what="training; log times jittered by up to 30 ms, same header stamps",
    ),
    Variation(
        "timing",
        "stamp-offset",
        lambda: straighten("test_3"),
        _ROPE,
        streams=Streams(depth_stamp_ms=21.0, depth_delay_ms=37.0),
        what="depth stamped 21 ms and logged 37 ms after colour",
    ),
    Variation(
        "encoding",
        "jpeg",
        lambda: straighten("test_2"),
        _COMPRESSED,
        images=ImageOptions(colour="jpeg", depth="compressedDepth"),
        what="CompressedImage JPEG colour, compressedDepth 16UC1 PNG",
    ),
    Variation(
        "encoding",
        "png",
        lambda: straighten("test_1"),
        _COMPRESSED,
        fmt="ros1",
        images=ImageOptions(colour="png", depth="compressedDepth32"),
        what="PNG colour, compressedDepth 32FC1 (inverse depth) PNG, ROS 1",
    ),
    Variation(
        "encoding",
        "mono8",
        lambda: knot("test"),
        _KNOT.model_copy(
            update={
                "colour": _MONO.colour,
                "region": _KNOT.region.model_copy(update={"x": (0.25, 0.8), "y": (-0.36, 0.36)}),
            }
        ),  # grey boxes out
        images=ImageOptions(colour="mono8", depth="32FC1"),
        what="mono8 colour (brightness thresholds), 32FC1 depth",
    ),
    Variation(
        "encoding",
        "bgra8",
        lambda: straighten("test_2"),
        _ROPE,
        fmt="ros2-sqlite3",
        images=ImageOptions(colour="bgra8"),
        what="bgra8 colour, ROS 2 sqlite3",
    ),
    Variation(
        "lens",
        "plumb-bob",
        lambda: _lens(KINECT_D, _WAVE),
        _KNOT,
        what="plumb_bob distortion of an uncalibrated Kinect",
    ),
    Variation(
        "lens",
        "rational",
        lambda: _lens(WIDE_D, [(0.0, -110.0), (0.55, -10.0)]),
        _KNOT,
        what="rational_polynomial (8 coefficients) distortion",
    ),
    Variation(
        "tf",
        "tf-chain",
        lambda: straighten("test_2"),
        _ROPE,
        streams=Streams(transforms="tf"),
        what="/tf every frame: world -> camera_link -> optical frame",
    ),
    Variation(
        "tf",
        "tf-latched",
        lambda: straighten("test_3"),
        _ROPE,
        fmt="ros1",
        streams=Streams(transforms="tf_once"),
        what="/tf published once (latched), ROS 1",
    ),
    Variation(
        "crossing",
        "alpha",
        lambda: _test_rope(_headings(KNOT_START, ALPHA), "one loop"),
        _KNOT,
        what="test scene: one loop, one crossing at 90 deg",
    ),
    Variation(
        "crossing",
        "alpha-turned",
        lambda: _test_rope(_headings((0.45, 0.25), ALPHA_WIDE, rotate=35.0), "a wider loop"),
        _KNOT.model_copy(update={"curve": Curve(reference_point=(0.45, 0.25))}),
        what="test scene: a wider loop turned 35 deg, crossing at 70 deg",
    ),
    Variation(
        "crossing",
        "eight",
        lambda: _test_rope(_headings(KNOT_START, EIGHT), "two loops"),
        _KNOT,
        what="test scene: two loops, crossings at 90 and 69 deg",
    ),
    Variation(
        "crossing",
        "three",
        lambda: _test_rope(_headings(KNOT_START, THREE), "two loops, three crossings"),
        _KNOT,
        what="test scene: two loops, three crossings (58-90 deg)",
    ),
    Variation(
        "crossing",
        "knot-2",
        lambda: _test_rope(_moved_knot(2, -20.0, (0.50, 0.28)), "half a knot"),
        _KNOT.model_copy(update={"curve": Curve(reference_point=(0.50, 0.28))}),
        what="test scene: knot state 2 turned -20 deg (two crossings)",
    ),
    Variation(
        "crossing",
        "knot-4",
        lambda: _test_rope(_moved_knot(4, 15.0, (0.58, 0.22)), "a tightened knot"),
        _KNOT.model_copy(update={"curve": Curve(reference_point=(0.58, 0.22))}),
        what="test scene: knot state 4 turned 15 deg (three crossings)",
    ),
    Variation(
        "crossing",
        "train-crossed",
        _knot_from_crossing,
        _KNOT,
        what="training: 4 states, the first already crossed",
    ),
    Variation(
        "noise",
        "noisy-wave",
        lambda: _test_rope(_headings(KNOT_START, _WAVE), "wave"),
        _KNOT,
        sensor=_NOISY,
        what="depth noise 4 mm at 1 m (2.7x the Kinect's)",
    ),
    Variation(
        "noise",
        "noisy-curl",
        lambda: straighten("test_3"),
        _ROPE,
        sensor=_NOISY,
        what="depth noise 4 mm at 1 m, curled rope",
    ),
    Variation(
        "noise",
        "noisy-loop",
        lambda: _test_rope(_headings(KNOT_START, ALPHA), "loop"),
        _KNOT,
        sensor=_NOISY,
        what="depth noise 4 mm at 1 m, one crossing",
    ),
    Variation(
        "cloth",
        "turned-30",
        lambda: _cloth(-30.0, 0.010, 0.32, (0.12, 0.14)),
        _cloth_config(-30.0),
        what="cloth turned -30 deg, hem 10 mm",
    ),
    Variation(
        "cloth",
        "turned+20",
        lambda: _cloth(20.0, 0.020, 0.38, (0.14, 0.12)),
        _cloth_config(20.0),
        what="cloth turned 20 deg, hem 20 mm",
    ),
    Variation(
        "cloth",
        "turned+45",
        lambda: _cloth(45.0, 0.014, 0.30, (0.10, 0.13)),
        _cloth_config(45.0),
        what="cloth turned 45 deg, hem 14 mm",
    ),
    Variation(
        "cloth",
        "flat+30",
        lambda: _cloth(30.0, 0.010, 0.36, (0.1, 0.1), angle=0.0),
        _cloth_config(30.0),
        what="unfolded cloth turned 30 deg, hem 10 mm",
    ),
    Variation(
        "cloth",
        "flat-15",
        lambda: _cloth(-15.0, 0.020, 0.30, (0.1, 0.1), angle=0.0),
        _cloth_config(-15.0),
        what="unfolded cloth turned -15 deg, hem 20 mm",
    ),
    Variation(
        "folding",
        "wide-turned+20",
        lambda: _folding(HalfFold(0.36, 0.08, 0.30, 0.42, 0.0, 0.0, yaw_deg=20.0, setback=0.12)),
        CONFIGS["cloth_fold"],
        what="folding training: 42 cm hem turned 20 deg, 15 cm laid on 27 cm",
    ),
    Variation(
        "folding",
        "short-flap-10",
        lambda: _folding(HalfFold(0.40, 0.10, 0.24, 0.32, 0.0, 0.0, yaw_deg=-10.0, setback=0.28)),
        CONFIGS["cloth_fold"],
        what="folding training: 32 cm hem turned -10 deg, 2 cm laid on 30 cm",
    ),
    Variation("camera", "half-res", _half_res, _KNOT, what="320 x 240, fx = fy = 262.5"),
    Variation(
        "camera", "tilted", _tilted, _KNOT, what="camera 1.05 m up, 14 deg off vertical, off centre"
    ),
    Variation(
        "cameras",
        "occluded-one",
        lambda: _occluded_end(False),
        _ROPE,
        what="free end under a gripper, one camera (for comparison)",
    ),
    Variation(
        "cameras",
        "occluded-two",
        lambda: _occluded_end(True),
        _TWO,
        what="the same seen by a second camera from the side: fused",
    ),
)


def _reseeded() -> tuple[Variation, ...]:
    """The shipped scenes themselves, for other noise seeds (ROS 2 mcap)."""
    from tsreg_cli.sample.catalog import SAMPLES

    return tuple(
        Variation(
            "shipped",
            f"{s.group}.{s.name}",
            s.scene,
            CONFIGS[s.group],
            images=s.images,
            what=f"{s.group}/{s.name} with other noise seeds",
        )
        for s in SAMPLES
    )


VARIATIONS = VARIATIONS + _reseeded()
_BY_KEY = {v.key: v for v in VARIATIONS}


def variation(key: str) -> Variation:
    """The variation ``group/name``."""
    return _BY_KEY[key]
