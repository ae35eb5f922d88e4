"""Welch tests and verdicts against numbers worked out by hand or by scipy on raw samples."""

import math

import numpy as np
from scipy import stats as scipy_stats

from keepout.experiments.stats import claim, constant, group, sample, welch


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
    assert claim("s", "x", "t", "a", high, "~", "b", high).verdict.startswith("holds")
    assert claim("s", "x", "t", "a", high, ">", "0", constant(0.0)).verdict == "holds"


def test_single_run_is_judged_on_its_trials():
    assert group([(0.5, 0.1, 1000)]).unit == "trials"
    assert group([(0.5, 0.1, 1000), (0.7, 0.1, 1000)]) == sample([0.5, 0.7])
