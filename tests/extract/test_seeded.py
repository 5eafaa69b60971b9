"""A variation's seeds written at once, each frame rendered once, are the recordings
``Variation.write`` writes seed by seed, byte for byte."""

from dataclasses import replace
from pathlib import Path

import numpy as np

from tests.extract.seeded import recording_path, write_seeds
from tsreg_cli.sample.frames import seeded_frames, sensor_frames
from tsreg_cli.sample.messages import Streams
from tsreg_cli.sample.variations import variation


def _files(root: Path) -> dict[str, bytes]:
    paths = [root] if root.is_file() else sorted(p for p in root.rglob("*") if p.is_file())
    return {str(p.relative_to(root.parent)): p.read_bytes() for p in paths}


def test_seeds_written_at_once_are_the_recordings_written_one_by_one(tmp_path: Path) -> None:
    """Two cameras (each with noise of its own), log times jittered (seeded per recording)."""
    v = replace(variation("cameras/occluded-two"), streams=Streams(jitter_ms=30.0))
    together, alone = tmp_path / "together", tmp_path / "alone"
    together.mkdir()
    alone.mkdir()
    plan = write_seeds(v, together, (11, 12))
    for seed in (11, 12):
        path, alone_plan = v.write(alone, seed)
        assert path == recording_path(v, alone, seed)
        assert _files(recording_path(v, together, seed)) == _files(path)
        assert [s.tolist() for s in alone_plan.states] == [s.tolist() for s in plan.states]
    assert _files(recording_path(v, together, 11)) != _files(recording_path(v, together, 12))


def test_each_seed_s_frames_are_its_own_whatever_the_other_seeds() -> None:
    plan = variation("cameras/occluded-two").scene()
    both = list(seeded_frames(plan, (12, 11)))
    for k, seed in enumerate((12, 11)):
        for (a, b), frame in zip(both, sensor_frames(plan, seed), strict=True):
            got = (a, b)[k]
            assert got.stamp_ns == frame.stamp_ns and got.plan == frame.plan
            assert np.array_equal(got.depth, frame.depth)
            assert np.array_equal(got.colour, frame.colour)
            assert len(got.more) == len(frame.more) == 1
            assert np.array_equal(got.more[0].depth, frame.more[0].depth)
    assert not np.array_equal(both[0][0].depth, both[0][1].depth)  # the noise differs
