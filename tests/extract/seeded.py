"""The variations' recordings (tsreg_cli.sample.variations) as the tests read them: each rendered
once for all its noise seeds, and made once per test run for every xdist worker (tests/shared.py).

A variation's seeds differ only in the sensor's noise, so :func:`write_seeds` renders each frame
once and writes every seed's recording from it, side by side; the recordings are those
``Variation.write`` writes (tests/extract/test_seeded.py compares them).
"""

import pickle
from collections.abc import Sequence
from concurrent.futures import Future, ThreadPoolExecutor
from pathlib import Path
from queue import Full, Queue

import numpy as np

from tests.shared import Shared
from tsreg_cli.extract import Extraction, extract
from tsreg_cli.sample.frames import SensorFrame, seeded_frames
from tsreg_cli.sample.messages import Streams
from tsreg_cli.sample.scenes import ScenePlan
from tsreg_cli.sample.variations import SEEDS, Variation, variation
from tsreg_cli.sample.writers import SUFFIX, write_recording

Frames = Queue[SensorFrame | None]  # None: no more frames


def recording_path(v: Variation, folder: Path, seed: int) -> Path:
    """Where ``v.write(folder, seed)`` writes its recording."""
    return folder / f"{v.name}-{seed}{SUFFIX[v.fmt]}"


def _put(frames: Frames, item: SensorFrame | None, writer: Future[None]) -> None:
    """Hand ``item`` to a writer; if the writer has stopped (it failed), raise its error."""
    while True:
        try:
            frames.put(item, timeout=0.1)
            return
        except Full:
            if writer.done():
                writer.result()  # raises the writer's error
                return


def write_seeds(v: Variation, folder: Path, seeds: Sequence[int]) -> ScenePlan:
    """Write ``v.write(folder, seed)``'s recording for each of ``seeds``, each frame rendered once;
    the scene plan."""
    plan = v.scene()
    queues: list[Frames] = [Queue(maxsize=1) for _ in seeds]

    def write(seed: int, frames: Frames) -> None:
        streams = Streams(**{**v.streams.__dict__, "seed": seed})
        path = recording_path(v, folder, seed)
        write_recording(path, v.fmt, iter(frames.get, None), plan.cameras, v.images,
                        streams=streams)  # fmt: skip

    with ThreadPoolExecutor(len(seeds), thread_name_prefix="write-seed") as pool:
        writers = [pool.submit(write, seed, q) for seed, q in zip(seeds, queues, strict=True)]
        try:
            for frames in seeded_frames(plan, seeds, v.sensor):
                for q, frame, writer in zip(queues, frames, writers, strict=True):
                    _put(q, frame, writer)
        finally:
            for q, writer in zip(queues, writers, strict=True):
                if not writer.done():
                    _put(q, None, writer)
        for writer in writers:
            writer.result()
    return plan


def recording(shared: Shared, key: str, seed: int) -> tuple[Path, list[np.ndarray]]:
    """Variation ``key``'s recording with noise ``seed`` (one of SEEDS), and its true states."""
    v = variation(key)

    def make(folder: Path) -> None:
        plan = write_seeds(v, folder, SEEDS)
        (folder / "states.pickle").write_bytes(pickle.dumps(list(plan.states)))

    assert seed in SEEDS, f"seed {seed}: the shared recordings have seeds {SEEDS}"
    folder = shared.folder(f"variation/{key}", make)
    states: list[np.ndarray] = pickle.loads((folder / "states.pickle").read_bytes())
    return recording_path(v, folder, seed), states


def extracted(shared: Shared, key: str, seed: int) -> tuple[Extraction, list[np.ndarray]]:
    """What `extract` makes of variation ``key``'s recording with ``seed``, and the true states."""
    path, states = recording(shared, key, seed)
    result = shared.value(f"extraction/{key}/{seed}", lambda: extract(path, variation(key).config))
    return result, states
