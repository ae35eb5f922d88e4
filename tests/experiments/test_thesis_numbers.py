"""Reports and figures put the thesis's numbers beside ours (issue 19, item 7): every
experiment's report has the thesis table; keepout's challengers report and its winning-rate
figure carry the thesis's 92% and 85%, and say whether each lies in our interval."""

from pathlib import Path

import numpy as np
import pytest

from keepout.experiments import goofspiel_experiments, keepout_experiments, plots
from keepout.experiments.report import Timing, render_report
from keepout.experiments.thesis import FIGURES, MOST_PROBABLE_ACTION, WINNING_RATE

THESIS_TEXT = Path("/work/shared/seed/000_c33b1d8e9300b579.txt")
TIMING = Timing(1.0, {"selfplay": 1}, {"selfplay": 1.0}, 1, 1.0, 1.0)


def keepout_results(cfg, fractions: dict[str, list[float]]) -> dict[str, dict]:
    """Task results of a finished challengers sweep, the self-play runs' winning fractions
    as given (the other numbers do not matter here)."""
    rng = np.random.default_rng(0)
    results = {}
    for task in keepout_experiments.challenger_tasks(cfg):
        p = task.params
        if p["kind"] == "selfplay":
            results[task.key] = {"winning_fraction": {s: fractions[s][p["run"]]
                                                      for s in fractions}}
        else:
            results[task.key] = {"value": float(rng.uniform(0.2, 0.6)), "sd": 0.3, "n": 20,
                                 "success": 0.5}
    return results


@pytest.fixture
def captured(monkeypatch):
    """The matplotlib figures the experiment would write, kept open to inspect."""
    figures = {}

    def keep(figure, path):
        figures[Path(path).name] = figure
        return Path(path)

    monkeypatch.setattr(plots, "_save", keep)
    return figures


def test_the_challengers_report_puts_92_and_85_percent_beside_ours(tmp_path, captured):
    cfg = keepout_experiments.KeepoutExperimentConfig(algorithms=("wolf",), runs=3,
                                                      train_trials=10, freeze_at=(10,))
    # the attacker's fractions straddle 92%; the defender's lie well below 85%
    results = keepout_results(cfg, {"attacker": [0.91, 0.93, 0.92],
                                    "defender": [0.50, 0.52, 0.51]})
    experiment = keepout_experiments.experiments(cfg)["challengers"]
    rows = experiment.rows(results)
    thesis = experiment.thesis(rows, results)
    figures = experiment.figures(rows, tmp_path)
    report = render_report(experiment.title, experiment.config, experiment.claims(rows, results),
                           figures, TIMING, experiment.notes, tmp_path, thesis)
    table = report.split("## The thesis's numbers beside ours")[1].split("## Claims")[0]
    assert "| quantity | thesis | ours | thesis inside our interval |" in table
    lines = {line.split(" | ")[0]: line for line in table.splitlines() if line.startswith("|")}
    attacker = lines["| " + WINNING_RATE["attacker"].quantity]
    defender = lines["| " + WINNING_RATE["defender"].quantity]
    assert "| 92% |" in attacker and "| 92.0% [" in attacker and "| yes |" in attacker
    assert "| 85% |" in defender and "| 51.0% [" in defender and "| no |" in defender
    assert "line 2380" in attacker
    assert "Figure 6.8" in table and "not stated in the text" in table
    # the figure: our bars, and the thesis's values as markers labelled "thesis"
    assert [p.name for p in figures] == ["challengers.png", "winning_rate.png"]
    axes = captured["winning_rate.png"].axes[0]
    marks = [line for line in axes.lines if line.get_label() == "thesis"]
    assert len(marks) == 1
    np.testing.assert_allclose(marks[0].get_ydata(), [0.92, 0.85])
    heights = [bar.get_height() for bar in axes.patches]
    np.testing.assert_allclose(heights, [0.92, 0.51])
    caption = " ".join(t.get_text() for t in captured["winning_rate.png"].texts)
    assert "Whiskers" in caption and "thesis" in caption


