"""docs/results/experiments.md and fold.md from the run folders `make experiments` and `make fold`
build: every number of the paper's experiments, read from the runs, none typed in.

    python benchmarks/experiments.py RUN_DIR [RUN_DIR ...] --out docs/results/experiments.md
    python benchmarks/experiments.py --fold RUN_DIR [RUN_DIR ...] --out docs/results/fold.md

(`make experiments` and `make fold` run these after their runs.) A run is named by what it ran
(the experiment, the settings, several demonstrations, --prealign, the loop), not by its folder,
so a run made anywhere else on the same inputs gives the same lines: ``run_lines`` lists them,
and tests/results/test_experiments_page.py checks the page with the runs the test suite makes.
Numbers are deterministic (no times): a line that changes means the experiment's outcome did.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from benchmarks.results import RESULTS, Page
from tsreg_cli.fileio import load_model
from tsreg_cli.models.nodes import Arm
from tsreg_cli.models.registration import Registration, Space
from tsreg_cli.models.report import Clearance, PlaybackReport
from tsreg_cli.pipeline import RunData, RunFolder, experiment_name, ordered_spaces
from tsreg_cli.report import SpaceRow, space_rows
from tsreg_cli.report.paper import paper_finding
from tsreg_cli.tangent.spatial import LAYER_LENGTH, layered_length

AUTHORS, TEXT, CUSTOM = "authors' settings", "paper's text", "custom settings"
SPACE_NAME: dict[Space, str] = {"tangent": "tangent", "cartesian": "Cartesian"}


@dataclass(frozen=True)
class Run:
    """One run folder as the page reads it."""

    data: RunData
    registrations: dict[Space, Registration | None]
    test_states: int  # the states the test recording observed (several: a closed-loop one)

    @classmethod
    def load(cls, root: Path) -> Run:
        folder = RunFolder(root)
        data = folder.load_run()
        registrations: dict[Space, Registration | None] = {}
        for space in data.spaces:
            path = folder.space(space).registration
            registrations[space] = load_model(path, Registration) if path.is_file() else None
        return cls(data, registrations, len(folder.test_states()))

    @property
    def experiment(self) -> str:
        """``<scene>/<test>`` from the recordings (the summary's name is the folder's in the
        Makefile's runs: text/rope_knot/test)."""
        summary = self.data.summary
        return experiment_name(Path(summary.train), Path(summary.test))

    @property
    def settings(self) -> str:
        """The authors' settings (normalised, Cartesian in the plane) or the paper's text."""
        params = self.data.params
        if params is None:
            return CUSTOM
        if params.normalize and params.cartesian == "2d":
            return AUTHORS
        if not params.normalize and params.cartesian == "3d":
            return TEXT
        return CUSTOM

    @property
    def prealigned(self) -> bool:
        return self.data.params is not None and self.data.params.prealign

    @property
    def plain(self) -> bool:
        """One demonstration and a test recording of one state (not a closed-loop one)."""
        return not self.data.summary.demonstrations and self.test_states == 1

    @property
    def label(self) -> str:
        """The experiment and what sets this run apart."""
        summary = self.data.summary
        marks = [] if self.settings == AUTHORS else [self.settings]
        if summary.demonstrations:
            marks.append(f"{len(summary.demonstrations)} demonstrations")
        if self.prealigned:
            marks.append("--prealign")
        if summary.steps > 1:
            marks.append(f"{summary.loop} loop")
        return f"{self.experiment} ({', '.join(marks)})" if marks else self.experiment

    @property
    def trained_layers(self) -> float:
        """Metres of the object the training's last state lays on itself (0: no training)."""
        demo = self.data.demonstration
        return 0.0 if demo is None else layered_length(np.asarray(demo.steps[-1].after.nodes))

    @property
    def layered(self) -> bool:
        """A fold: the training lays the object on itself."""
        return self.trained_layers > LAYER_LENGTH

    def report(self, space: Space) -> PlaybackReport | None:
        return self.data.spaces[space].playback

    def spatial(self, space: Space) -> bool:
        """Whether the space registered in 3-D (index, yaw, pitch): the 3-D tangent space."""
        registration = self.registrations.get(space)
        return space == "tangent" and registration is not None and len(registration.moving[0]) == 3


# numbers: rounded first, so that a -0.0 never prints as "-0.00"
def pct(x: float, signed: bool = True) -> str:
    value = round(100.0 * x, 2) + 0.0
    return f"{value:+.2f}" if signed else f"{value:.2f}"


def mm(x: float) -> str:
    return f"{round(1000.0 * x, 1) + 0.0:.1f}"


def cm(x: float, signed: bool = True) -> str:
    value = round(100.0 * x, 1) + 0.0
    return f"{value:+.1f}" if signed else f"{value:.1f}"


def cell(text: str) -> str:
    return text.replace("|", "\\|").replace("\n", " ")


def line(values: Sequence[str]) -> str:
    return "| " + " | ".join(cell(v) for v in values) + " |"


def table(header: Sequence[str], lines: Sequence[str]) -> str:
    align = ["---:" if h.endswith(")") else ":---" for h in header]
    return "\n".join([line(header), "| " + " | ".join(align) + " |", *lines]) + "\n"


def _grasps(per_step: Sequence[Mapping[Arm, int]]) -> str:
    return "; ".join(
        ", ".join(f"{arm[0].upper()}{node}" for arm, node in sorted(step.items())) or "-"
        for step in per_step
    )


def _violations(report: PlaybackReport | None) -> str:
    if report is None:
        return "no playback"
    kinds = [v.kind for v in report.violations]
    said = [f"{v.kind}: {v.message}" for v in report.violations if v.kind != "forced"]
    if "forced" in kinds:
        said.insert(0, "forced (the plan's gate found problems)")
    return "; ".join(dict.fromkeys(said)) or "-"


OUTCOME = ["run", "space", "verdict", "object (m)", "stretch (%)", "compression (%)",
           "target length (%)", "played-back length (%)", "final shape error (mm)",
           "grasp nodes per step", "violations"]  # fmt: skip


def outcome_lines(run: Run) -> list[str]:
    """Per space: verdict, demanded stretch and compression, lengths, shape error, grasps."""
    out = []
    for space, data in ordered_spaces(run.data).items():
        s = data.summary
        name = SPACE_NAME[space] + (" (3-D)" if run.spatial(space) else "")
        out.append(line([
            run.label, name, f"**{s.verdict}**", f"{run.data.summary.object_length:.3f}",
            pct(s.max_stretch, False), pct(s.max_compression, False),
            pct(s.target_length_change), pct(s.final_length_change), mm(s.final_mean_distance),
            _grasps(s.grasp_nodes), _violations(data.playback),
        ]))  # fmt: skip
    return out


CLEARANCE = ["run", "space", "arm-arm (mm)", "between", "link-table (mm)", "which"]


def _clearance(c: Clearance | None) -> tuple[str, str]:
    return ("-", "-") if c is None else (mm(c.distance), f"{c.between}, at {c.time_s:.2f} s")


def clearance_lines(run: Run) -> list[str]:
    """Per space: the smallest distances the playback measured, and between what."""
    out = []
    for space in ordered_spaces(run.data):
        report = run.report(space)
        arms = _clearance(report.arm_clearance if report else None)
        table_ = _clearance(report.table_clearance if report else None)
        out.append(line([run.label, SPACE_NAME[space], *arms, *table_]))
    return out


CLOTH = ["run", "space", "shape", "extent along the edge - test edge (cm)",
         "shift across the edge (cm)", "held node moved (cm)"]  # fmt: skip


def cloth_lines(run: Run) -> list[str]:
    """Unfolded cloth runs: the target's and the played-back edge's change along the unfolding
    direction and shift across it (the paper's x and y)."""
    if run.data.summary.kind != "cloth_edge" or run.layered:
        return []
    out = []
    rows: list[SpaceRow] = space_rows(run.data)
    for row in rows:
        for what, g in (("target", row.target), ("played back", row.final)):
            if g is None:
                continue
            out.append(line([
                run.label, SPACE_NAME[row.space], what, cm(g.along_change), cm(g.cross_shift),
                cm(g.held_moved, False),
            ]))  # fmt: skip
    return out


FOLD = ["run", "space", "verdict", "training layered (cm)", "target layered (cm)",
        "played back layered (cm)", "place key frames' height (mm)", "target height range (mm)",
        "held corner moved: target, played back (cm)", "final shape error (mm)", "stretch (%)",
        "target length (%)"]  # fmt: skip


def fold_lines(run: Run) -> list[str]:
    """Folding runs: what the training, the target and the playback lay on itself, how high the
    place key frames are and whether the held corner stays put."""
    if not run.layered:
        return []
    held = {r.space: r for r in space_rows(run.data)}
    out = []
    for space, data in ordered_spaces(run.data).items():
        last = data.warp.steps[-1]
        target = np.asarray(last.target.nodes)
        places = [f"{k.arm[0].upper()} {mm(k.position[2])}" for k in last.keyframes
                  if k.label == "place"]  # fmt: skip
        report, s, row = data.playback, data.summary, held[space]
        moved = [cm(g.held_moved, False) for g in (row.target, row.final) if g is not None]
        out.append(line([
            run.label, SPACE_NAME[space] + (" (3-D)" if run.spatial(space) else ""),
            f"**{s.verdict}**", cm(run.trained_layers, False), cm(layered_length(target), False),
            cm(report.final_layered_length, False) if report else "-",
            ", ".join(places) or "-", mm(float(np.ptp(target[:, 2]))),
            ", ".join(moved), mm(s.final_mean_distance), pct(s.max_stretch, False),
            pct(s.target_length_change),
        ]))  # fmt: skip
    return out


LOOP = ["run", "steps planned on an observed state", "space", "verdict", "final shape error (mm)",
        "grasp nodes per step", "violations"]  # fmt: skip


def loop_lines(run: Run) -> list[str]:
    """Runs of several steps: which steps were planned on an observed state, and the outcome."""
    summary = run.data.summary
    if summary.steps < 2:
        return []
    steps = ", ".join(map(str, summary.observed_steps))
    return [
        line(
            [
                run.label,
                steps,
                SPACE_NAME[space],
                f"**{data.summary.verdict}**",
                mm(data.summary.final_mean_distance),
                _grasps(data.summary.grasp_nodes),
                _violations(data.playback),
            ]
        )
        for space, data in ordered_spaces(run.data).items()
    ]


RANKING = ["run", "rank (n)", "demonstration", "direction mismatch (deg)", "CPD cost per node",
           "test nodes reversed"]  # fmt: skip


def ranking_lines(run: Run) -> list[str]:
    """Several demonstrations: how each ranked against the test state (the first is chosen)."""
    return [
        line(
            [
                run.label,
                str(d.rank),
                Path(d.recording).name,
                f"{d.direction_mismatch_deg:.1f}",
                f"{d.cost:.3f}",
                "yes" if d.reversed else "no",
            ]
        )
        for d in run.data.summary.demonstrations
    ]


EXPERIMENTS, FOLDING_PAGE = "experiments.md", "fold.md"


def run_lines(root: Path) -> dict[str, list[str]]:
    """Every table line the pages (by file name) have for the run folder ``root``: what
    tests/results/test_experiments_page.py checks."""
    run = Run.load(root)
    found = {
        EXPERIMENTS: [
            *outcome_lines(run),
            *clearance_lines(run),
            *cloth_lines(run),
            *loop_lines(run),
            *ranking_lines(run),
        ]
    }
    if run.layered:
        found[FOLDING_PAGE] = [*fold_lines(run), *outcome_lines(run), *clearance_lines(run)]
    return found


PREALIGN = ["run", "demonstration turned (deg)", "space", "verdict", "final shape error (mm)",
            "plain run: verdict", "plain run: final shape error (mm)"]  # fmt: skip


def prealign_lines(runs: Sequence[Run]) -> list[str]:
    """Each --prealign run next to the plain run of its test (same settings), when there is one."""
    plain = {(r.experiment, r.settings): r for r in runs if r.plain and not r.prealigned}
    out = []
    for run in runs:
        other = plain.get((run.experiment, run.settings))
        if not run.prealigned or other is None:
            continue
        for space, data in ordered_spaces(run.data).items():
            alignment = data.warp.steps[0].alignment
            turn = alignment.rotation_deg if alignment is not None else 0.0
            theirs = other.data.spaces.get(space)
            out.append(line([
                run.label, f"{round(turn, 1) + 0.0:+.1f}", SPACE_NAME[space],
                f"**{data.summary.verdict}**", mm(data.summary.final_mean_distance),
                theirs.summary.verdict if theirs else "-",
                mm(theirs.summary.final_mean_distance) if theirs else "-",
            ]))  # fmt: skip
    return out


def _figures(run: Run, space: Space) -> str:
    """A cell of the paper's table: verdict, the demand, the target's length, the shape error."""
    data = run.data.spaces.get(space)
    if data is None:
        return "-"
    s = data.summary
    demand = (
        f"compression {pct(s.max_compression, False)} %"
        if s.max_compression > s.max_stretch
        else f"stretch {pct(s.max_stretch, False)} %"
    )
    text = (
        f"**{s.verdict}**{' (3-D)' if run.spatial(space) else ''}: {demand}, target "
        f"{pct(s.target_length_change)} %, {mm(s.final_mean_distance)} mm from it"
    )
    report = data.playback
    if run.layered and report is not None:
        text += (
            f", {cm(report.target_layered_length, False)} cm laid on the bottom layer "
            f"({cm(report.final_layered_length, False)} played back)"
        )
    elif run.data.summary.kind == "cloth_edge":
        row = next(r for r in space_rows(run.data) if r.space == space)
        text += f", along {cm(row.target.along_change)} cm, across {cm(row.target.cross_shift)} cm"
    return text


FOLDING = "folding succeeds (abstract; Fig. 1, task 1)"


def _paper(experiment: str) -> str:
    said = {SPACE_NAME[s]: paper_finding(experiment, s) for s in ("tangent", "cartesian")}
    found = [f"{name}: {text}" for name, text in said.items() if text != "-"]
    if not found and experiment.startswith("cloth_fold/"):
        return FOLDING
    return "; ".join(found) or "-"


def paper_table(runs: Sequence[Run]) -> str:
    """The paper's experiments: each space under the authors' settings and the paper's text."""
    chosen: dict[str, dict[str, Run]] = {}
    for run in runs:  # plain runs; a pre-aligned one only where the experiment has no other
        if not run.plain:
            continue
        found = chosen.setdefault(run.experiment, {})
        if run.settings not in found or (found[run.settings].prealigned and not run.prealigned):
            found[run.settings] = run
    header = ["experiment", "the paper"] + [
        f"{SPACE_NAME[space]}, {settings}"
        for space in ("tangent", "cartesian")
        for settings in (AUTHORS, TEXT)
    ]
    lines = []
    for experiment, by in chosen.items():
        cells = [experiment + (" (--prealign)" if any(r.prealigned for r in by.values()) else "")]
        cells.append(_paper(experiment))
        for space in ("tangent", "cartesian"):
            for settings in (AUTHORS, TEXT):
                given = by.get(settings)
                cells.append(_figures(given, space) if given is not None else "-")
        lines.append(line(cells))
    return table(header, lines)


def _section(title: str, text: str, header: Sequence[str], lines: Sequence[str]) -> str:
    if not lines:
        return ""
    return f"## {title}\n\n{text}\n\n{table(header, lines)}\n"


def _all(runs: Sequence[Run], of: Callable[[Run], list[str]]) -> list[str]:
    return [x for run in runs for x in of(run)]


MEASURES = (
    "Measured on the playback of each run's programs in the default cell: the verdict; the "
    "largest stretch (distance between held or pinned nodes over the arc length between them, "
    "minus 1; tolerance 1 %) and compression (cloth, at a release; tolerance 2 %) the grippers "
    "demand; the last warp target's length and the played-back object's against the test "
    "object; the mean distance of the played-back nodes from the last target (tolerance 20 mm)."
)


def experiments_page(runs: Sequence[Run]) -> str:
    parts = [
        "Runs of `make experiments` (pipelines.mk) over `sample_data/`: each experiment under "
        "tsreg's defaults, the authors' settings (each set normalised, the Cartesian baseline in "
        "the table plane), and under the paper's text read literally (`--no-normalize --tol "
        "1e-5`, Cartesian `--cartesian 3d`); two straightening demonstrations, `--prealign`, and "
        "the closed-loop knot closed and open loop. The folding runs are detailed in "
        "[fold.md](fold.md). " + MEASURES + "\n",
        "## The paper's experiments\n\nCloth: the target edge's extent along the training's "
        "unfolding direction against the test edge's length, and its mean shift across it (the "
        "paper's x and y).\n\n" + paper_table(runs),
        _section("Every run", "One line per run and space.", OUTCOME, _all(runs, outcome_lines)),
        _section(
            "Smallest clearances",
            "The smallest distances the playback measured: arm-arm between the two arms' links, "
            "link-table between the table top and any link, wrist or gripper body, each with "
            "what came closest and when. The default cell asks for 50 mm and 20 mm.",
            CLEARANCE,
            _all(runs, clearance_lines),
        ),
        _section(
            "Cloth edges",
            "The last target and the played-back edge against the test edge, in the frame of "
            "the training's unfolding direction; layered: how much of the edge lies on itself.",
            CLOTH,
            _all(runs, cloth_lines),
        ),
        _section(
            "Closed loop and several steps",
            "Steps planned on an observed state (the test recording's state before the step); "
            "the others on the previous step's predicted target.",
            LOOP,
            _all(runs, loop_lines),
        ),
        _section(
            "Several demonstrations",
            "Each demonstration's first state registered onto the test state in tangent space, "
            "ranked by the direction mismatch (rank 1 is the one the run warped from).",
            RANKING,
            _all(runs, ranking_lines),
        ),
        _section(
            "Rigid pre-alignment",
            "Each `--prealign` run next to the run of the same test and settings without it.",
            PREALIGN,
            prealign_lines(runs),
        ),
    ]
    return "\n".join(p for p in parts if p)


def fold_page(runs: Sequence[Run]) -> str:
    parts = [
        "Runs of `make fold` (pipelines.mk): the folding training extracted from its recording, "
        "each test cloth pre-aligned (`--prealign`), both spaces. " + MEASURES + "\n",
        _section(
            "Layers",
            "Layered: the length of the edge lying over another part of it (a top layer); the "
            "place key frames' heights above the table; the target's height range.",
            FOLD,
            _all(runs, fold_lines),
        ),
        _section("Every run", "One line per run and space.", OUTCOME, _all(runs, outcome_lines)),
        _section(
            "Smallest clearances",
            "Arm-arm and link-table, as in [experiments.md](experiments.md).",
            CLEARANCE,
            _all(runs, clearance_lines),
        ),
    ]
    return "\n".join(p for p in parts if p)


def main(argv: Sequence[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("runs", nargs="+", type=Path, help="run folders, in the page's order")
    parser.add_argument("--fold", action="store_true", help="the folding page (make fold)")
    parser.add_argument("--out", type=Path, help="default: docs/results/{experiments,fold}.md")
    parser.add_argument("--command", default="", help="the command to name in the header")
    args = parser.parse_args(argv)
    command = args.command or ("make fold" if args.fold else "make experiments")
    title = "Results: cloth folding" if args.fold else "Results: the paper's experiments"
    page = Page(command, title, deterministic=True)
    runs = [Run.load(root) for root in args.runs]
    out = args.out or RESULTS / (FOLDING_PAGE if args.fold else EXPERIMENTS)
    page.write(out, fold_page(runs) if args.fold else experiments_page(runs))


if __name__ == "__main__":
    main()
