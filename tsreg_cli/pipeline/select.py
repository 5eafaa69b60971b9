"""Choosing among several demonstrations of a task: the one that lies most like the test object.

Each demonstration's first state is registered onto the test state in tangent space (with the
run's parameters: pre-aligned when asked, in the better node order) and the demonstrations are
ranked by the direction mismatch, the mean angle between each test node and the training nodes
it corresponds to. rapprentice/lfd ranked demonstrations by their registration cost; the CPD
objective is kept here for the record and to break ties, but it cannot rank on its own: with the
sets normalised (the authors' settings) it is blind to how the object is turned (the mean angle
is subtracted), while the tangent target takes the demonstration's own directions, so the
demonstration whose nodes already point the way the test's do is the one whose motion carries
over.
"""

from collections.abc import Sequence

from tsreg_cli.arrays import nodes_array
from tsreg_cli.errors import PipelineError
from tsreg_cli.models.nodes import Demonstration, NodeSet
from tsreg_cli.models.registration import RegistrationParams
from tsreg_cli.models.run import DemoScore, DemoSelection
from tsreg_cli.registration.pair import Pins, fit_cost, register_pair


def demo_score(
    demonstration: Demonstration, recording: str, test: NodeSet, params: RegistrationParams
) -> DemoScore:
    """One demonstration's registration onto the test state (rank 1 until ranked)."""
    first = demonstration.steps[0].before
    train = nodes_array(first)
    pins = Pins(first.pinned, test.pinned)
    pair = register_pair("tangent", train, nodes_array(test), params, pins=pins)
    return DemoScore(
        recording=recording,
        rank=1,
        direction_mismatch_deg=pair.mismatch_deg,
        cost=fit_cost(pair.outcome, train.shape[0]),
        sigma2=pair.outcome.sigma2,
        iterations=pair.outcome.iterations,
        reversed=pair.reversed,
    )


def rank_demonstrations(
    demonstrations: Sequence[Demonstration],
    recordings: Sequence[str],
    test: NodeSet,
    test_name: str,
    params: RegistrationParams,
) -> tuple[int, DemoSelection]:
    """The index (into ``demonstrations``) of the best one, and every one ranked, best first."""
    if len(demonstrations) < 2 or len(demonstrations) != len(recordings):
        raise PipelineError(
            f"ranking needs two or more demonstrations with a recording each, got "
            f"{len(demonstrations)} and {len(recordings)}"
        )
    scores = [
        demo_score(d, r, test, params) for d, r in zip(demonstrations, recordings, strict=True)
    ]
    order = sorted(
        range(len(scores)), key=lambda i: (scores[i].direction_mismatch_deg, scores[i].cost, i)
    )
    ranking = [scores[i].model_copy(update={"rank": k}) for k, i in enumerate(order, start=1)]
    return order[0], DemoSelection(test=test_name, ranking=ranking)
