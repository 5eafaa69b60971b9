"""`--plot`: the extracted nodes drawn over each state's colour image (PNG bytes)."""

import io
from typing import NamedTuple

import numpy as np
from numpy.typing import NDArray

from tsreg_cli.arrays import FloatArray
from tsreg_cli.extract.geometry import project
from tsreg_cli.extract.source import Images


class StateView(NamedTuple):
    """What `--plot` draws: a state's colour image and its nodes in pixels."""

    name: str
    colour: NDArray[np.uint8]  # (H, W, 3) rgb or (H, W) grey
    pixels: FloatArray  # (n, 2) u, v


def state_view(name: str, images: Images, nodes: FloatArray) -> StateView:
    """The view of a state's nodes (n, 3, world) in its full-size ``images``."""
    inv = np.linalg.inv(images.world_from_camera)
    pc = nodes @ inv[:3, :3].T + inv[:3, 3]
    return StateView(name, images.colour, project(images.camera, pc))


def overlay_png(view: StateView) -> bytes:
    import matplotlib

    matplotlib.use("Agg")
    from matplotlib.figure import Figure

    h, w = view.colour.shape[:2]
    fig = Figure(figsize=(w / 100, h / 100), dpi=100)
    ax = fig.add_axes((0.0, 0.0, 1.0, 1.0))
    ax.imshow(view.colour, cmap="gray" if view.colour.ndim == 2 else None)
    u, v = view.pixels[:, 0], view.pixels[:, 1]
    ax.plot(u, v, "-", color="cyan", linewidth=1.0)
    ax.scatter(u, v, s=6, c=range(len(u)), cmap="viridis", zorder=3)
    ax.annotate("0", (u[0], v[0]), color="white", fontsize=8, xytext=(4, 4),
                textcoords="offset points")  # fmt: skip
    ax.text(8, 18, view.name, color="white", fontsize=9)
    ax.set_xlim(0, w)
    ax.set_ylim(h, 0)
    ax.axis("off")
    buf = io.BytesIO()
    fig.savefig(buf, format="png")
    return buf.getvalue()
