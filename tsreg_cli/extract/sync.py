"""Pairing colour and depth images by time, nearest first, while the recording is still read.

The two images closest in time pair first, then the closest two of the rest, and so on, as long
as they are at most the tolerance apart; every image is in at most one pair. A constant offset
or jitter between the two streams pairs every frame; a depth stream at half the colour rate pairs
each depth image with its nearest colour image and leaves the others without a depth partner.

The pairs are decided on a window of the images read so far. Each stream's times only grow, so
an image is complete once the other stream has passed its time plus the tolerance (no later
image of that stream can come within tolerance of it), and a pair is settled once both images
are complete and no nearer pair that could still take either of them is open. That is exactly
the pairing of the whole recording, read once.
"""

from collections.abc import Sequence
from typing import NamedTuple


class Settled(NamedTuple):
    """What a window settles, as indices into its colour and depth stamps."""

    pairs: list[tuple[int, int]]  # (colour, depth)
    lone_colours: list[int]  # complete and without a partner: none can come any more
    lone_depths: list[int]


class Heads(NamedTuple):
    """How far each stream has been read: no later image of it is timed before this (ns)."""

    colour: float
    depth: float


def settle(colours: Sequence[int], depths: Sequence[int], heads: Heads, tolerance: int) -> Settled:
    """The pairs of the unpaired images, with the streams read up to ``heads``.

    ``colours`` and ``depths`` are times (ns) in the order they were read; ``tolerance`` in ns.
    Equally near pairs are taken in reading order (earlier colour, then earlier depth).
    """
    candidates = sorted(
        (abs(c - d), i, j)
        for i, c in enumerate(colours)
        for j, d in enumerate(depths)
        if abs(c - d) <= tolerance
    )
    pairs: list[tuple[int, int]] = []
    taken_c, taken_d, open_c, open_d = set(), set(), set(), set()
    for _, i, j in candidates:
        if i in taken_c or j in taken_d:
            continue
        complete = colours[i] + tolerance < heads.depth and depths[j] + tolerance < heads.colour
        if not complete or i in open_c or j in open_d:
            open_c.add(i)
            open_d.add(j)
            continue
        pairs.append((i, j))
        taken_c.add(i)
        taken_d.add(j)

    def lone(stamps: Sequence[int], head: float, taken: set[int], still: set[int]) -> list[int]:
        return [k for k, t in enumerate(stamps)
                if t + tolerance < head and k not in taken and k not in still]  # fmt: skip

    return Settled(
        pairs,
        lone(colours, heads.depth, taken_c, open_c),
        lone(depths, heads.colour, taken_d, open_d),
    )
