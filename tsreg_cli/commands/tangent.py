"""`tsreg tangent`: object state -> tangent-space representation."""

from pathlib import Path
from typing import Annotated

import typer

from tsreg_cli.commands._common import info, option_model, reports_errors
from tsreg_cli.commands._params import AngleScaleOpt, IndexScaleOpt, parse_anchor


@reports_errors("tangent")
def tangent(
    nodes: Annotated[Path, typer.Argument(help="NodeSet JSON file (ordered nodes, metres)")],
    out: Annotated[Path, typer.Option("--out", help="TangentSet JSON file to write")],
    anchor: Annotated[
        str,
        typer.Option(
            "--anchor",
            help="integration anchor: a node index, pinned (the first pinned node; an error when "
            "none is) or auto (the first pinned node, else node 0)",
        ),
    ] = "auto",
    index_scale: IndexScaleOpt = 10.0,
    angle_scale: AngleScaleOpt = 1.0,
) -> None:
    """Write each node's angle (table plane, from +x, unwrapped) and what integrates it back."""
    from tsreg_cli.errors import UsageError
    from tsreg_cli.fileio import load_model, save_model
    from tsreg_cli.models import NodeSet, TangentScaling
    from tsreg_cli.tangent import tangent_set

    rule = parse_anchor(anchor, allowed=("auto", "pinned"))
    scaling = option_model(TangentScaling, index_scale=index_scale, angle_scale=angle_scale)
    state = load_model(nodes, NodeSet)
    if rule == "pinned" and not state.pinned:
        raise UsageError(f"--anchor pinned: {nodes} has no pinned nodes")
    if isinstance(rule, int) and not 0 <= rule < len(state.nodes):
        raise UsageError(f"--anchor {rule}: {nodes} has nodes 0 to {len(state.nodes) - 1}")
    node = rule if isinstance(rule, int) else (state.pinned[0] if state.pinned else 0)
    result = tangent_set(state, node, scaling)
    save_model(out, result)
    info(
        f"{nodes}: {len(state.nodes)} nodes, length {result.length:.4f} m, dl {result.dl:.4f} m, "
        f"angles {min(result.angles_rad):.3f}..{max(result.angles_rad):.3f} rad -> {out}"
    )


def register(app: typer.Typer) -> None:
    app.command("tangent")(tangent)
