"""``keepout soccer``: the play language and playbook adaptation (thesis §7.2-7.3).

``show FILE`` parses a play and prints its structure; ``adapt`` computes the expected
success rate of playbook adaptation on a success table (Table 7.8 by default, or a measured
one as CSV, e.g. the ``table.csv`` that ``plays`` writes) and draws Figure 7.5; ``plays``
runs the play evaluation of §7.3.2 with a pluggable trial function; ``record`` writes one
of its trials to a rerun recording; ``match`` plays two teams of tactics on the soccer world
and prints the score (and writes a rerun recording with ``--record``).
"""

from __future__ import annotations

import argparse

from keepout.cli import numbers


def register(subparsers: argparse._SubParsersAction) -> None:
    parser = subparsers.add_parser(
        "soccer", help="robot soccer's plays and playbook adaptation (§7.2-7.3)",
        description="Robot soccer's strategy layer: parse plays, simulate playbook "
                    "adaptation on a success table.")
    sub = parser.add_subparsers(dest="soccer_command", metavar="SUBCOMMAND", required=True)

    show = sub.add_parser("show", help="parse a play file and print its structure",
                          description="Parse FILE in the play language (Tables 7.2, 7.4, "
                                      "7.5) and print it: the parsed structure (metres), "
                                      "then the play in canonical spelling (millimetres).")
    show.add_argument("file", metavar="FILE")
    _add_quiet(show)
    show.set_defaults(func=_show)

    adapt = sub.add_parser(
        "adapt", help="expected success rate of playbook adaptation (Figure 7.5)",
        description="Simulate the normalized rule of §7.3.2 (and the competition rule, "
                    "and WoLF-PHC over plays) on a play-v.-defence success table: ESR over "
                    "TRIALS trials averaged over RUNS runs, against each defence, plus a "
                    "defence that switches half-way. Writes OUT/adaptation.png and "
                    "OUT/adaptation.csv and prints the key numbers.")
    adapt.add_argument("--table", metavar="CSV",
                       help="success table 'play,<defence>,...' (default: Table 7.8)")
    adapt.add_argument("--defences", default="block,active_def",
                       help="defences of the ESR panels, comma-separated")
    adapt.add_argument("--switch", default="block,active_def", metavar="FIRST,SECOND",
                       help="the defence that switches half-way ('' for none)")
    adapt.add_argument("--trials", type=numbers.count, default=100)
    adapt.add_argument("--runs", type=numbers.count, default=50_000)
    adapt.add_argument("--seed", type=numbers.seed, default=0)
    adapt.add_argument("--miss-as", default="completed",
                       choices=("completed", "aborted", "failed"),
                       help="the result a miss counts as under the competition rule")
    adapt.add_argument("--min-weight", type=numbers.positive, default=1e-6,
                       help="floor of the weights relative to the largest (the rules' bound)")
    adapt.add_argument("--no-wolf", action="store_true", help="leave out WoLF-PHC")
    adapt.add_argument("--out", default="soccer-adapt", metavar="DIR")
    _add_quiet(adapt)
    adapt.set_defaults(func=_adapt)
    _register_plays(sub)
    _register_record(sub)

    from keepout.realism import add_realism_argument

    match = sub.add_parser(
        "match", help="a match of two teams of tactics; prints the score",
        description="Play HOME against AWAY on the soccer world, each robot running one "
                    "tactic (a fixed assignment: plays come later). A team is a number of "
                    "robots (a default line-up) or its tactics in play text, separated by "
                    "commas: 'goalie,shoot Aim'. Prints the score; --record writes a rerun "
                    "recording.")
    match.add_argument("--home", default="5", help="robots or tactics (default 5)")
    match.add_argument("--away", default="5", help="robots or tactics (default 5)")
    match.add_argument("--seconds", type=numbers.positive, default=60.0)
    match.add_argument("--field", default="2002", help="field preset: 2002 or division_b")
    match.add_argument("--kind", default="omni", choices=("omni", "diff"))
    match.add_argument("--seed", type=numbers.seed, default=0)
    match.add_argument("--record", metavar="FILE.rrd", help="write a rerun recording")
    add_realism_argument(match)
    _add_quiet(match)
    match.set_defaults(func=_match)


def _show(args: argparse.Namespace) -> int:
    from keepout.soccer.play_language import load_play

    print(load_play(args.file).describe())
    return 0


