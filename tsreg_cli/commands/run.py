"""`tsreg run`: every stage on a training recording (or the best of several) and a test
recording, in one or both spaces."""

import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from enum import StrEnum
from pathlib import Path
from typing import TYPE_CHECKING, Annotated

import typer

if TYPE_CHECKING:
    from tsreg_cli.models.run import RunSummary
    from tsreg_cli.pipeline import Stage, StageReporter

from tsreg_cli.commands._common import info, reports_errors
from tsreg_cli.commands._params import RegistrationOptions, registration_options


class SpacesChoice(StrEnum):
    tangent = "tangent"
    cartesian = "cartesian"
    both = "both"


def default_config(recording: Path) -> Path | None:
    """``extract.yaml`` beside a recording, when there is one."""
    candidate = recording.parent / "extract.yaml"
    return candidate if candidate.is_file() else None


def config_paths(
    train: Path, test: Path, both: Path | None, train_config: Path | None, test_config: Path | None
) -> tuple[Path | None, Path | None]:
    """The extract config of each recording: its own option, else ``--config``, else
    ``extract.yaml`` beside it; the test falls back to the training's. None: the defaults."""
    from tsreg_cli.errors import UsageError

    if both is not None and train_config is not None and test_config is not None:
        raise UsageError("--config would be used for neither recording: --train-config and "
                         "--test-config are both given")  # fmt: skip
    train_path = train_config or both or default_config(train)
    beside_test = default_config(test)
    if beside_test is not None and beside_test == default_config(train):
        beside_test = None  # the same file, already the training's
    return train_path, test_config or both or beside_test or train_path


def stage_lines(
    emit: Callable[[str], None] = info, clock: Callable[[], float] = time.perf_counter
) -> "StageReporter":
    """A line when a stage starts (``[3/8] warp tangent ...``) and one with the stage's own
    duration when it has ended (``[3/8] warp tangent: 0.4 s``); a failed stage has no end line."""

    @contextmanager
    def lines(stage: "Stage") -> Iterator[None]:
        counter = f"[{stage.number}/{stage.total}] {stage.name}"
        emit(f"{counter} {stage.detail} ..." if stage.detail else f"{counter} ...")
        started = clock()
        yield
        emit(f"{counter}: {clock() - started:.1f} s")

    return lines


def _ranking_lines(summary: "RunSummary") -> list[str]:
    lines = [
        f"{len(summary.demonstrations)} demonstrations ranked by direction mismatch (mean angle "
        "between matched test and training nodes):"
    ]
    for d in summary.demonstrations:
        chosen = "  <- chosen" if d.rank == 1 else ""
        lines.append(
            f"  {d.rank}. {d.recording}: {d.direction_mismatch_deg:.1f} deg, CPD cost "
            f"{d.cost:.3f}{', test reversed' if d.reversed else ''}{chosen}"
        )
    return lines


def _loop_line(summary: "RunSummary") -> str:
    observed = ", ".join(str(k) for k in summary.observed_steps)
    return (
        f"{summary.loop} loop: step(s) {observed} of {summary.steps} planned on a state the test "
        "recording observed, the others on the previous step's prediction"
    )


