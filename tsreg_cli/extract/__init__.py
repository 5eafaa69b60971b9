"""Recorded RGB-D demonstrations in, ordered nodes and key frames out (`tsreg extract`).

:func:`extract` is the stage. Its four pieces, each usable alone:

- :func:`read_frames`: the frame source (colour + depth pairs, camera, arms; markers);
- :func:`state_nodes`: one state's ordered nodes from its frame's images (pure);
- :class:`Tracker` and :func:`track_frame`: the nodes followed through the frames between
  states (an immutable state and a pure step);
- :func:`assemble`: the node sets and the demonstration from the states and markers (pure).

:func:`inspect_recording` says what a recording holds (`tsreg extract --inspect`).
"""

from tsreg_cli.extract.arms import Arms, ArmState, Pose
from tsreg_cli.extract.assembly import Assembly, StateNodes, assemble
from tsreg_cli.extract.inspect import Inspection, inspect_recording
from tsreg_cli.extract.pipeline import Extraction, extract
from tsreg_cli.extract.plot import StateView, overlay_png
from tsreg_cli.extract.points import Seeing, object_points, tracking_points
from tsreg_cli.extract.reader import Recording, check_recording_path, open_recording
from tsreg_cli.extract.source import Frame, Images, Mark, read_frames
from tsreg_cli.extract.state import Previous, state_nodes
from tsreg_cli.extract.track import Tracker, restart_tracker, track_frame

__all__ = [
    "ArmState",
    "Arms",
    "Assembly",
    "Extraction",
    "Frame",
    "Images",
    "Inspection",
    "Mark",
    "Pose",
    "Previous",
    "Recording",
    "Seeing",
    "StateNodes",
    "StateView",
    "Tracker",
    "assemble",
    "check_recording_path",
    "extract",
    "inspect_recording",
    "object_points",
    "open_recording",
    "overlay_png",
    "read_frames",
    "restart_tracker",
    "state_nodes",
    "track_frame",
    "tracking_points",
]