def _adapt(args: argparse.Namespace) -> int:
    from pathlib import Path

    from keepout.soccer.adaptation import THESIS_TABLE_7_8, WoLFPlays, load_table
    from keepout.soccer.adaptation_report import draw_figure, run_study, summary, write_csv
    from keepout.soccer.play import Result

    if not 0 < args.min_weight <= 1:
        raise ValueError(f"--min-weight must lie in (0, 1], got {args.min_weight}")
    if args.trials < 2 or args.runs < 2:
        raise ValueError(f"--trials and --runs must be at least 2, got {args.trials}, "
                         f"{args.runs}")
    table = load_table(args.table) if args.table else THESIS_TABLE_7_8
    defences = tuple(d.strip() for d in args.defences.split(",") if d.strip())
    if not defences:
        raise ValueError("--defences names no defence")
    for defence in defences:
        table.against(defence)
    switch = tuple(d.strip() for d in args.switch.split(",") if d.strip())
    if switch and len(switch) != 2:
        raise ValueError(f"--switch needs FIRST,SECOND, got {args.switch!r}")
    for defence in switch:
        table.against(defence)
    out = Path(args.out)
    if out.exists() and not out.is_dir():
        raise ValueError(f"--out {out} exists and is not a folder")
    study = run_study(table, defences, trials=args.trials, runs=args.runs, seed=args.seed,
                      miss=Result(args.miss_as), wolf=None if args.no_wolf else WoLFPlays(),
                      switch=switch or None, min_weight=args.min_weight)
    print(summary(study))
    csv_path = write_csv(study, out / "adaptation.csv")
    png_path = draw_figure(study, out / "adaptation.png")
    print(f"wrote {csv_path} and {png_path}")
    return 0


def _register_plays(sub: argparse._SubParsersAction) -> None:
    plays = sub.add_parser(
        "plays", help="the play evaluation of §7.3.2 (Table 7.8)",
        description="Run the four offensive plays of Table 7.7 against the three defences "
                    "(two attackers v. one defender from kick-off; success = a goal within "
                    "the time limit), TRIALS trials a pairing spread over cores by the "
                    "experiments runner (resumable), and print the table beside Table 7.8 "
                    "with 95%% intervals and the thesis's claims checked on it. Writes "
                    "OUT/table.csv (what 'adapt --table' reads), OUT/pairings.csv and "
                    "OUT/report.md.")
    plays.add_argument("--trials", type=numbers.count, default=750, help="per pairing")
    plays.add_argument("--seed", type=numbers.seed, default=0)
    plays.add_argument("--chunk", type=numbers.count, default=125, help="trials per task")
    plays.add_argument("--time-limit", type=numbers.positive, default=20.0, metavar="S")
    plays.add_argument("--trial", default=None, metavar="MODULE:FUNCTION",
                       help="the trial function (default: the soccer match's; "
                            "keepout.soccer.evaluation:table_trial resamples Table 7.8)")
    plays.add_argument("--bootstrap", type=numbers.count0, default=200,
                       help="parametric bootstrap resamples for the best-response claim "
                            "(a linear programme per play each, some ms apiece)")
    plays.add_argument("--in-process", action="store_true",
                       help="run the tasks one by one in this process, without Ray")
    plays.add_argument("--address", help="join a Ray cluster (auto, ray://host:10001)")
    plays.add_argument("--num-cpus", type=numbers.count, help="CPUs of the local Ray instance")
    plays.add_argument("--max-retries", type=numbers.count0, default=3)
    plays.add_argument("--quiet", action="store_true", help="no progress bar")
    plays.add_argument("--out", default="soccer-plays", metavar="DIR")
    from keepout.realism import add_realism_argument

    add_realism_argument(plays)
    plays.set_defaults(func=_plays)


def _plays(args: argparse.Namespace) -> int:
    from pathlib import Path

    from keepout.experiments.runner import RayOptions
    from keepout.soccer.evaluation import (
        MATCH_TRIAL,
        EvaluationConfig,
        check_claims,
        render_claims,
        render_table,
        run_evaluation,
        thesis_counts,
    )

    out = Path(args.out)
    if out.exists() and not out.is_dir():
        raise ValueError(f"--out {out} exists and is not a folder")
    config = EvaluationConfig(trials=args.trials, seed=args.seed, chunk=args.chunk,
                              time_limit=args.time_limit, trial=args.trial or MATCH_TRIAL,
                              realism=args.realism)
    options = RayOptions(address=args.address, num_cpus=args.num_cpus,
                         max_retries=args.max_retries)
    measured, check, paths = run_evaluation(config, out, options, in_process=args.in_process,
                                            show_progress=not args.quiet,
                                            bootstrap=args.bootstrap)
    thesis = thesis_counts()
    print(render_table(measured))
    print(render_claims(check, measured.defences))
    print("\nthesis Table 7.8:")
    print(render_claims(check_claims(thesis, bootstrap=args.bootstrap, seed=args.seed),
                        thesis.defences))
    print(f"\nwrote {paths['table']}, {paths['pairings']}, {paths['report']} and "
          f"{paths['json']}")


