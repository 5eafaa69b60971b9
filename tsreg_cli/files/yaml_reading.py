"""Strict YAML reading (see :mod:`tsreg_cli.files.reading`), apart so that PyYAML is imported
only where a YAML file is read."""

import re
from pathlib import Path
from typing import Any

import yaml

from tsreg_cli.errors import InputFileError
from tsreg_cli.files.reading import MAX_INT_DIGITS, MAX_YAML_NODES, _RefusedError


class _StrictLoader(yaml.SafeLoader):
    """YAML 1.1 as PyYAML reads it, but floats as YAML 1.2 writes them (``1e-3`` is a number,
    not a string) and a key given twice in one mapping refused."""

    def construct_mapping(self, node: yaml.MappingNode, deep: bool = False) -> dict[Any, Any]:
        own = [key for key, _ in node.value if key.tag != "tag:yaml.org,2002:merge"]
        keys = [self.construct_object(key, deep=True) for key in own]
        for k, key in enumerate(own):
            if keys[k] in keys[:k]:
                mark = key.start_mark
                raise _RefusedError(
                    f"duplicate key {keys[k]!r} at line {mark.line + 1} column {mark.column + 1}"
                )
        return super().construct_mapping(node, deep=deep)

    def construct_yaml_int(self, node: yaml.ScalarNode) -> int:
        digits = sum(c.isdigit() for c in str(node.value))
        if digits > MAX_INT_DIGITS:
            raise _RefusedError(f"an integer of {digits} digits (at most {MAX_INT_DIGITS})")
        return int(super().construct_yaml_int(node))


_StrictLoader.add_constructor("tag:yaml.org,2002:int", _StrictLoader.construct_yaml_int)
_StrictLoader.add_implicit_resolver(
    "tag:yaml.org,2002:float",
    re.compile(r"^[-+]?(?:\d[\d_]*(?:\.[\d_]*)?|\.\d[\d_]*)[eE][-+]?\d+$"),
    list("-+0123456789."),
)


def _expanded_size(node: yaml.Node, sizes: dict[int, int]) -> int:
    """Nodes of the document with every alias expanded (aliases share their node object)."""
    if id(node) in sizes:
        return sizes[id(node)]
    size = 1
    if isinstance(node, yaml.SequenceNode):
        size += sum(_expanded_size(child, sizes) for child in node.value)
    elif isinstance(node, yaml.MappingNode):
        size += sum(_expanded_size(k, sizes) + _expanded_size(v, sizes) for k, v in node.value)
    sizes[id(node)] = min(size, MAX_YAML_NODES + 1)
    return sizes[id(node)]


def parse_strict_yaml(text: str, path: Path) -> Any:
    """The YAML value of ``text`` (the contents of ``path``); one document."""
    loader = _StrictLoader(text)
    try:
        node = loader.get_single_node()
        if node is None:
            return None
        if _expanded_size(node, {}) > MAX_YAML_NODES:
            raise _RefusedError(
                f"more than {MAX_YAML_NODES:,} values once its aliases are expanded"
            )
        return loader.construct_document(node)
    except yaml.YAMLError as exc:
        raise InputFileError(f"{path}: not valid YAML: {exc}".replace("\n", " ")) from None
    except _RefusedError as exc:
        raise InputFileError(f"{path}: not valid YAML: {exc}") from None
    except RecursionError:
        raise InputFileError(f"{path}: not valid YAML: nested too deeply") from None
    finally:
        loader.dispose()
