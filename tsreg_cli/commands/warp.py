"""`tsreg warp`: training key frames -> test key frames and target shapes."""

from pathlib import Path
from typing import TYPE_CHECKING, Annotated

import typer

from tsreg_cli.commands._common import info, reports_errors
from tsreg_cli.commands._params import (
    RegistrationOptions,
    SpaceChoice,
    conflicts_with_file,
    given_parameters,
    parse_anchor,
    refuse,
    registration_options,
)

if TYPE_CHECKING:
    from tsreg_cli.models.registration import Space


@reports_errors("warp")
@registration_options
def warp(
    ctx: typer.Context,
    demo: Annotated[Path, typer.Argument(help="Demonstration JSON (training steps, key frames)")],
    test: Annotated[Path, typer.Argument(help="NodeSet JSON of the test object")],
    out: Annotated[Path, typer.Option("--out", help="Warp JSON file to write")],
    space: Annotated[
        SpaceChoice,
        typer.Option(
            "--space",
            help="tangent (the paper) or cartesian (the baseline of section III); with "
            "--registration, the file's space unless given",
        ),
    ] = SpaceChoice.tangent,
    registration: Annotated[
        Path | None,
        typer.Option(
            "--registration",
            help="reuse this Registration for step 1, and its parameters for every step; a "
            "registration option given with a different value than the file's is refused",
        ),
    ] = None,
    anchor: Annotated[
        str,
        typer.Option(
            "--anchor",
            help="tangent integration anchor: auto (the first pinned node; else, when several "
            "arms grasp, the grasp node that travels least in training; else the end far from "
            "the grasp), pinned, least-travel, far-end, or a node index",
        ),
    ] = "auto",
    observed: Annotated[
        list[Path] | None,
        typer.Option(
            "--observed",
            help="observed test state before step 2, 3, ... (repeat in order); unobserved steps "
            "start from the previous step's target",
        ),
    ] = None,
    plot: Annotated[
        Path | None,
        typer.Option("--plot", help="PNG figure of the warp (P.stepK.png for several steps)"),
    ] = None,
    title: Annotated[
        str | None,
        typer.Option(
            "--title", help="the run's name in the figure's title (default: DEMO -> TEST)"
        ),
    ] = None,
    *,
    options: RegistrationOptions,
) -> None:
    """Warp every step of DEMO onto the TEST object; write target shapes and key frames."""
    from tsreg_cli.arrays import nodes_array
    from tsreg_cli.fileio import load_model, save_model
    from tsreg_cli.models import Demonstration, NodeSet, Registration
    from tsreg_cli.registration import check_states, from_model
    from tsreg_cli.warp import warp_demonstration, warp_summary

    rule = parse_anchor(anchor)
    given = given_parameters(ctx, ("space", "anchor"))
    demonstration = load_model(demo, Demonstration)
    test_state = load_model(test, NodeSet)
    chosen: Space = "tangent" if space is SpaceChoice.tangent else "cartesian"
    params, reused = options.params, None
    if registration is not None:
        recorded = load_model(registration, Registration)
        if "space" in given and recorded.space != space.value:
            refuse(
                [
                    f"--space {space.value} conflicts with --registration {registration}, a "
                    f"{recorded.space}-space registration: give one or the other"
                ]
            )
        refuse(conflicts_with_file(options, recorded.params, registration))
        source = str(registration)
        check_states(
            source, recorded, nodes_array(demonstration.steps[0].before), nodes_array(test_state)
        )
        chosen, params, reused = recorded.space, recorded.params, from_model(recorded, source)
    problems = []
    if chosen == "cartesian" and "anchor" in given:
        problems.append(
            f"--anchor {anchor} applies to tangent space only, and the warp is in cartesian "
            "space (the fitted map moves every node)"
        )
    elif isinstance(rule, int) and not 0 <= rule < len(test_state.nodes):
        problems.append(f"--anchor {rule}: {test} has nodes 0 to {len(test_state.nodes) - 1}")
    elif rule == "pinned" and not test_state.pinned:
        problems.append(f"--anchor pinned: {test} has no pinned nodes")
    if observed and len(observed) >= len(demonstration.steps):
        problems.append(
            f"--observed given {len(observed)} time(s), but {demo} has "
            f"{len(demonstration.steps)} step(s): at most one state before each step after "
            "the first"
        )
    refuse(problems)
    states = [None, *(load_model(p, NodeSet) for p in observed or [])]
    result, outcomes = warp_demonstration(
        demonstration,
        test_state,
        chosen,
        params=params,
        anchor_rule=rule,
        observed=states,
        registration=reused,
    )
    if plot is not None:
        from tsreg_cli.fileio import write_bytes
        from tsreg_cli.pipeline import step_figures
        from tsreg_cli.plotting import png_bytes
        from tsreg_cli.warp.plot import warp_figure

        steps = len(result.steps)
        paths = step_figures(plot, steps)
        for k, (step, warped, outcome, path) in enumerate(
            zip(demonstration.steps, result.steps, outcomes, paths, strict=True), start=1
        ):
            figure = warp_figure(
                chosen,
                step,
                warped,
                outcome,
                run=title or f"{demo.name} -> {test.name}",
                step_number=k,
                steps=steps,
            )
            write_bytes(path, png_bytes(figure))
    lines = warp_summary(result)
    save_model(out, result)
    for line in lines:
        info(line)
    info(f"-> {out}")


def register(app: typer.Typer) -> None:
    app.command("warp")(warp)
