"""The reference of the extract configuration, generated from its model (docs/extract-config.md).

Every field of :class:`~tsreg_cli.models.extract_config.ExtractConfig` and of the models it holds:
its dotted name, type, default, bounds and description (which carries the unit). A test keeps
the committed file equal to what this writes, so the reference cannot drift from the code.
"""

import json
from typing import Any, get_args, get_origin

from annotated_types import Ge, Gt, Le, Lt
from pydantic import AfterValidator, BaseModel
from pydantic.fields import FieldInfo

from tsreg_cli.models.extract_config import ExtractConfig, increasing

HEADER = """# The extract configuration (`tsreg extract --config extract.yaml`)

Generated from `tsreg_cli/models/extract_config.py` by `tsreg_cli.extract.reference`; do not edit
(`TSREG_UPDATE_GOLDEN=1 pytest tests/extract/test_reference.py` writes it again). A YAML or JSON
file gives only the fields that differ from the defaults; an unknown field, a value out of its
bounds or a range given high to low is refused when the file is read (exit 2, one line naming
the field). Lengths are metres and angles degrees unless the name says otherwise; times are
milliseconds. A list field's entries are described under `field[]`.

| field | type | default | bounds | what it is |
| :--- | :--- | :--- | :--- | :--- |
"""


def _type_name(annotation: Any) -> str:
    origin = get_origin(annotation)
    if origin is None:
        return getattr(annotation, "__name__", str(annotation))
    args = [a for a in get_args(annotation) if a is not type(None)]
    name = getattr(origin, "__name__", str(origin)).replace("Literal", "one of")
    if name == "one of":
        return " \\| ".join(json.dumps(a) for a in get_args(annotation))
    if name == "Annotated":
        return _type_name(args[0])
    return f"{name}[{', '.join(_type_name(a) for a in args)}]"


def _bounds(info: FieldInfo) -> str:
    words = ((Ge, "ge", ">="), (Gt, "gt", ">"), (Le, "le", "<="), (Lt, "lt", "<"))
    out = []
    for meta in info.metadata:
        for kind, attr, sign in words:
            if isinstance(meta, kind):
                value = getattr(meta, attr)
                out.append(f"{sign} {value:,}" if isinstance(value, int) else f"{sign} {value:g}")
        if getattr(meta, "min_length", None) is not None:
            out.append(f"{meta.min_length} to")
        if getattr(meta, "max_length", None) is not None:
            out.append(f"{meta.max_length} entries")
        if isinstance(meta, AfterValidator) and meta.func is increasing:
            out.append("low < high")
    return " ".join(out) if any(o.endswith(" to") for o in out) else ", ".join(out)


def _default(info: FieldInfo) -> str:
    value = info.get_default(call_default_factory=True)
    if isinstance(value, BaseModel):
        return "(below)"
    if isinstance(value, list) and value and isinstance(value[0], BaseModel):
        return f"{len(value)} entry, as below" if len(value) == 1 else f"{len(value)} entries"
    return f"`{json.dumps(value)}`"


def _model_of(annotation: Any) -> type[BaseModel] | None:
    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        return annotation
    for arg in get_args(annotation):
        found = _model_of(arg)
        if found is not None:
            return found
    return None


def _rows(model: type[BaseModel], prefix: str) -> list[str]:
    rows = []
    for name, info in model.model_fields.items():
        path = f"{prefix}{name}"
        nested = _model_of(info.annotation)
        listed = get_origin(info.annotation) is list
        kind = f"list of {nested.__name__}" if nested and listed else _type_name(info.annotation)
        about = (info.description or (nested.__doc__ or "").split("\n")[0] if nested else
                 info.description or "")  # fmt: skip
        rows.append(
            f"| `{path}` | {kind} | {_default(info)} | {_bounds(info)} | "
            f"{' '.join(about.split())} |"
        )
        if nested is not None:
            rows += _rows(nested, f"{path}[]." if listed else f"{path}.")
    return rows


def config_reference() -> str:
    """The Markdown reference of every extract configuration field."""
    notes = [
        "",
        "Ranges (`region.*`, `depth_range_m`) are (low, high) with low < high; `colour.hue_deg`",
        "alone may run from high to low, wrapping through 0 degrees (red is (340, 20)).",
        "`curve.pinned` and `curve.reference_point` apply to every state of the recording the",
        "config is read for (`tsreg run --train-config` / `--test-config` give each its own).",
        "",
    ]
    return HEADER + "\n".join(_rows(ExtractConfig, "")) + "\n" + "\n".join(notes)