@reports_errors("run", out="folder", recordings=("recordings",))
@registration_options
def run(
    recordings: Annotated[
        list[Path],
        typer.Argument(
            help="TRAIN [TRAIN ...] TEST: one or more training recordings (.bag, ROS 2 bag, "
            ".mcap; with several, the one that registers best onto the test is used), then the "
            "test recording",
        ),
    ],
    out: Annotated[Path, typer.Option("--out", help="folder for every intermediate file")],
    space: Annotated[
        SpacesChoice, typer.Option("--space", help="tangent, cartesian or both side by side")
    ] = SpacesChoice.both,
    config: Annotated[
        Path | None,
        typer.Option(
            "--config",
            help="extract config of both recordings (default: extract.yaml beside "
            "each, else beside TRAIN)",
        ),
    ] = None,
    train_config: Annotated[
        Path | None,
        typer.Option("--train-config", help="extract config of the training recording(s) only"),
    ] = None,
    test_config: Annotated[
        Path | None, typer.Option("--test-config", help="extract config of TEST only")
    ] = None,
    cell: Annotated[
        Path | None, typer.Option("--cell", help="cell.yaml (default: the built-in two-arm cell)")
    ] = None,
    open_loop: Annotated[
        bool,
        typer.Option(
            "--open-loop",
            help="plan every step after the first on the previous step's prediction, even where "
            "the test recording observed the object (default: closed loop where it did)",
        ),
    ] = False,
    *,
    options: RegistrationOptions,
) -> None:
    """Extract, warp, plan and play back TRAIN -> TEST; every intermediate file stays in OUT.

    Exit 0 when every requested space's playback passes, 1 when one fails (the run folder is
    complete all the same) or a stage fails, 2 for a missing, unreadable or invalid input
    (a recording included) or options (`tsreg --help` lists every exit code).
    """
    from tsreg_cli.errors import PlaybackFailedError, UsageError
    from tsreg_cli.fileio import load_model
    from tsreg_cli.models.cell import Cell
    from tsreg_cli.models.extract_config import ExtractConfig
    from tsreg_cli.pipeline import ExtractConfigs, RunFolder, RunSettings, run_pair

    if len(recordings) < 2:
        raise UsageError(
            f"expected TRAIN... TEST: at least a training and a test recording, got "
            f"{len(recordings)}"
        )
    *trains, test = recordings
    train = trains[0]
    paths = config_paths(train, test, config, train_config, test_config)
    defaulted = [p for p, given in zip(paths, (train_config, test_config), strict=True)
                 if p is not None and config is None and given is None]  # fmt: skip
    if paths[0] == paths[1] and defaulted:
        info(f"using extract config {paths[0]}")
    elif paths[0] != paths[1]:
        for role, path in zip(("train", "test"), paths, strict=True):
            if path in defaulted:
                info(f"using extract config {path} for {role}")
    loaded = [load_model(p, ExtractConfig) if p else ExtractConfig() for p in paths]
    extract_config: ExtractConfig | ExtractConfigs = (
        loaded[0] if paths[0] == paths[1] else ExtractConfigs(*loaded)
    )
    cell_model = load_model(cell, Cell) if cell is not None else Cell()
    spaces = ["tangent", "cartesian"] if space is SpacesChoice.both else [space.value]

    started = time.perf_counter()
    summary = run_pair(
        trains,
        test,
        out,
        spaces,  # type: ignore[arg-type]
        RunSettings(extract_config, cell_model, options.params, "open" if open_loop else "closed"),
        on_stage=stage_lines(),
    )
    info(
        f"{summary.experiment}: {summary.kind}, {summary.steps} step(s), test object "
        f"{summary.object_length:.3f} m, {time.perf_counter() - started:.1f} s in all"
    )
    for line in _ranking_lines(summary) if summary.demonstrations else []:
        info(line)
    if summary.steps > 1:
        info(_loop_line(summary))
    for s in summary.spaces:
        forced = " (FORCED despite problems: not safe to run)" if s.forced else ""
        info(
            f"  {s.space:9s} {s.verdict.upper():4s}  stretch {s.max_stretch:+.2%}  compression "
            f"{s.max_compression:.2%}  target length {s.target_length_change:+.2%}  final shape "
            f"{s.final_mean_distance * 1000:.1f} mm from target  programs: "
            f"{', '.join(s.programs)}{forced}"
        )
    info(f"-> {RunFolder(out).summary}")
    failed = [s.space for s in summary.spaces if s.verdict == "fail"]
    if failed:
        raise PlaybackFailedError(
            f"the playback of the {' and the '.join(failed)} space failed; the run folder is "
            f"complete ({RunFolder(out).summary})"
        )


def register(app: typer.Typer) -> None:
    app.command("run")(run)
