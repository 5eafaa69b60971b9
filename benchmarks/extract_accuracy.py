"""docs/results/extraction.md: `tsreg extract` against the true nodes, measured.

    python benchmarks/extract_accuracy.py [--out docs/results/extraction.md]

Three tables: every shipped recording of sample_data/ against its ground-truth sidecar (the
recordings as shipped, with their own seeds); and every recording of tsreg_cli.sample.variations
rendered with each noise seed of ``SEEDS``, per scene class and per recording and seed (mean and
max node error, length error, per state). The variations are rendered in a temporary folder.
Every number is deterministic (seeded renders); tests/extract/test_sample_data.py checks the
shipped lines and tests/results/test_extraction_page.py one variation's against fresh runs.
"""

from __future__ import annotations

import argparse
import sys
import tempfile
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING, NamedTuple

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from benchmarks.results import RESULTS, Page

if TYPE_CHECKING:
    from tsreg_cli.models.nodes import NodeSet
    from tsreg_cli.sample.variations import Variation

SAMPLE_DATA = Path(__file__).resolve().parents[1] / "sample_data"
PAGE = RESULTS / "extraction.md"
WITHIN_MM, WITHIN_PCT = 5.0, 2.0  # the bounds tests/extract holds each state to


class Row(NamedTuple):
    group: str
    name: str
    what: str
    seed: int
    mean_mm: list[float]
    max_mm: list[float]
    length_pct: list[float]


def errors(
    got: Sequence[NodeSet], want: Sequence[np.ndarray], either_way: bool = False
) -> tuple[list[float], list[float], list[float]]:
    """Per state: mean and max node error (mm), length error (%); ``either_way``: each state
    against the true nodes in the order or reversed, whichever is nearer."""
    from tsreg_cli.polyline import arc_length

    means, maxes, lengths = [], [], []
    for state, truth in zip(got, want, strict=True):
        nodes = np.asarray(state.nodes, dtype=np.float64)
        orders = (truth, truth[::-1]) if either_way else (truth,)
        gap = min((np.linalg.norm(nodes - o, axis=1) * 1000.0 for o in orders), key=np.mean)
        means.append(float(gap.mean()))
        maxes.append(float(gap.max()))
        lengths.append(100.0 * (arc_length(nodes) / arc_length(truth) - 1.0))
    return means, maxes, lengths


def measure_variation(v: Variation, seed: int, folder: Path) -> Row:
    """Render ``v`` with ``seed`` into ``folder``, extract it, and measure it."""
    from tsreg_cli.extract import extract

    path, plan = v.write(folder, seed)
    result = extract(path, v.config)
    return Row(v.group, v.name, v.what, seed, *errors(result.states, plan.states))


def measure(folder: Path) -> list[Row]:
    """Every variation with every seed."""
    from tsreg_cli.sample.variations import SEEDS, VARIATIONS

    return [measure_variation(v, seed, folder) for v in VARIATIONS for seed in SEEDS]


def shipped_row(
    group: str, name: str, got: Sequence[NodeSet], truth: Sequence[NodeSet], loop: bool
) -> Row:
    """A shipped recording ``group/name``: its extracted states against its sidecar's;
    ``loop``: a closed-loop test recording, whose states may be numbered either way."""
    want = [np.asarray(s.nodes, dtype=np.float64) for s in truth]
    what = "numbered either way" if loop else ""
    return Row(group, name, what, 0, *errors(got, want, either_way=loop))


def measure_shipped() -> list[Row]:
    """Every recording of sample_data/ against its ground-truth sidecar."""
    from tsreg_cli.extract import extract
    from tsreg_cli.fileio import load_model
    from tsreg_cli.models.extract_config import ExtractConfig
    from tsreg_cli.models.recording import RecordingTruth
    from tsreg_cli.sample import SAMPLES

    rows = []
    for s in SAMPLES:
        folder = SAMPLE_DATA / s.group
        truth = load_model(folder / f"{s.name}.truth.json", RecordingTruth)
        result = extract(folder / s.filename, load_model(folder / "extract.yaml", ExtractConfig))
        loop = result.demonstration is None and len(truth.states) > 1
        rows.append(shipped_row(s.group, s.name, result.states, truth.states, loop))
    return rows


def _states(values: list[float], fmt: str) -> str:
    # rounded first, so that a -0.0 never prints as "-0.00"
    digits = int(fmt[-2])
    return ", ".join(format(round(x, digits) + 0.0, fmt) for x in values)


SHIPPED = ["| recording | states (n) | mean node error per state (mm) | "
           "max node error per state (mm) | length error per state (%) |",
           "| :--- | ---: | :--- | :--- | :--- |"]  # fmt: skip


