"""FANUC teach-pendant programs: the .LS program model, its writer and parser, CONFIG strings,
and the frames (UFRAME, UTOOL) of each arm in the cell.

``program`` is the model both sides share (``registers`` its R[] and PR[] instructions),
``writer`` renders it as .LS text, ``parser`` reads .LS text back (a program edited by hand, or
backed up from a controller in its own formatting, is checked the same way), with
``statements`` reading one /MN line and ``ranges`` checking its numbers; ``frames`` relates the
cell's world to each robot's world, base and tool.
"""

from tsreg_cli.fanuc.config import parse_config
from tsreg_cli.fanuc.frames import (
    base_in_world,
    base_to_world,
    robot_world_in_world,
    tool_matrix,
    user_frame_values,
    world_to_base,
)
from tsreg_cli.fanuc.parser import LsSyntaxError, parse_ls
from tsreg_cli.fanuc.program import Instruction, Position, Program
from tsreg_cli.fanuc.writer import write_ls

__all__ = [
    "Instruction",
    "LsSyntaxError",
    "Position",
    "Program",
    "base_in_world",
    "base_to_world",
    "parse_config",
    "parse_ls",
    "robot_world_in_world",
    "tool_matrix",
    "user_frame_values",
    "world_to_base",
    "write_ls",
]
