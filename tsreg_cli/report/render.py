"""The report and its figures as named file contents, for the commands to write."""

from collections.abc import Sequence

from tsreg_cli.models.cell import Tolerances
from tsreg_cli.pipeline import RunData
from tsreg_cli.report.document import compose_report, figure_names, overview_name


def render_report(
    runs: Sequence[RunData],
    report_name: str,
    figures: bool,
    tolerances: Sequence[Tolerances],
) -> dict[str, bytes]:
    """File name (beside the report) -> bytes: the Markdown report, then each figure's PNG.

    The figures are named after the report (``REPORT.md``: ``REPORT.overview.png``,
    ``REPORT.<run folder>.png``), so reports written into one folder do not share figures.

    tolerances : one per run, of the cell it was played back in (drawn in the overview).
    """
    names = figure_names(runs, report_name) if figures else None
    overview = overview_name(report_name) if figures else None
    files = {report_name: compose_report(runs, names, overview).encode("utf-8")}
    if names is not None:
        from tsreg_cli.plotting import png_bytes
        from tsreg_cli.report.figures import overview_figure, run_figure

        for name, run in zip(names, runs, strict=True):
            files[name] = png_bytes(run_figure(run))
        if overview is not None:
            files[overview] = png_bytes(overview_figure(runs, tolerances))
    return files