@pytest.mark.parametrize("module, figures", [
    (goofspiel_experiments, {"challengers": ["6.3"], "improvement": ["6.4", "6.5"],
                             "learning-curve": ["6.6"]}),
    (keepout_experiments, {"improvement": ["6.9"], "learning-curve": ["6.10"]}),
])
def test_every_experiment_says_what_the_thesis_states_of_its_figures(module, figures):
    config = (module.GoofspielExperimentConfig if module is goofspiel_experiments
              else module.KeepoutExperimentConfig)()
    for name, numbers in figures.items():
        rows = module.experiments(config)[name].thesis([], {})
        quantities = [r.quantity for r in rows]
        for number in numbers:
            assert any(q.startswith(f"Figure {number} ") for q in quantities), (name, number)
        report = render_report("t", {}, [], [], TIMING, [], Path("."), rows)
        assert "## The thesis's numbers beside ours" in report
        assert all(f"| {r.thesis} |" in report for r in rows)


@pytest.mark.skipif(not THESIS_TEXT.is_file(), reason="the thesis's text is not here")
def test_the_cited_lines_say_what_is_cited():
    lines = THESIS_TEXT.read_text().splitlines()
    assert "92% of its updates" in lines[2380 - 1] and "only uses it for 85%" in lines[2379]
    assert "around 40%" in lines[2413 - 1] and "70% in the defender" in lines[2412]
    for number, (_, caption, _, said) in FIGURES.items():
        assert lines[caption - 1].startswith(f"Figure {number}:"), number
        # the statement's paragraph names its figure (6.8's follows the one that does)
        assert f"Figure {number}" in lines[said - 1] or (number == "6.8" and
                                                          "Figure 6.8" in lines[said - 5])


def test_the_most_probable_action_is_measured_without_changing_the_evaluation(tmp_path):
    """§6.4.2's 40% / 70%: each side's largest action probability averaged over its
    decisions in LL v. LL; noting it leaves the trials as they were."""
    from keepout.task.training import Run, TrainConfig

    summary = Run(TrainConfig(trials=6, checkpoint_every=3), tmp_path / "run").train()
    train = TrainConfig(trials=6).to_dict()
    policies = {side: str(summary.policies[side]) for side in ("attacker", "defender")}
    args = (train, policies["attacker"], policies["defender"], 3, 5, lambda _k: None, 0)
    plain = keepout_experiments._evaluate(*args)
    noted = keepout_experiments._evaluate(*args, peaks=True)
    assert {k: noted[k] for k in plain} == plain and "most_probable" not in plain
    n_actions = TrainConfig().keepout.n_actions
    for side in ("attacker", "defender"):
        assert 1 / n_actions < noted["most_probable"][side] <= 1.0
    uniform = keepout_experiments._evaluate(train, "random", "random", 2, 5, lambda _k: None,
                                            0, peaks=True)
    np.testing.assert_allclose(list(uniform["most_probable"].values()), 1 / n_actions)


def test_the_improvement_report_puts_40_and_70_percent_beside_ours():
    cfg = keepout_experiments.KeepoutExperimentConfig(algorithms=("wolf",), runs=3)
    rows = [{"algorithm": "wolf", "run": r, "pairing": pairing, "value": 0.5, "sd": 0.1,
             "n": 10, "success": 0.5,
             "most_probable_attacker": a if pairing == "LL v. LL" else None,
             "most_probable_defender": d if pairing == "LL v. LL" else None}
            for r, (a, d) in enumerate([(0.41, 0.50), (0.39, 0.52), (0.40, 0.51)])
            for pairing in keepout_experiments.PAIRINGS]
    thesis = keepout_experiments.experiments(cfg)["improvement"].thesis(rows, {})
    by_quantity = {row.quantity: row for row in thesis}
    attacker = by_quantity[MOST_PROBABLE_ACTION["attacker"].quantity]
    defender = by_quantity[MOST_PROBABLE_ACTION["defender"].quantity]
    assert attacker.thesis == "around 40%" and attacker.ours.startswith("40.0% [")
    assert attacker.inside == "yes" and defender.inside == "no"
