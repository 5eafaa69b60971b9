"""Stage 3, `tsreg register`: CPD of a training state onto a test state -> correspondence.

``register`` registers in tangent space (the paper) or Cartesian space (the baseline) and
returns a :class:`RegistrationOutcome`; ``frame`` holds the per-set normalisation the authors
ran, ``prealign`` the optional rigid in-plane pre-alignment, ``pair`` what `register` and `warp`
do around the CPD (pre-alignment, the test's node order, how well it fits); ``files`` converts
an outcome to the Registration file (:mod:`tsreg_cli.models.registration`) and back. The
command is :mod:`tsreg_cli.commands.register`; the CPD itself is :mod:`tsreg_cli.cpd`.
"""

from tsreg_cli.registration.files import check_states, from_model, to_model
from tsreg_cli.registration.frame import PairFrame, pair_frame
from tsreg_cli.registration.pair import (
    NO_PINS,
    PairRegistration,
    Pins,
    direction_mismatch,
    fit_cost,
    pinned_order,
    read_pair,
    register_aligned,
    register_pair,
    runs_backwards,
)
from tsreg_cli.registration.prealign import IDENTITY, PlanarRigid, planar_alignment
from tsreg_cli.registration.register import (
    NodeDigests,
    RegistrationOutcome,
    aligned_turns,
    cartesian_map,
    cartesian_points,
    register_cartesian,
    register_states,
    register_tangent,
    soft_correspondence,
    state_digests,
    tangent_pair,
)

__all__ = [
    "IDENTITY",
    "NO_PINS",
    "NodeDigests",
    "PairFrame",
    "PairRegistration",
    "Pins",
    "PlanarRigid",
    "RegistrationOutcome",
    "aligned_turns",
    "cartesian_map",
    "cartesian_points",
    "check_states",
    "direction_mismatch",
    "fit_cost",
    "from_model",
    "pair_frame",
    "pinned_order",
    "planar_alignment",
    "read_pair",
    "register_aligned",
    "register_cartesian",
    "register_pair",
    "register_states",
    "register_tangent",
    "runs_backwards",
    "soft_correspondence",
    "state_digests",
    "tangent_pair",
    "to_model",
]
