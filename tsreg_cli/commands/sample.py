"""`tsreg sample`: write the sample recordings (seeded, deterministic) with their sidecars."""

from pathlib import Path
from typing import TYPE_CHECKING, Annotated

import typer

from tsreg_cli.commands._common import info, progress_bar, reports_errors

if TYPE_CHECKING:
    from tsreg_cli.sample.scenes import ScenePlan


@reports_errors("sample", out="collection")
def sample(
    out: Annotated[Path, typer.Option("--out", help="folder to write the recordings into")],
    only: Annotated[
        list[str] | None,
        typer.Option(
            "--only", help="GROUP/NAME of one recording (repeatable), e.g. rope_knot/train"
        ),
    ] = None,
) -> None:
    """Render the rope straightening, rope knotting, cloth unfolding and cloth folding recordings
    into OUT.

    Every recording gets a ground-truth sidecar NAME.truth.json (true nodes of each state) and
    every group an extract.yaml matching its scene; the cloth folding training also NAME.truth/,
    the demonstration and states as a perfect extraction gives them.
    """
    import yaml

    from tsreg_cli.errors import UsageError
    from tsreg_cli.fileio import atomic_entry, dump_model, write_text
    from tsreg_cli.sample import CONFIGS, SAMPLES, write_sample

    chosen = [s for s in SAMPLES if not only or f"{s.group}/{s.name}" in only]
    unknown = sorted(set(only or []) - {f"{s.group}/{s.name}" for s in SAMPLES})
    if unknown:
        known = ", ".join(f"{s.group}/{s.name}" for s in SAMPLES)
        raise UsageError(f"--only: unknown recording(s) {unknown}; known: {known}")
    for group in sorted({s.group for s in chosen}):
        config = CONFIGS[group].model_dump(mode="json", exclude_defaults=True)
        write_text(out / group / "extract.yaml", yaml.safe_dump(config, sort_keys=False))
        for s in (s for s in chosen if s.group == group):
            target = out / group / s.filename
            frames = len(s.scene().frames)
            # rendered into a private folder; the old recording stays until the new one replaces
            # it in one rename (a ROS 2 folder too)
            with progress_bar(f"{group}/{s.name}", frames) as bar, atomic_entry(target) as tmp:
                count = [0]

                def tick(count: list[int] = count, frames: int = frames) -> None:
                    count[0] += 1
                    bar(count[0], frames)

                sidecar = write_sample(s, tmp, tick)
            write_text(out / group / f"{s.name}.truth.json", dump_model(sidecar))
            if s.perfect_extract:
                _write_perfect_extract(s.scene(), out / group / f"{s.name}.truth")
            info(f"wrote {target} ({sidecar.frames} frames, {s.fmt})")


def _write_perfect_extract(plan: "ScenePlan", folder: Path) -> None:
    """NAME.truth/: demo.json and state_<k>.nodes.json as a perfect `tsreg extract` writes them."""
    from tsreg_cli.fileio import save_model
    from tsreg_cli.sample.catalog import perfect_extraction

    demo, states = perfect_extraction(plan)
    folder.mkdir(parents=True, exist_ok=True)
    if demo is not None:
        save_model(folder / "demo.json", demo)
    for k, state in enumerate(states):
        save_model(folder / f"state_{k}.nodes.json", state)


def register(app: typer.Typer) -> None:
    app.command("sample")(sample)
