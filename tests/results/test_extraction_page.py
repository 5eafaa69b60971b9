"""docs/results/extraction.md against a fresh measurement of one seeded render."""

from pathlib import Path

from benchmarks.extract_accuracy import measure_variation, scene_line
from tests.results.pages import assert_on_extraction_page
from tsreg_cli.sample.variations import SEEDS, VARIATIONS


def test_a_variation_measures_what_the_page_says(tmp_path: Path) -> None:
    # the cheapest render (one 320 x 240 frame); the shipped recordings' lines are checked by
    # tests/extract/test_sample_data.py and tests/pipeline/test_loop.py, which extract them anyway
    variation = next(v for v in VARIATIONS if v.key == "camera/half-res")
    row = measure_variation(variation, SEEDS[0], tmp_path)
    assert_on_extraction_page(scene_line(row), "python benchmarks/extract_accuracy.py")
