"""The array types every numerical module annotates with, and the one conversion from a state."""

from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

if TYPE_CHECKING:
    from tsreg_cli.models.nodes import NodeSet

FloatArray = NDArray[np.float64]
BoolArray = NDArray[np.bool_]
IntArray = NDArray[np.int64]
StrArray = NDArray[np.str_]


def nodes_array(state: "NodeSet") -> FloatArray:
    """The nodes of a state as an (n, 3) float array, metres."""
    return np.asarray(state.nodes, dtype=np.float64)
