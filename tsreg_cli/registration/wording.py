"""How a registration ordered the test nodes and pre-aligned the demonstration, in words
(`register` prints it; `warp` prints it per step)."""

import numpy as np

from tsreg_cli.models.registration import RegistrationParams
from tsreg_cli.registration.pair import PairRegistration


def order_words(reversed_: bool, mismatch: float, other: float | None) -> str:
    """The test node order chosen and its direction mismatch (and the other order's), degrees."""
    order = (
        "REVERSED (test node 0 corresponds to the training's last node)"
        if reversed_
        else "as given"
    )
    versus = f"; the other order {other:.1f} deg" if other is not None else ""
    return f"test node order {order}: direction mismatch {mismatch:.1f} deg{versus}"


def alignment_words(rotation_deg: float, x: float, y: float) -> str:
    """The rigid pre-alignment: rotation in degrees, translation (x, y) in metres."""
    return (
        f"; demonstration pre-aligned by {rotation_deg:+.1f} deg and "
        f"({x * 100:+.1f}, {y * 100:+.1f}) cm"
    )


def orientation_line(pair: PairRegistration, params: RegistrationParams) -> str:
    """How the test nodes were ordered (and the demonstration pre-aligned), for `register`."""
    text = order_words(pair.reversed, pair.mismatch_deg, pair.other_mismatch_deg)
    if params.orientation == "given":
        text += " (--orientation given)"
    elif pair.by_pins:
        text += " (fixed by the pinned nodes)"
    if not params.prealign:
        return text
    a = pair.alignment
    x, y = (float(v) for v in a.translation)
    return text + alignment_words(float(np.degrees(a.angle)), x, y)
