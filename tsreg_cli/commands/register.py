"""`tsreg register`: CPD of a training state onto a test state -> correspondence."""

from pathlib import Path
from typing import Annotated

import typer

from tsreg_cli.commands._common import info, progress_bar, reports_errors
from tsreg_cli.commands._params import (
    RegistrationOptions,
    SpaceChoice,
    SpaceOpt,
    registration_options,
)


@reports_errors("register")
@registration_options
def register_command(
    train: Annotated[Path, typer.Argument(help="training NodeSet JSON (the moving set)")],
    test: Annotated[Path, typer.Argument(help="test NodeSet JSON (the fixed set)")],
    out: Annotated[Path, typer.Option("--out", help="Registration JSON file to write")],
    space: SpaceOpt = SpaceChoice.tangent,
    *,
    options: RegistrationOptions,
) -> None:
    """Register TRAIN onto TEST; write the N_test x M_train correspondence (rows sum to 1)."""
    import numpy as np

    from tsreg_cli.fileio import load_model, save_model
    from tsreg_cli.models import NodeSet
    from tsreg_cli.registration import Pins, register_pair, to_model
    from tsreg_cli.registration.wording import orientation_line

    params = options.params
    train_state, test_state = load_model(train, NodeSet), load_model(test, NodeSet)
    with progress_bar("CPD iterations", params.max_iter) as bar:
        pair = register_pair(
            space.value,
            np.asarray(train_state.nodes, dtype=np.float64),
            np.asarray(test_state.nodes, dtype=np.float64),
            params,
            bar,
            pins=Pins(train_state.pinned, test_state.pinned),
        )
    outcome = pair.outcome
    save_model(out, to_model(outcome, params))
    matches = outcome.matches
    sharp = float(np.maximum.reduceat(matches.weights, matches.indptr[:-1]).mean())
    kernel = f"rank-{outcome.rank} low-rank" if outcome.kernel == "low-rank" else outcome.kernel
    info(
        f"{space.value} registration: {len(train_state.nodes)} training onto "
        f"{len(test_state.nodes)} test nodes, {outcome.iterations} iterations, "
        f"{'converged' if outcome.converged else 'NOT converged (iteration cap)'}, "
        f"sigma2 {outcome.sigma2:.4g}, {kernel} kernel, mean peak correspondence "
        f"{sharp:.3f} ({matches.weights.size} of {matches.shape[0] * matches.shape[1]} entries "
        "kept)"
    )
    info(f"  {orientation_line(pair, params)}")
    info(f"-> {out}")


def register(app: typer.Typer) -> None:
    app.command("register")(register_command)
