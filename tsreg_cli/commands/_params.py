"""Registration options shared by `register`, `warp` and `run`, and the rules that join them.

An option the user types is applied or refused, never ignored: the commands learn which options
came from the command line (Click's parameter source) and refuse, with exit 2 and one line per
option naming both sides, those the registration they run would not use or that contradict a
given registration file.
"""

import functools
import inspect
from collections.abc import Callable, Iterable, Mapping
from enum import StrEnum
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any, NamedTuple

import typer

if TYPE_CHECKING:
    from tsreg_cli.models.registration import RegistrationParams
    from tsreg_cli.warp import AnchorRule

REGISTRATION_PANEL = "Registration (CPD and tangent points)"


class SpaceChoice(StrEnum):
    tangent = "tangent"
    cartesian = "cartesian"


class CorrespondenceChoice(StrEnum):
    posterior = "posterior"
    annealed = "annealed"
    tsm_rpm = "tsm-rpm"


class CartesianChoice(StrEnum):
    plane = "2d"
    space = "3d"


class OrientationChoice(StrEnum):
    auto = "auto"
    given = "given"


class TangentDimsChoice(StrEnum):
    auto = "auto"
    planar = "planar"
    spatial = "spatial"


class LowRankChoice(StrEnum):
    auto = "auto"
    dense = "dense"
    low_rank = "low-rank"


SpaceOpt = Annotated[
    SpaceChoice,
    typer.Option("--space", help="tangent (the paper) or cartesian (the baseline of section III)"),
]
INDEX_SCALE_HELP = "tangent x = arc-length fraction * (training nodes - 1) * this"
ANGLE_SCALE_HELP = "tangent y = angle in degrees * this"
IndexScaleOpt = Annotated[float, typer.Option("--index-scale", help=INDEX_SCALE_HELP)]
AngleScaleOpt = Annotated[float, typer.Option("--angle-scale", help=ANGLE_SCALE_HELP)]


def _option(kind: type, flags: str, help: str) -> Any:
    return Annotated[kind, typer.Option(flags, help=help, rich_help_panel=REGISTRATION_PANEL)]


# (name, annotation, default) of every option that becomes RegistrationParams; the defaults are
# what the paper's authors ran (their code normalises and registers the Cartesian baseline in the
# plane); `--no-normalize --cartesian 3d` is the paper's text read literally
REGISTRATION_OPTIONS: tuple[tuple[str, Any, Any], ...] = (
    ("lam", _option(float, "--lam", "CPD regularisation weight lambda"), 10.0),
    (
        "beta",
        _option(
            float,
            "--beta",
            "CPD kernel width beta, normalised units (point-set units with --no-normalize)",
        ),
        1.0,
    ),
    ("w", _option(float, "--w", "uniform outlier weight, 0 <= w < 1"), 0.0),
    ("max_iter", _option(int, "--max-iter", "EM iteration cap"), 100),
    (
        "tol",
        _option(float, "--tol", "relative objective change that stops EM (the authors')"),
        1e-9,
    ),
    (
        "normalize",
        _option(
            bool,
            "--normalize/--no-normalize",
            "register copies of each set moved to zero mean and unit variance (the authors' "
            "CPD default); --no-normalize: raw point-set units (the paper's text)",
        ),
        True,
    ),
    (
        "correspondence",
        _option(
            CorrespondenceChoice,
            "--correspondence",
            "tangent space only: posterior (the paper), annealed (sigma2 annealed to a floor: "
            "a sharp correspondence for large bends; always normalised copies) or tsm-rpm "
            "(correspondence from a Cartesian registration, only angles mapped)",
        ),
        CorrespondenceChoice.posterior,
    ),
    (
        "low_rank",
        _option(
            LowRankChoice,
            "--low-rank",
            "CPD kernel: dense, low-rank, or auto (chosen by the kernel measured and "
            "--memory-budget)",
        ),
        LowRankChoice.auto,
    ),
    (
        "memory_budget",
        _option(
            float,
            "--memory-budget",
            "GiB the CPD kernel may use: with the number of training points it decides dense or "
            "low rank and the rank, the same on every machine (never the memory free now); a "
            "machine that cannot give what the chosen kernel needs refuses",
        ),
        2.0,
    ),
    ("index_scale", _option(float, "--index-scale", f"{INDEX_SCALE_HELP} (tangent space)"), 10.0),
    ("angle_scale", _option(float, "--angle-scale", f"{ANGLE_SCALE_HELP} (tangent space)"), 1.0),
    (
        "pitch_scale",
        _option(float, "--pitch-scale", "3-D tangent z = pitch in degrees * this (tangent space)"),
        1.0,
    ),
    (
        "tangent",
        _option(
            TangentDimsChoice,
            "--tangent",
            "tangent space in the plane (planar: index, yaw, the test's heights kept; the "
            "paper), in 3-D (spatial: index, yaw, pitch, 3-D lengths), or auto: spatial only "
            "where a state is layered or leaves the table plane",
        ),
        TangentDimsChoice.auto,
    ),
    (
        "cartesian",
        _option(
            CartesianChoice,
            "--cartesian",
            "Cartesian registration: 2d, the table plane with heights kept (the authors' "
            "baseline), or 3d, (x, y, z) in metres",
        ),
        CartesianChoice.plane,
    ),
    (
        "orientation",
        _option(
            OrientationChoice,
            "--orientation",
            "auto: find a test object numbered from the other end (both node orders registered, "
            "the one whose matched nodes point the same way kept); given: as numbered",
        ),
        OrientationChoice.auto,
    ),
    (
        "prealign",
        _option(
            bool,
            "--prealign/--no-prealign",
            "turn and shift the demonstration in the table plane onto the test object first "
            "(rigid CPD; the authors' rigidCompensate)",
        ),
        False,
    ),
)
NAMES = tuple(name for name, _, _ in REGISTRATION_OPTIONS)


