"""docs/extract-config.md is what the config model generates: it cannot drift from the code."""

import os
from pathlib import Path

from pydantic import BaseModel

from tsreg_cli.extract.reference import config_reference
from tsreg_cli.models.extract_config import ExtractConfig

DOC = Path(__file__).resolve().parents[2] / "docs" / "extract-config.md"


def test_the_reference_is_generated_from_the_model() -> None:
    text = config_reference()
    if os.environ.get("TSREG_UPDATE_GOLDEN") == "1":
        DOC.write_text(text, encoding="utf-8")
    assert DOC.read_text(encoding="utf-8") == text, (
        "docs/extract-config.md is stale: TSREG_UPDATE_GOLDEN=1 pytest "
        "tests/extract/test_reference.py writes it again"
    )


def _fields(model: type[BaseModel], prefix: str = "") -> list[str]:
    out = []
    for name, info in model.model_fields.items():
        out.append(prefix + name)
        annotation = info.annotation
        inner = getattr(annotation, "__args__", (annotation,))
        for kind in (annotation, *inner):
            if isinstance(kind, type) and issubclass(kind, BaseModel):
                listed = getattr(annotation, "__origin__", None) is list
                out += _fields(kind, f"{prefix}{name}{'[]' if listed else ''}.")
    return out


def test_every_field_has_a_row_and_a_description() -> None:
    text = config_reference()
    rows = [line for line in text.splitlines() if line.startswith("| `")]
    for field in _fields(ExtractConfig):
        row = next((r for r in rows if r.startswith(f"| `{field}` |")), None)
        assert row is not None, f"{field} is missing from the reference"
        assert row.rstrip(" |").split("|")[-1].strip(), f"{field} has no description"
