"""Robot soccer's strategy layer (thesis §7.2-7.3), the parts that need no match yet.

* :mod:`keepout.soccer.tactic_specs`: the tactics of Tables 7.1 and 7.6 and the parameters
  each accepts (their behaviour comes with the match);
* :mod:`keepout.soccer.play`: the typed, frozen structure of a parsed play;
* :mod:`keepout.soccer.play_language`: the parser for the text format of Tables 7.2, 7.4 and
  7.5 (millimetres in the text, metres inside);
* :mod:`keepout.soccer.view` and :mod:`keepout.soccer.predicates`: a team's tracked view and
  the state predicates of Table 7.3 evaluated on it;
* :mod:`keepout.soccer.playbook`: play selection Pr(p|w) = w_p / sum w, the competition and
  normalized adaptation rules, playbooks as folders of play files, weights saved atomically;
* :mod:`keepout.soccer.adaptation`: the expected success rate of adaptation on a table of
  play-v.-defence success rates (Table 7.8, Figure 7.5), and WoLF-PHC over plays;
* :mod:`keepout.soccer.adaptation_report`: the study ``keepout soccer adapt`` runs, its
  summary, CSV and figure;
* :mod:`keepout.soccer.execution`: play execution (§7.2.3) against a small tactic protocol,
  and :mod:`keepout.soccer.tactic_adapter`, where the match's tactics plug in;
* :mod:`keepout.soccer.match_playbook`: a match's playbook, adapted and saved atomically
  after every play, resumable; :mod:`keepout.soccer.strategy`: select, execute, adapt;
* :mod:`keepout.soccer.evaluation`: the play evaluation of §7.3.2 (``keepout soccer
  plays``), its table beside Table 7.8 and the thesis's claims checked on a table.

The match (issue 20, part 1):

* :mod:`keepout.soccer.field`: the 2002 field (walls) and the Division B field (no walls,
  six a side) as MJCF, with goals, goal sites and kick-off positions;
* :mod:`keepout.soccer.world`: :class:`~keepout.soccer.world.SoccerWorld`, the world with
  the kicker and dribbler (:mod:`keepout.sim.ball_handling`) and the goals' sensors;
* :mod:`keepout.soccer.referee`: the compiled referee (goals, out of play, stuck ball,
  time limit), also as the engine's ``cfunc`` referee;
* :mod:`keepout.soccer.tactics`: the tactics' behaviour (what is missing: ``MISSING``);
* :mod:`keepout.soccer.match`: a match of tactics on the engine; ``match_recording`` its
  rerun file; :mod:`keepout.soccer.scenarios` the tactic rates; :mod:`keepout.soccer.env`
  the PettingZoo environment.

The plays of Tables 7.2, 7.4 and 7.5 ship in ``keepout/soccer/plays/``, those of Table 7.7
in ``plays/table_7_7/`` and the three defences in ``plays/defences/``.
"""