def option_value(params: "RegistrationParams", name: str) -> Any:
    """The value of registration option ``name`` (``lam``, ``index_scale``...) in ``params``."""
    if name in ("index_scale", "angle_scale", "pitch_scale"):
        return getattr(params.scaling, name)
    return getattr(params, name)


def flag(name: str, value: Any) -> str:
    """``name`` = ``value`` as typed on the command line: ``--max-iter 200``, ``--no-normalize``."""
    dashed = "--" + name.replace("_", "-")
    if isinstance(value, bool):
        return dashed if value else f"--no-{dashed[2:]}"
    return f"{dashed} {value:g}" if isinstance(value, float) else f"{dashed} {value}"


class RegistrationOptions(NamedTuple):
    """The registration options' values, and which of them the user gave on the command line."""

    params: "RegistrationParams"
    given: frozenset[str]  # names from NAMES

    def flag(self, name: str) -> str:
        """The option ``name`` as the user gave it."""
        return flag(name, option_value(self.params, name))


def given_parameters(ctx: typer.Context, names: Iterable[str]) -> frozenset[str]:
    """Those of ``names`` whose value came from the command line (or the environment)."""
    given = set()
    for name in names:
        source = ctx.get_parameter_source(name)
        # compared by name: the enum class is Click's or Typer's vendored copy of it
        if source is not None and source.name not in ("DEFAULT", "DEFAULT_MAP"):
            given.add(name)
    return frozenset(given)


def unused_options(options: RegistrationOptions, spaces: frozenset[str]) -> list[str]:
    """One line per given option that a registration in ``spaces`` would not use."""
    params, given = options.params, options.given
    tangent_only = ["index_scale", "angle_scale"]
    if params.correspondence != "posterior":
        tangent_only.insert(0, "correspondence")
    problems = []
    if "cartesian" in given and "cartesian" not in spaces and params.correspondence != "tsm-rpm":
        problems.append(
            f"{options.flag('cartesian')} applies to Cartesian registration only (--space "
            "cartesian or --correspondence tsm-rpm), and --space is tangent"
        )
    if "tangent" not in spaces:
        return problems + [
            f"{options.flag(n)} applies to tangent-space registration only, and --space is "
            "cartesian"
            for n in tangent_only
            if n in given
        ]
    if params.correspondence == "tsm-rpm":
        problems += [
            f"{options.flag(n)} is not used by --correspondence tsm-rpm (its correspondence "
            "comes from a Cartesian registration)"
            for n in ("index_scale", "angle_scale")
            if n in given
        ]
    if (
        params.correspondence == "annealed"
        and "normalize" in given
        and not params.normalize
        and "cartesian" not in spaces
    ):
        problems.append(
            "--no-normalize conflicts with --correspondence annealed, which always registers "
            "normalised copies"
        )
    return problems


