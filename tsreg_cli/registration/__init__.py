"""Stage 3, `tsreg register`: CPD of a training state onto a test state -> correspondence.

``register`` registers in tangent space (the paper) or Cartesian space (the baseline) and
returns a :class:`RegistrationOutcome`; ``files`` converts it to the Registration file
(:mod:`tsreg_cli.models.registration`) and back. The command is
:mod:`tsreg_cli.commands.register`; the CPD itself is :mod:`tsreg_cli.cpd`.
"""

from tsreg_cli.registration.files import check_states, from_model, to_model
from tsreg_cli.registration.register import (
    NodeDigests,
    RegistrationOutcome,
    aligned_turns,
    register_cartesian,
    register_states,
    register_tangent,
    soft_correspondence,
    state_digests,
)

__all__ = [
    "NodeDigests",
    "RegistrationOutcome",
    "aligned_turns",
    "check_states",
    "from_model",
    "register_cartesian",
    "register_states",
    "register_tangent",
    "soft_correspondence",
    "state_digests",
    "to_model",
]
