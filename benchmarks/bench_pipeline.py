"""Wall time of `tsreg run` on the rope-straightening pair, split by stage.

The baseline, measured in the same run, is reading and decoding every image of the two
recordings with rosbags alone: the least any pipeline over them must spend. Each stage is
printed as a share of the whole run and as a multiple of that baseline, so the slowest stage
stands out whatever the machine. Both run on one core with one BLAS thread
(benchmarks/results.py ``single_core``).
"""

import os
import sys
import tempfile
import time
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import TYPE_CHECKING

os.environ["OMP_NUM_THREADS"] = "1"
os.environ["OPENBLAS_NUM_THREADS"] = "1"

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from benchmarks.bench_extract import bare_decode
from benchmarks.results import single_core

ROOT = Path(__file__).resolve().parents[1]
TRAIN = ROOT / "sample_data" / "rope_straighten" / "train.bag"
TEST = ROOT / "sample_data" / "rope_straighten" / "test_1"
CONFIG = ROOT / "sample_data" / "rope_straighten" / "extract.yaml"

if TYPE_CHECKING:
    from tsreg_cli.pipeline import Stage


def main() -> None:
    from tsreg_cli.fileio import load_model
    from tsreg_cli.models.cell import Cell
    from tsreg_cli.models.extract_config import ExtractConfig
    from tsreg_cli.models.registration import RegistrationParams
    from tsreg_cli.pipeline import RunSettings, run_pair

    config = load_model(CONFIG, ExtractConfig)
    rows: list[tuple[str, float]] = []

    @contextmanager
    def timed(stage: "Stage") -> Iterator[None]:
        started = time.perf_counter()
        yield
        label = f"{stage.name} ({Path(stage.detail).name})" if stage.detail else stage.name
        rows.append((label, time.perf_counter() - started))

    with single_core() as threads, tempfile.TemporaryDirectory() as tmp:
        t0 = time.perf_counter()
        frames = bare_decode(TRAIN) + bare_decode(TEST)
        baseline = time.perf_counter() - t0
        start = time.perf_counter()
        run_pair(
            TRAIN,
            TEST,
            Path(tmp) / "run",
            ["tangent", "cartesian"],
            RunSettings(config, Cell(), RegistrationParams()),
            on_stage=timed,
        )
        total = time.perf_counter() - start
    print(
        f"`tsreg run` on the straightening pair, both spaces, by stage "
        f"(`benchmarks/bench_pipeline.py`; {threads}); baseline: rosbags read + decode of both "
        f"recordings ({frames} colour frames). Whole run: {total / baseline:.1f}x the baseline.\n"
    )
    print("| stage | share of the run (%) | against the baseline (x) |")
    print("| :--- | ---: | ---: |")
    for name, seconds in sorted(rows, key=lambda r: -r[1]):
        print(f"| {name} | {100 * seconds / total:.1f} | {seconds / baseline:.2f} |")


if __name__ == "__main__":
    main()