def conflicts_with_file(
    options: RegistrationOptions, recorded: "RegistrationParams", path: Path
) -> list[str]:
    """One line per given option whose value differs from the registration file's."""
    return [
        f"{options.flag(n)} conflicts with --registration {path}, registered with "
        f"{flag(n, option_value(recorded, n))}: give one or the other"
        for n in NAMES
        if n in options.given and option_value(options.params, n) != option_value(recorded, n)
    ]


def refuse(problems: list[str]) -> None:
    """Raise one UsageError (exit 2) with a line per problem, if there are any."""
    if problems:
        from tsreg_cli.errors import UsageError

        raise UsageError("\n".join(problems))


def build_params(values: "Mapping[str, Any]") -> "RegistrationParams":
    """Validated RegistrationParams from command-line values (bad values -> one-line error)."""
    from pydantic import ValidationError

    from tsreg_cli.errors import UsageError
    from tsreg_cli.models.registration import RegistrationParams
    from tsreg_cli.models.tangent import TangentScaling

    try:
        scaling = TangentScaling(
            index_scale=values["index_scale"],
            angle_scale=values["angle_scale"],
            pitch_scale=values["pitch_scale"],
        )
        return RegistrationParams(
            lam=values["lam"],
            beta=values["beta"],
            w=values["w"],
            max_iter=values["max_iter"],
            tol=values["tol"],
            normalize=values["normalize"],
            correspondence=CorrespondenceChoice(values["correspondence"]).value,
            low_rank=LowRankChoice(values["low_rank"]).value,
            memory_budget=values["memory_budget"],
            scaling=scaling,
            cartesian=CartesianChoice(values["cartesian"]).value,
            orientation=OrientationChoice(values["orientation"]).value,
            prealign=values["prealign"],
            tangent=TangentDimsChoice(values["tangent"]).value,
        )
    except ValidationError as err:
        problems = "; ".join(
            f"--{'-'.join(str(p) for p in e['loc']).replace('_', '-')}: {e['msg']}"
            for e in err.errors(include_url=False)
        )
        raise UsageError(f"bad registration option: {problems}") from None


def registration_options(command: Callable[..., None]) -> Callable[..., None]:
    """Give ``command`` the registration options; it receives them as ``options=``.

    The options are appended to the command's signature (Typer reads ``__signature__``) in their
    own help panel, so every command that registers declares and validates them in one place.
    Given options that the command's ``--space`` (tangent, cartesian or both) would not use are
    refused before the command runs.
    """
    signature = inspect.signature(command)
    kept = [p for p in signature.parameters.values() if p.name != "options"]
    added = [
        inspect.Parameter(name, inspect.Parameter.KEYWORD_ONLY, default=default, annotation=kind)
        for name, kind, default in REGISTRATION_OPTIONS
    ]
    wants_context = "ctx" in signature.parameters  # else the wrapper alone takes it
    if not wants_context:
        added.append(
            inspect.Parameter("ctx", inspect.Parameter.KEYWORD_ONLY, annotation=typer.Context)
        )

    @functools.wraps(command)
    def wrapper(*args: Any, ctx: typer.Context, **kwargs: Any) -> None:
        values = {name: kwargs.pop(name) for name in NAMES}
        options = RegistrationOptions(build_params(values), given_parameters(ctx, NAMES))
        space = str(kwargs["space"].value)
        spaces = frozenset({"tangent", "cartesian"} if space == "both" else {space})
        refuse(unused_options(options, spaces))
        if wants_context:
            kwargs["ctx"] = ctx
        command(*args, options=options, **kwargs)

    parameters = [*kept, *added]
    wrapper.__signature__ = signature.replace(parameters=parameters)  # type: ignore[attr-defined]
    wrapper.__annotations__ = {p.name: p.annotation for p in parameters}
    return wrapper


ANCHOR_RULES = ("auto", "pinned", "far-end", "least-travel")


def parse_anchor(text: str, allowed: tuple[str, ...] = ANCHOR_RULES) -> "AnchorRule":
    """One of ``allowed`` (``auto``, ``pinned``, ``far-end``, ``least-travel``) or a node index."""
    if text in allowed:
        return text  # type: ignore[return-value]
    from tsreg_cli.errors import UsageError

    if text in ANCHOR_RULES:
        raise UsageError(
            f"--anchor {text} needs a warp's grasp nodes; here give {' or '.join(allowed)} or a "
            "node index"
        )
    try:
        return int(text)
    except ValueError:
        raise UsageError(
            f"--anchor: {text!r}: expected {', '.join(allowed)} or a node index"
        ) from None
