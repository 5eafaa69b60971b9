"""The comparison report: tangent next to Cartesian for every run, checked against the paper.

Pure functions of the runs :meth:`RunFolder.load_run` read (`tsreg_cli.pipeline`): ``geometry``
measures a shape against the test edge, ``tables`` turns each run into rows and Markdown tables,
``paper`` compares cloth runs with the paper, ``figures`` draws matplotlib Figures,
``document`` assembles the Markdown and ``render`` gives every file's bytes for the command to
write.
"""

from tsreg_cli.report.document import compose_report, figure_names, overview_name
from tsreg_cli.report.figures import overview_figure, run_figure
from tsreg_cli.report.geometry import EdgeGeometry, edge_geometry
from tsreg_cli.report.paper import paper_check
from tsreg_cli.report.render import render_report
from tsreg_cli.report.tables import SpaceRow, markdown_table, space_rows

__all__ = [
    "EdgeGeometry",
    "SpaceRow",
    "compose_report",
    "edge_geometry",
    "figure_names",
    "markdown_table",
    "overview_figure",
    "overview_name",
    "paper_check",
    "render_report",
    "run_figure",
    "space_rows",
]
