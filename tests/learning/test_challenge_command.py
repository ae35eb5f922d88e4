"""``keepout challenge --game goofspiel|gridsoccer``: every challenger kind, the worst case
named; kinds a game cannot offer refused with one line before any work."""

from __future__ import annotations

import json

import numpy as np

from keepout.cli import main
from keepout.learning.games.goofspiel import goofspiel_coder, play_agents
from keepout.learning.games.gridsoccer import GridSoccer, soccer_config, train
from keepout.learning.grawolf import GraWoLF, Variant, goofspiel_config
from keepout.learning.phc import PHCVariant, PolicyHillClimber


def test_goofspiel_policy_against_each_kind(tmp_path, capsys):
    coder = goofspiel_coder(3)
    one, two = (GraWoLF(goofspiel_config(coder.table_size, Variant.FAST)) for _ in "ab")
    rng = np.random.default_rng(0)
    for _ in range(300):
        play_agents(3, one, two, coder, rng)
    path = tmp_path / "one.npz"
    one.save(path)
    argv = ["challenge", str(path), "--game", "goofspiel", "--cards", "3", "--trials", "200",
            "--eval-trials", "200"]
    assert main(argv) == 0
    out = capsys.readouterr().out
    assert "grawolf" in out and "exact" in out and "worst case found by: " in out
    assert main([*argv, "--json"]) == 0
    result = json.loads(capsys.readouterr().out)
    kinds = {r["kind"]: r["value"] for r in result["challengers"]}
    assert set(kinds) == {"grawolf", "exact"}
    assert result["worst_case_found_by"] == min(kinds, key=kinds.get)
    assert main([*argv[:5], "9", "--challenger", "exact"]) == 2
    assert "no exact best response" in capsys.readouterr().err


def test_gridsoccer_policy_against_each_kind(tmp_path, capsys):
    a, b = (PolicyHillClimber(soccer_config(PHCVariant.WOLF)) for _ in "ab")
    train(GridSoccer(np.random.default_rng(1)), a, b, 2000)
    path = tmp_path / "a.npz"
    a.save(path)
    assert main(["challenge", str(path), "--game", "gridsoccer", "--trials", "2000",
                 "--eval-trials", "2000"]) == 0
    out = capsys.readouterr().out
    exact = float(out.split("  exact")[1].split()[0])
    learned = float(out.split("  grawolf")[1].split()[0])
    found = out.split("worst case found by: ")[1].split()[0]
    assert found == ("exact" if exact < learned else "grawolf")


def test_keepout_refuses_exact_before_any_work(tmp_path, capsys):
    policy = tmp_path / "none.npz"
    assert main(["challenge", str(policy), "--side", "attacker", "--challenger",
                 "exact"]) == 2
    assert "no exact best response for keepout" in capsys.readouterr().err
    assert not list(tmp_path.iterdir())
