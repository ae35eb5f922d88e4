"""Welch tests and verdicts against numbers worked out by hand or by scipy on raw samples."""

import math

import numpy as np
from scipy import stats as scipy_stats

from keepout.experiments.plots import clipped
from keepout.experiments.stats import claim, constant, group, paired_claim, sample, welch


def test_sample_interval_is_student_t():
    s = sample([1.0, 2.0, 3.0])
    assert s.mean == 2.0 and s.sd == 1.0 and s.n == 3
    assert math.isclose(s.half_width, 4.302652729911275 / math.sqrt(3))


def test_welch_matches_scipy_on_raw_samples():
    rng = np.random.default_rng(0)
    a, b = rng.normal(1.0, 1.0, 20), rng.normal(0.5, 2.0, 30)
    expected = scipy_stats.ttest_ind(a, b, equal_var=False, alternative="greater").pvalue
    assert math.isclose(welch(sample(a), sample(b), ">"), expected, rel_tol=1e-9)


def test_verdicts():
    high, low = sample([1.0, 1.1, 0.9, 1.05]), sample([0.0, 0.1, -0.1, 0.05])
    assert claim("s", "x", "t", "a", high, ">", "b", low).verdict == "holds"
    assert claim("s", "x", "t", "a", low, ">", "b", high).verdict.startswith("reversed")
    assert claim("s", "x", "t", "a", high, "~", "b", high).verdict.startswith("inconclusive")
    assert claim("s", "x", "t", "a", high, ">", "0", constant(0.0)).verdict == "holds"


def test_single_run_is_judged_on_its_trials():
    assert group([(0.5, 0.1, 1000)]).unit == "trials"
    assert group([(0.5, 0.1, 1000), (0.7, 0.1, 1000)]) == sample([0.5, 0.7])


def test_equality_is_inconclusive_without_an_equivalence_test():
    a = sample([0.50, 0.52, 0.48, 0.51, 0.49])
    b = sample([0.51, 0.50, 0.49, 0.52, 0.50])
    verdict = claim("s", "x", "t", "a", a, "~", "b", b).verdict
    assert verdict.startswith("inconclusive") and "no equivalence test" in verdict
    assert claim("s", "x", "t", "a", a, "~", "b", b, margin=0.05).verdict.startswith(
        "holds (equivalent within ±0.05")
    wide = sample([0.1, 0.9, 0.3, 0.7, 0.5])  # no difference found, nor equivalence
    assert claim("s", "x", "t", "a", wide, "~", "b", b, margin=0.05).verdict.startswith(
        "inconclusive (no significant difference, nor equivalence")


def test_a_non_significant_difference_the_wrong_way_says_so():
    a, b = sample([0.40, 0.60, 0.45, 0.55]), sample([0.45, 0.65, 0.50, 0.60])
    assert claim("s", "x", "t", "a", a, ">", "b", b).verdict == \
        "not significant, in the wrong direction"
    assert claim("s", "x", "t", "a", b, ">", "b", a).verdict == "not significant"


def test_points_of_the_same_runs_are_paired():
    """Each run improves by about 0.1, but runs differ by much more: the paired test sees
    the change; Welch's test of the two blocks as independent samples does not."""
    first = [0.1, 0.5, 0.3, 0.7, 0.2]
    last = [0.21, 0.59, 0.41, 0.80, 0.30]
    paired = paired_claim("s", "x", "t", "last", last, ">", "first", first)
    assert paired.test == "paired t" and paired.verdict == "holds"
    assert claim("s", "x", "t", "last", sample(last), ">", "first",
                 sample(first)).verdict == "not significant"
    assert paired.left == sample(last) and paired.right == sample(first)


def test_figure_intervals_are_clipped_to_the_feasible_range():
    low, high = clipped(np.array([0.02, 0.98]), np.array([0.1, 0.1]), (0.0, 1.0))
    np.testing.assert_allclose(low, [0.0, 0.88])
    np.testing.assert_allclose(high, [0.12, 1.0])
