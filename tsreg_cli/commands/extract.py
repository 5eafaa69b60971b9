"""`tsreg extract`: a recorded RGB-D demonstration in, ordered nodes and key frames out; or, with
`--inspect`, what the recording holds."""

from pathlib import Path
from typing import TYPE_CHECKING, Annotated

import typer

if TYPE_CHECKING:
    from tsreg_cli.models.extract_config import ExtractConfig

from tsreg_cli.commands._common import info, progress_bar, reports_errors


@reports_errors("extract", out="folder", recordings=("recording",))
def extract(
    recording: Annotated[
        Path, typer.Argument(help="ROS 1 .bag, ROS 2 bag folder (sqlite3 or mcap) or .mcap file")
    ],
    out: Annotated[
        Path | None,
        typer.Option(
            "--out", help="folder for the *.nodes.json and demo.json (not with --inspect)"
        ),
    ] = None,
    config: Annotated[
        Path | None, typer.Option("--config", help="extract configuration, YAML or JSON")
    ] = None,
    plot: Annotated[
        bool, typer.Option("--plot", help="also write <state>.png: the nodes over the colour image")
    ] = False,
    inspect: Annotated[
        bool,
        typer.Option(
            "--inspect",
            help="print the topics, types, rates, encodings, colour/depth stamp offsets, "
            "transforms and markers of RECORDING, and write nothing",
        ),
    ] = False,
) -> None:
    """Write OUT/<state>.nodes.json for every recorded state, OUT/demo.json for a demonstration."""
    from tsreg_cli.errors import UsageError
    from tsreg_cli.fileio import load_model
    from tsreg_cli.models.extract_config import ExtractConfig

    if inspect and (out is not None or plot):
        given = " and ".join(o for o, on in (("--out", out is not None), ("--plot", plot)) if on)
        raise UsageError(f"--inspect writes nothing: {given} would be ignored")
    if not inspect and out is None:
        raise UsageError("--out is needed (the folder for the node sets), or --inspect")
    cfg = load_model(config, ExtractConfig) if config is not None else ExtractConfig()
    if inspect:
        _inspect(recording, cfg)
        return
    assert out is not None
    _extract(recording, cfg, out, plot)


def _inspect(recording: Path, cfg: "ExtractConfig") -> None:
    from tsreg_cli.extract.inspect import inspect_recording, report
    from tsreg_cli.extract.reader import open_recording

    with open_recording(recording) as rec:
        inspection = inspect_recording(rec, cfg)
    for line in report(inspection):
        typer.echo(line)


def _extract(recording: Path, cfg: "ExtractConfig", out: Path, plot: bool) -> None:
    from tsreg_cli.extract import extract as run
    from tsreg_cli.fileio import atomic_directory, save_model, write_bytes
    from tsreg_cli.pipeline import ExtractFolder

    with progress_bar("frames", 1) as bar:
        result = run(recording, cfg, bar)
    with atomic_directory(out) as tmp:
        folder = ExtractFolder(tmp)
        for name, nodes in zip(result.names, result.states, strict=True):
            save_model(folder.nodes(name), nodes)
        if result.demonstration is not None:
            folder.save_demonstration(result.demonstration)
        if plot:
            from tsreg_cli.extract.plot import overlay_png

            for view in result.views:
                write_bytes(tmp / f"{view.name}.png", overlay_png(view))
    steps = len(result.demonstration.steps) if result.demonstration else 0
    cameras = len(cfg.topics.cameras)
    seen = f"{result.frames} colour frames" + (f" of {cameras} cameras" if cameras > 1 else "")
    info(
        f"extracted {len(result.states)} states ({steps} steps) from {seen}: "
        f"{result.paired} paired with depth within {cfg.sync_tolerance_ms:g} ms by "
        f"{cfg.sync_stamps} time, {result.tracked_frames} tracked; into {out}"
    )


def register(app: typer.Typer) -> None:
    app.command("extract")(extract)
