"""The Markdown comparison report, assembled from the tables, the paper check and figure names."""

import re
from collections.abc import Sequence
from pathlib import PurePath

from tsreg_cli.pipeline import RunData
from tsreg_cli.report.comparisons import (
    demos_section,
    loop_section,
    prealign_section,
    settings_section,
)
from tsreg_cli.report.layers import layered, layers_table, limitations_lines
from tsreg_cli.report.paper import paper_check
from tsreg_cli.report.tables import (
    comparison_table,
    geometry_table,
    overview_table,
    run_label,
    space_rows,
)

MAX_VIOLATIONS = 5  # listed per space; the rest are counted

DEFINITIONS = """\
## What the columns mean

- **length before**: the test object's extracted length; **target length**: the last warp
  target's length; **played-back length**: the object's length at the end of `tsreg simulate`.
- **stretch demanded**: the largest distance between two held (or pinned) nodes over the arc
  length between them, minus 1; **compression demanded**: the largest 1 - distance / arc between
  held nodes at a release (cloth edges).
- **final shape error**: mean distance of the played-back nodes from the warp target.
- **grasp nodes**: the test node each arm grasps (L left, R right), per step.
- **extent along edge**: the shape's extent along the training's unfolding direction (the
  chord of its final state); minus the test edge's planar length it is the paper's "shrinks in
  x". **shift across edge**: the shape's mean offset across that direction from the test node
  the step leaves in place (pinned node, or the node of the arm that travels least while
  closed in the training): the paper's "shift in y". **held node moved**: how far that node
  is in the shape from where the test edge has it (0 when the step leaves it in place).
"""


def _safe(name: str, fallback: str) -> str:
    """``name`` with every run of characters a Markdown link or a shell would trip on as ``-``."""
    return re.sub(r"[^A-Za-z0-9_.-]+", "-", name).strip("-") or fallback


def figure_prefix(report_name: str) -> str:
    """What every figure of the report ``report_name`` is named after: its name without the
    suffix (``REPORT.md`` -> ``REPORT``), so two reports in one folder keep their own figures."""
    return _safe(PurePath(report_name).stem, "report")


def overview_name(report_name: str) -> str:
    """The overview figure's file name: ``REPORT.overview.png`` beside ``REPORT.md``."""
    return f"{figure_prefix(report_name)}.overview.png"


def figure_names(runs: Sequence[RunData], report_name: str) -> list[str]:
    """A distinct PNG file name per run, ``<report>.<run folder>.png``, none the overview's."""
    prefix = figure_prefix(report_name)
    names: list[str] = []
    taken = {overview_name(report_name)}
    for run in runs:
        stem = f"{prefix}.{_safe(run.name, 'run')}"
        name, k = f"{stem}.png", 2
        while name in names or name in taken:
            name, k = f"{stem}-{k}.png", k + 1
        names.append(name)
    return names


def _violations(run: RunData) -> list[str]:
    lines = []
    for space, data in run.spaces.items():
        if data.playback is None or not data.playback.violations:
            continue
        found = data.playback.violations
        lines.append(f"- {space}: {len(found)} violation(s)")
        for v in found[:MAX_VIOLATIONS]:
            lines.append(
                f"  - {v.kind} ({v.arm} arm, {v.program} line {v.line}, t = {v.time_s:.2f} s): "
                f"{v.message}"
            )
        if len(found) > MAX_VIOLATIONS:
            lines.append(f"  - ... and {len(found) - MAX_VIOLATIONS} more")
    return lines


def run_section(run: RunData, figure: str | None) -> str:
    s = run.summary
    rows = space_rows(run)
    parts = [
        f"## {s.experiment}: {run_label(run)}\n",
        f"Training `{s.train}`, test `{s.test}`; {s.kind.replace('_', ' ')}, {s.steps} step(s), "
        f"test object {s.object_length:.4f} m.\n",
        comparison_table(rows),
        "Where the last target (and the played-back object) lies against the test edge:\n",
        geometry_table(rows),
    ]
    fold = layered(run)
    if fold:
        parts.append("Layers (a fold lays part of the edge on the rest of it):\n")
        parts.append(layers_table(run))
    check = [] if fold else paper_check(run, rows)
    if check:
        parts.append("### Against the paper (section VI-A, cloth unfolding)\n")
        parts.append("\n\n".join(check) + "\n")
    limits = limitations_lines(run)
    if limits:
        parts.append("What the playback cannot model here:\n")
        parts.append("\n".join(limits) + "\n")
    violations = _violations(run)
    if violations:
        parts.append("Playback violations:\n")
        parts.append("\n".join(violations) + "\n")
    if figure is not None:
        parts.append(f"![{run.name}]({figure})\n")
    return "\n".join(parts)


def compose_report(
    runs: Sequence[RunData], figures: Sequence[str] | None, overview: str | None
) -> str:
    """The whole report; ``figures`` names one PNG per run (None: no figures)."""
    names = list(figures) if figures is not None else [None] * len(runs)
    parts = [
        "# tsreg comparison report: tangent space next to Cartesian space\n",
        f"{len(runs)} run(s). Every figure below is measured from the run folders.\n",
        overview_table(runs),
    ]
    if overview is not None:
        parts.append(f"![stretch and compression per run]({overview})\n")
    comparisons = [settings_section(runs), loop_section(runs), demos_section(runs)]
    parts += [c for c in (*comparisons, prealign_section(runs)) if c]
    parts += [run_section(run, name) for run, name in zip(runs, names, strict=True)]
    parts.append(DEFINITIONS)
    return "\n".join(parts)
