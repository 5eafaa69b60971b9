"""The 3-D tangent point sets CPD registers, and when a pair is registered in them.

Next to :func:`~tsreg_cli.registration.register.tangent_pair` (index, yaw): (index, yaw, pitch)
of :mod:`tsreg_cli.tangent.spatial`. ``auto`` keeps the planar sets for flat objects, so a flat
pair registers exactly as the paper's planar tangent space does.
"""

from tsreg_cli.arrays import FloatArray
from tsreg_cli.models.registration import RegistrationParams
from tsreg_cli.models.tangent import TangentScaling
from tsreg_cli.tangent.curve import arc_fractions, check_nodes
from tsreg_cli.tangent.spatial import needs_height, spatial_points, to_spatial


def uses_height(params: RegistrationParams, *states: FloatArray) -> bool:
    """Whether tangent space works in three dimensions for these states ((n, 3) each)."""
    if params.tangent != "auto":
        return params.tangent == "spatial"
    return any(needs_height(check_nodes(s)) for s in states)


def spatial_pair(
    train_nodes: FloatArray, test_nodes: FloatArray, scaling: TangentScaling
) -> tuple[FloatArray, FloatArray]:
    """The training (M, 3) and test (N, 3) 3-D tangent point sets: x and yaw as the planar
    :func:`~tsreg_cli.registration.register.tangent_pair` (the test's yaws turned by whole turns
    nearest the training's), pitch in degrees * ``scaling.pitch_scale``."""
    from tsreg_cli.registration.register import aligned_turns

    train, test = check_nodes(train_nodes, "training nodes"), check_nodes(test_nodes, "test nodes")
    m = train.shape[0]
    train_curve, test_curve = to_spatial(train), to_spatial(test)
    test_curve = test_curve._replace(yaw=aligned_turns(test_curve.yaw, train_curve.yaw))
    i, a, p = scaling.index_scale, scaling.angle_scale, scaling.pitch_scale
    return (
        spatial_points(train_curve, arc_fractions(train), m, i, a, p),
        spatial_points(test_curve, arc_fractions(test), m, i, a, p),
    )
