"""The play evaluation of §7.3.2 spread over cores by the experiments runner (Ray): the
same counts as one process, trial for trial."""

import numpy as np

from keepout.soccer.evaluation import STAND_IN_TRIAL, EvaluationConfig, run_evaluation


def test_the_evaluation_on_ray_equals_the_evaluation_in_process(tmp_path, ray_local):
    config = EvaluationConfig(trials=20, chunk=20, seed=2, trial=STAND_IN_TRIAL)
    on_ray, _, _ = run_evaluation(config, tmp_path / "ray", ray_local, show_progress=False,
                                  bootstrap=0)
    alone, _, _ = run_evaluation(config, tmp_path / "alone", in_process=True, bootstrap=0)
    assert np.array_equal(on_ray.successes, alone.successes)
    assert on_ray.trials.sum() == 20 * 12
    assert len(list((tmp_path / "ray" / "runs").iterdir())) == 12  # a task a pairing
