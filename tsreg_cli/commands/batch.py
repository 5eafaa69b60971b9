"""`tsreg batch`: many training/test pairs through `tsreg run`, locally or on a Dask cluster."""

from pathlib import Path
from typing import Annotated

import typer

from tsreg_cli.commands._common import info, progress_bar, reports_errors
from tsreg_cli.commands._params import given_parameters, refuse


@reports_errors("batch", out="collection")
def batch(
    ctx: typer.Context,
    manifest: Annotated[Path, typer.Argument(help="batch manifest (YAML or JSON)")],
    out: Annotated[Path, typer.Option("--out", help="folder: one run folder per pair + tables")],
    scheduler: Annotated[
        str | None,
        typer.Option(
            "--scheduler",
            help="address of a running Dask distributed scheduler (tcp://host:8786); its "
            "workers must have tsreg installed and see the recordings and OUT at the same paths",
        ),
    ] = None,
    workers: Annotated[
        int | None,
        typer.Option(
            "--workers",
            min=1,
            help="local worker processes (default: CPU count); not with --scheduler",
        ),
    ] = None,
    connect_timeout: Annotated[
        float,
        typer.Option(
            "--connect-timeout", min=0.1, help="seconds to reach --scheduler (only with it)"
        ),
    ] = 10.0,
    report: Annotated[
        bool, typer.Option("--report", help="also write OUT/REPORT.md over the pairs that ran")
    ] = False,
) -> None:
    """Run every pair of MANIFEST; one failing pair is reported and does not stop the others.

    Exit 0 when every pair ran and every space of every pair passed; 1 when a pair failed (for
    any reason: its own recordings, a stage) or any space's playback failed, the tables written
    all the same; 2 when the manifest, a config or cell it names, or the options cannot be used.
    """
    import os

    from tsreg_cli.batch import jobs as job_module
    from tsreg_cli.batch.execute import batch_failure, run_batch
    from tsreg_cli.batch.tables import csv_text, markdown_text
    from tsreg_cli.fileio import load_model, write_text
    from tsreg_cli.models.batch import BatchManifest

    given = given_parameters(ctx, ("workers", "connect_timeout"))
    if scheduler is not None and "workers" in given:
        refuse(
            [f"--workers {workers} conflicts with --scheduler: the cluster's workers run the pairs"]
        )
    if scheduler is None and "connect_timeout" in given:
        refuse([f"--connect-timeout {connect_timeout:g} applies to --scheduler only"])
    jobs = job_module.pair_jobs(
        load_model(manifest, BatchManifest), manifest.parent, out, load_model, str(manifest)
    )
    task = job_module.run_pair_task  # looked up here so tests can put their own task in
    with progress_bar("pairs", len(jobs)) as progress:
        if scheduler is not None:
            from tsreg_cli.batch.cluster import dask_submitter

            with dask_submitter(scheduler, connect_timeout) as submit:
                outcomes, stopped = run_batch(jobs, submit, task, progress)
        else:
            from tsreg_cli.batch.local import local_submitter

            count = min(workers or os.cpu_count() or 1, len(jobs))
            with local_submitter(count) as pool:
                outcomes, stopped = run_batch(jobs, pool.submit, task, progress, pool.stop)
    # what finished is written out even when the batch was stopped (Ctrl-C, SIGTERM)
    write_text(out / "batch.csv", csv_text(outcomes))
    write_text(out / "batch.md", markdown_text(outcomes))
    for o in outcomes:
        if o.summary is None:
            info(f"{o.job.name}: {'NOT RUN' if o.interrupted else 'FAILED'}: {o.error}")
        else:
            verdicts = ", ".join(f"{s.space} {s.verdict}" for s in o.summary.spaces)
            info(f"{o.job.name}: {verdicts}")
    info(f"-> {out / 'batch.md'}, {out / 'batch.csv'}")
    if stopped is not None:
        raise stopped
    ran = [o.job for o in outcomes if o.summary is not None]
    if report and ran:
        from tsreg_cli.fileio import write_bytes
        from tsreg_cli.pipeline import RunFolder
        from tsreg_cli.report import render_report

        runs = [RunFolder(job.out).load_run() for job in ran]
        files = render_report(runs, "REPORT.md", True, [job.cell.tolerances for job in ran])
        for name, data in reversed(files.items()):
            write_bytes(out / name, data)
    failure = batch_failure(outcomes, out / "batch.md")
    if failure is not None:
        raise failure


def register(app: typer.Typer) -> None:
    app.command("batch")(batch)