def shipped_line(r: Row) -> str:
    name = f"{r.group}/{r.name}" + (f" ({r.what})" if r.what else "")
    return (f"| {name} | {len(r.mean_mm)} | {_states(r.mean_mm, '.1f')} | "
            f"{_states(r.max_mm, '.1f')} | {_states(r.length_pct, '+.2f')} |")  # fmt: skip


SCENES = ["| class | recording | what | seed | mean node error (mm) | max (mm) | length (%) |",
          "| :--- | :--- | :--- | ---: | :--- | :--- | :--- |"]  # fmt: skip


def scene_line(r: Row) -> str:
    return (f"| {r.group} | {r.name} | {r.what} | {r.seed} | {_states(r.mean_mm, '.1f')} "
            f"| {_states(r.max_mm, '.1f')} | {_states(r.length_pct, '+.2f')} |")  # fmt: skip


SINGLE_FRAMES = {"three", "knot-2", "knot-4"}  # crossings the ordering cannot link (see page)


def scene_class(r: Row) -> str:
    """The row group of the class table: the variation's group, split where one group holds
    recordings that behave apart (single frames of close crossings, one camera against two,
    the closed-loop knot's states)."""
    if r.group == "crossing":
        return (
            "crossing, single frames: three crossings within 2 cm, tight knots (strands touching)"
            if r.name in SINGLE_FRAMES
            else "crossing: loops, a knot training from a crossed state"
        )
    if r.group == "cameras":
        one = r.name == "occluded-one"
        return "one camera, a rope end under a gripper" if one else "two cameras, fused: the same"
    if r.group == "shipped":
        if r.name.startswith("cloth_fold."):
            return "shipped folding scenes, other seeds"
        if r.name == "rope_knot.test_loop":
            return "the closed-loop knot's states (test_loop), other seeds"
        return "shipped straightening, knotting and unfolding scenes, other seeds"
    return r.group


def class_table(rows: list[Row]) -> list[str]:
    out = ["| class | recordings x seeds | states (n) | mean node error (mm): mean / worst | "
           "max node error (mm): median / worst | length error (%): mean abs / worst | "
           f"states within {WITHIN_MM:g} mm and {WITHIN_PCT:g} % |",
           "| :--- | ---: | ---: | :--- | :--- | :--- | ---: |"]  # fmt: skip
    for group in dict.fromkeys(scene_class(r) for r in rows):
        mine = [r for r in rows if scene_class(r) == group]
        recordings, seeds = len({r.name for r in mine}), len({r.seed for r in mine})
        mean = np.concatenate([r.mean_mm for r in mine])
        peak = np.concatenate([r.max_mm for r in mine])
        length = np.concatenate([r.length_pct for r in mine])
        ok = int(np.sum((mean <= WITHIN_MM) & (np.abs(length) <= WITHIN_PCT)))
        worst = float(length[np.argmax(np.abs(length))])
        out.append(f"| {group} | {recordings} x {seeds} | {len(mean)} | {mean.mean():.1f} / "
                   f"{mean.max():.1f} | {np.median(peak):.1f} / {peak.max():.1f} | "
                   f"{np.abs(length).mean():.2f} / {round(worst, 2) + 0.0:+.2f} | {ok} of "
                   f"{len(mean)} |")  # fmt: skip
    return out


def page_body(shipped: list[Row], rows: list[Row]) -> str:
    from tsreg_cli.sample.variations import SEEDS

    seeds = ", ".join(map(str, SEEDS))
    return "\n".join([
        "Every state `tsreg extract` finds, against the true nodes the generator placed "
        "(`tsreg_cli.sample`): the mean and the largest distance of the extracted nodes from the "
        "true ones, and the extracted length against the true length. Renders are seeded, so "
        "every number is deterministic.",
        "",
        "## The shipped recordings",
        "",
        "`sample_data/`, each recording with its own noise seed, against its `.truth.json`.",
        "",
        *SHIPPED,
        *(shipped_line(r) for r in shipped),
        "",
        "## Recordings unlike them, per scene class",
        "",
        f"`tsreg_cli.sample.variations`, each rendered with noise seeds {seeds} (the shipped "
        "scenes among them rendered again with those seeds).",
        "",
        *class_table(rows),
        "",
        "## Per recording and seed",
        "",
        *SCENES,
        *(scene_line(r) for r in rows),
    ])  # fmt: skip


def main(argv: Sequence[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=PAGE, help="the page to write")
    args = parser.parse_args(argv)
    page = Page(
        "python benchmarks/extract_accuracy.py", "Results: extraction accuracy", deterministic=True
    )
    shipped = measure_shipped()
    with tempfile.TemporaryDirectory() as tmp:
        rows = measure(Path(tmp))
    page.write(args.out, page_body(shipped, rows))


if __name__ == "__main__":
    main()
