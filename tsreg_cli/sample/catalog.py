"""The shipped sample recordings: which scene, which format, which image encodings, which seed."""

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from tsreg_cli.models.extract_config import ColourThresholds, Curve, ExtractConfig, Region
from tsreg_cli.models.nodes import Demonstration, NodeSet
from tsreg_cli.models.recording import RecordingTruth
from tsreg_cli.sample.demonstration import true_demonstration, true_state
from tsreg_cli.sample.folding import fold
from tsreg_cli.sample.frames import PERIOD_NS, START_NS, sensor_frames
from tsreg_cli.sample.messages import ImageOptions
from tsreg_cli.sample.scenes import KNOT_START, PIN, ScenePlan, knot, straighten, unfold
from tsreg_cli.sample.writers import SUFFIX, Format, write_recording


@dataclass(frozen=True)
class SampleRecording:
    group: str  # folder of sample_data/
    name: str
    scene: Callable[[], ScenePlan]
    fmt: Format
    images: ImageOptions
    seed: int
    perfect_extract: bool = False  # also ship NAME.truth/: what a perfect `extract` gives

    @property
    def filename(self) -> str:
        return self.name + SUFFIX[self.fmt]


_16 = ImageOptions()
SAMPLES: tuple[SampleRecording, ...] = (
    SampleRecording("rope_straighten", "train", lambda: straighten("train"), "ros1", _16, 101),
    SampleRecording("rope_straighten", "test_1", lambda: straighten("test_1"), "ros2-sqlite3",
                    ImageOptions(depth="32FC1", colour="bgr8"), 102),
    SampleRecording("rope_straighten", "test_2", lambda: straighten("test_2"), "mcap", _16, 103),
    SampleRecording("rope_straighten", "test_3", lambda: straighten("test_3"), "ros2-mcap",
                    _16, 104),
    SampleRecording("rope_straighten", "train_2", lambda: straighten("train_2", transport=6),
                    "ros1", ImageOptions(colour="bgr8"), 105),
    SampleRecording("rope_knot", "train", lambda: knot("train"), "ros1", _16, 201),
    SampleRecording("rope_knot", "test", lambda: knot("test"), "ros2-mcap",
                    ImageOptions(depth="32FC1"), 202),
    SampleRecording("rope_knot", "test_loop", lambda: knot("test_loop"), "ros1", _16, 203),
    SampleRecording("cloth_unfold", "train", lambda: unfold("train"), "mcap",
                    ImageOptions(colour="bgr8"), 301),
    SampleRecording("cloth_unfold", "test_rotated", lambda: unfold("test_rotated"), "ros1",
                    _16, 302),
    SampleRecording("cloth_unfold", "test_wide", lambda: unfold("test_wide"), "ros2-sqlite3",
                    _16, 303),
    SampleRecording("cloth_unfold", "test_narrow", lambda: unfold("test_narrow"), "ros2-mcap",
                    ImageOptions(depth="32FC1"), 304),
    SampleRecording("cloth_fold", "train", lambda: fold("train"), "ros1", _16, 401, True),
    SampleRecording("cloth_fold", "test_small", lambda: fold("test_small"), "mcap",
                    ImageOptions(colour="bgr8"), 402),
    SampleRecording("cloth_fold", "test_large", lambda: fold("test_large"), "ros2-sqlite3",
                    _16, 403),
    SampleRecording("cloth_fold", "test_turned", lambda: fold("test_turned"), "ros2-mcap",
                    ImageOptions(depth="32FC1"), 404),
)  # fmt: skip

HEM = ColourThresholds(hue_deg=(295.0, 345.0), saturation_min=0.45, value_min=0.2)
CONFIGS: dict[str, ExtractConfig] = {
    "rope_straighten": ExtractConfig(
        curve=Curve(reference_point=PIN, direction="reference", pinned=[0])
    ),
    "rope_knot": ExtractConfig(curve=Curve(reference_point=KNOT_START)),
    "cloth_unfold": ExtractConfig(
        kind="cloth_edge",
        colour=HEM,
        region=Region(z=(-0.01, 0.10)),
        curve=Curve(surface_offset_m=0.0, reference_point=(0.75, 0.35)),
    ),
    "cloth_fold": ExtractConfig(
        kind="cloth_edge",
        colour=HEM,
        region=Region(z=(-0.01, 0.25)),
        curve=Curve(surface_offset_m=0.0, reference_point=(0.75, 0.35)),
    ),
}


def truth(sample: SampleRecording, plan: ScenePlan) -> RecordingTruth:
    """The sidecar of a recording: true nodes at the frames that carry ``state`` markers."""
    stamps = [START_NS + i * PERIOD_NS for i, f in enumerate(plan.frames) if "state" in f.markers]
    states = [
        NodeSet(
            kind=plan.kind,
            stamp_ns=t,
            nodes=[(float(x), float(y), float(z)) for x, y, z in nodes],
            pinned=list(plan.pinned),
        )
        for t, nodes in zip(stamps, plan.states, strict=True)
    ]
    return RecordingTruth(
        recording=sample.filename,
        scene=f"{sample.group}/{sample.name}",
        description=plan.description,
        format=sample.fmt,
        kind=plan.kind,
        seed=sample.seed,
        frames=len(plan.frames),
        length_m=plan.length,
        states=states,
    )


def perfect_extraction(plan: ScenePlan) -> tuple[Demonstration | None, list[NodeSet]]:
    """What a perfect `tsreg extract` gives of a scene: its true demonstration (None when it has
    no steps) and its true states."""
    states = [true_state(plan, k) for k in range(len(plan.states))]
    return (true_demonstration(plan) if len(states) > 1 else None), states


def write_sample(
    sample: SampleRecording,
    folder: Path,
    progress: Callable[[], None] = lambda: None,
) -> RecordingTruth:
    """Render and write one recording into ``folder`` (which must not hold it yet)."""
    plan = sample.scene()
    frames = sensor_frames(plan, sample.seed)
    write_recording(folder / sample.filename, sample.fmt, frames, plan.camera, sample.images,
                    progress)  # fmt: skip
    return truth(sample, plan)
