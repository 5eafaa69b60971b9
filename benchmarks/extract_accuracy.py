"""README's accuracy table: every recording of tsreg_cli.sample.variations, with each noise seed,
against its true nodes (mean and max node error, length error, per state).

    python benchmarks/extract_accuracy.py  # per scene class, then per recording (Markdown)

Renders every recording in a temporary folder (a few minutes on one core).
"""

import tempfile
from pathlib import Path
from typing import NamedTuple

import numpy as np


class Row(NamedTuple):
    group: str
    name: str
    what: str
    seed: int
    mean_mm: list[float]
    max_mm: list[float]
    length_pct: list[float]


def measure(folder: Path) -> list[Row]:
    from tsreg_cli.extract import extract
    from tsreg_cli.polyline import arc_length
    from tsreg_cli.sample.variations import SEEDS, VARIATIONS

    rows = []
    for v in VARIATIONS:
        for seed in SEEDS:
            path, plan = v.write(folder, seed)
            result = extract(path, v.config)
            means, maxes, lengths = [], [], []
            for got, want in zip(result.states, plan.states, strict=True):
                nodes = np.array(got.nodes)
                gap = np.linalg.norm(nodes - want, axis=1) * 1000.0
                means.append(float(gap.mean()))
                maxes.append(float(gap.max()))
                lengths.append(100.0 * (arc_length(nodes) / arc_length(want) - 1.0))
            rows.append(Row(v.group, v.name, v.what, seed, means, maxes, lengths))
    return rows


def _states(values: list[float], fmt: str) -> str:
    return ", ".join(format(x, fmt) for x in values)


def scene_table(rows: list[Row]) -> list[str]:
    out = ["| class | recording | what | seed | mean node error (mm) | max (mm) | length (%) |",
           "| :--- | :--- | :--- | ---: | :--- | :--- | :--- |"]  # fmt: skip
    for r in rows:
        out.append(f"| {r.group} | {r.name} | {r.what} | {r.seed} | {_states(r.mean_mm, '.1f')} "
                   f"| {_states(r.max_mm, '.1f')} | {_states(r.length_pct, '+.2f')} |")  # fmt: skip
    return out


def class_table(rows: list[Row]) -> list[str]:
    out = ["| class | recordings x seeds | states | mean node error (mm): mean / worst | "
           "max node error (mm): median / worst | length error (%): mean abs / worst | "
           "states within 5 mm and 2 % |",
           "| :--- | ---: | ---: | :--- | :--- | :--- | ---: |"]  # fmt: skip
    for group in dict.fromkeys(r.group for r in rows):
        mine = [r for r in rows if r.group == group]
        mean = np.concatenate([r.mean_mm for r in mine])
        peak = np.concatenate([r.max_mm for r in mine])
        length = np.concatenate([r.length_pct for r in mine])
        ok = int(np.sum((mean <= 5.0) & (np.abs(length) <= 2.0)))
        worst = length[np.argmax(np.abs(length))]
        out.append(f"| {group} | {len(mine)} | {len(mean)} | {mean.mean():.1f} / {mean.max():.1f} "
                   f"| {np.median(peak):.1f} / {peak.max():.1f} | {np.abs(length).mean():.2f} / "
                   f"{worst:+.2f} | {ok} of {len(mean)} |")  # fmt: skip
    return out


def main() -> None:
    with tempfile.TemporaryDirectory() as tmp:
        rows = measure(Path(tmp))
    print("\n".join([*class_table(rows), "", *scene_table(rows)]))


if __name__ == "__main__":
    main()
