"""`tsreg report`: the comparison report of `tsreg run` folders, tangent next to Cartesian."""

from pathlib import Path
from typing import Annotated

import typer

from tsreg_cli.commands._common import info, reports_errors


@reports_errors("report")
def report(
    runs: Annotated[list[Path], typer.Argument(help="`tsreg run` output folders")],
    out: Annotated[Path, typer.Option("--out", help="Markdown report to write")],
    figures: Annotated[
        bool,
        typer.Option(
            "--figures/--no-figures",
            help="PNG figures next to the report, named after it (REPORT.md: REPORT.overview.png "
            "and REPORT.<run folder>.png)",
        ),
    ] = True,
    cell: Annotated[
        Path | None,
        typer.Option(
            "--cell",
            help="cell.yaml the runs were played back in (the overview figure's tolerances)",
        ),
    ] = None,
) -> None:
    """Compare the spaces of every RUN folder; write the Markdown report OUT and its PNG figures.

    The figures are named after the report (OUT REPORT.md: REPORT.overview.png and
    REPORT.<run folder>.png beside it), so several reports can share one folder.
    """
    from tsreg_cli.fileio import check_writable, load_model, write_bytes
    from tsreg_cli.models.cell import Cell
    from tsreg_cli.pipeline import RunFolder
    from tsreg_cli.report import render_report

    tolerances = (Cell() if cell is None else load_model(cell, Cell)).tolerances
    files = render_report(
        [RunFolder(folder).load_run() for folder in runs],
        out.name,
        figures,
        [tolerances] * len(runs),
    )
    for name in files:
        check_writable(out.parent / name)  # all of them before the first is written
    for name, data in reversed(files.items()):  # the report last, once its figures are there
        write_bytes(out.parent / name, data)
    info(f"{len(runs)} run(s), {len(files) - 1} figure(s) -> {out}")


def register(app: typer.Typer) -> None:
    app.command("report")(report)