def _add_quiet(parser: argparse.ArgumentParser) -> None:
    """``--quiet``, as on every keepout command; these subcommands show no progress, so it
    changes nothing they print (their results)."""
    parser.add_argument("--quiet", action="store_true",
                        help="no progress output (this command prints only its result)")


def _register_record(sub: argparse._SubParsersAction) -> None:
    from keepout.cli.record import add_destination

    record = sub.add_parser(
        "record", help="record one play-evaluation trial to a rerun .rrd file",
        description="Run one trial of the play evaluation (two attackers running OFFENCE "
                    "from the kick-off against one defender running DEFENCE) and write it "
                    "to OUT/recording.rrd (or --file FILE.rrd): every robot's role and "
                    "tactic, the plays' names and results, and the trial's outcome. A play "
                    "is a Table 7.7 name ('Shoot 1', 'brick') or a play file.")
    record.add_argument("--offence", default="Shoot 1", help="play name or file")
    record.add_argument("--defence", default="block", help="play name or file")
    record.add_argument("--seed", type=numbers.seed, default=0)
    record.add_argument("--time-limit", type=numbers.positive, default=20.0, metavar="S")
    add_destination(record, "runs/soccer-recording")
    _add_quiet(record)
    record.set_defaults(func=_record)


def evaluation_play(text: str):
    """A play of Table 7.7 by name, or a play file."""
    from pathlib import Path

    from keepout.soccer.evaluation import evaluation_plays
    from keepout.soccer.play_language import load_play

    offences, defences = evaluation_plays()
    by_name = {play.name: play for play in offences + defences}
    if text in by_name:
        return by_name[text]
    if Path(text).is_file():
        return load_play(text)
    raise ValueError(f"no play {text!r}: not a file, nor one of {', '.join(by_name)}")


def _record(args: argparse.Namespace) -> int:
    from keepout.cli.record import destination
    from keepout.soccer.match_recording import record_play_trial

    offence, defence = evaluation_play(args.offence), evaluation_play(args.defence)
    out = destination(args)
    out.parent.mkdir(parents=True, exist_ok=True)
    scored = record_play_trial(offence, defence, out, seed=args.seed,
                               time_limit=args.time_limit)
    print(f"{offence.name} v {defence.name}, seed {args.seed}: "
          + ("goal (success)" if scored else f"no goal in {args.time_limit:g} s (failure)"))
    print(f"wrote {out} (view with `rerun {out}`)")
    return 0


#: The default line-ups, by team size: a goalie, then the rest of the team.
LINEUP = ("goalie", "shoot Aim", "block 300 900 0", "mark 0 from_ball",
          "position_for_pass {R {600 -400} {600 400} 300}", "defend_point {-1400 0} 400 900")


def team_tactics(text: str) -> list[str]:
    """A team given as a number of robots (the default line-up) or as its tactics."""
    text = text.strip()
    if text.isdigit():
        n = int(text)
        if not 1 <= n <= len(LINEUP):
            raise ValueError(f"a team has 1 to {len(LINEUP)} robots, got {n}")
        return ["shoot Aim"] if n == 1 else list(LINEUP[:n])
    return [part.strip() for part in text.split(",") if part.strip()]


def _match(args: argparse.Namespace) -> int:
    from keepout.realism import load_realism
    from keepout.soccer.field import field_preset
    from keepout.soccer.match import Match

    preset = field_preset(args.field)
    realism = load_realism(args.realism)
    home, away = team_tactics(args.home), team_tactics(args.away)
    if args.record:
        from keepout.task.recording import check_output_path

        check_output_path(args.record)
    match = Match(home, away, field=preset, config=realism.world, seed=args.seed,
                  kinds=args.kind, seconds=args.seconds)
    if args.record:
        from keepout.soccer.match_recording import record_match

        result = record_match(match, args.record)
    else:
        result = match.play()
    print(f"{preset.name} field, realism {realism.name}: {result}")
    for time, scorer in result.goals:
        print(f"  goal by {scorer} at {time:.1f} s")
    if args.record:
        print(f"wrote {args.record}")
    return 0
