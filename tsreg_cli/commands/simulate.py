"""`tsreg simulate`: play a plan folder's .LS programs back against the test object."""

from pathlib import Path
from typing import TYPE_CHECKING, Annotated

import typer

from tsreg_cli.commands._common import info, progress_bar, reports_errors

if TYPE_CHECKING:
    from tsreg_cli.models import PlaybackReport


@reports_errors("simulate")
def simulate(
    plan_dir: Annotated[Path, typer.Argument(help="folder written by `tsreg plan`")],
    test: Annotated[Path, typer.Option("--test", help="NodeSet JSON of the test object")],
    out: Annotated[Path, typer.Option("--out", help="PlaybackReport JSON to write")],
    cell: Annotated[
        Path | None, typer.Option("--cell", help="cell.yaml (default: the built-in two-arm cell)")
    ] = None,
    plot: Annotated[
        Path | None, typer.Option("--plot", help="PNG of the object and grippers over time")
    ] = None,
    title: Annotated[
        str | None,
        typer.Option("--title", help="the run's name in the figure's title (default: PLAN_DIR)"),
    ] = None,
) -> None:
    """Parse the programs named in PLAN_DIR/manifest.json and play them back; exit 1 on fail."""
    from tsreg_cli.fileio import check_writable, load_model, save_model
    from tsreg_cli.models import Cell, NodeSet
    from tsreg_cli.plan.folder import MANIFEST, check_cell, check_test, plan_goal, read_plan
    from tsreg_cli.plan.gate import describe
    from tsreg_cli.simulate.playback import play_back

    manifest, programs, called = read_plan(plan_dir)
    cell_model = load_model(cell, Cell) if cell is not None else Cell()
    check_cell(manifest, cell_model, plan_dir / MANIFEST)
    start = load_model(test, NodeSet)
    check_test(manifest, start, test)
    goal = plan_goal(manifest)
    with progress_bar("playing back", 1) as progress:
        playback = play_back(programs, cell_model, start, goal, called=called, progress=progress)
    report = playback.report
    if plot is not None:
        check_writable(plot)  # it may name a program read above: refused before --out is written
    save_model(out, report)
    if plot is not None:
        from tsreg_cli.fileio import write_bytes
        from tsreg_cli.plotting import png_bytes
        from tsreg_cli.simulate.plot import playback_figure

        figure = playback_figure(
            playback,
            start,
            manifest.targets,
            cell_model.tolerances,
            run=title or str(plan_dir),
            space=manifest.space,
        )
        write_bytes(plot, png_bytes(figure))
    info(
        f"{report.verdict}: {report.duration_s:.1f} s played back, stretch {report.max_stretch:.2%}"
        f", compression {report.max_compression:.2%}, final shape "
        f"{report.final_mean_distance * 1000:.1f} mm from the target"
    )
    info(clearance_line(report))
    for v in report.violations:
        info(describe(v))
    if manifest.forced:
        for problem in manifest.problems:
            info(f"note: the plan was written with --force despite: {problem}")
    info(f"-> {out}")
    if report.verdict == "fail":
        from tsreg_cli.errors import PlaybackFailedError

        raise PlaybackFailedError(f"the playback failed; the report is complete ({out})")


def clearance_line(report: "PlaybackReport") -> str:
    """The smallest clearances and the largest wrist turn, for people."""
    parts = []
    for name, found in (("arms", report.arm_clearance), ("table", report.table_clearance)):
        if found is not None:
            parts.append(
                f"{name} {found.distance * 1000:.0f} mm ({found.between}, {found.time_s:.1f} s)"
            )
    parts.append(f"wrist turn up to {report.max_wrist_twist_deg:.0f} deg")
    return "clearance: " + ", ".join(parts)


def register(app: typer.Typer) -> None:
    app.command("simulate")(simulate)
