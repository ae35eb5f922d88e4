"""``keepout experiment``: the thesis's evaluations of §6.3-§6.4 as resumable Ray sweeps."""

from __future__ import annotations

import argparse
import json
import os

from keepout.cli import numbers

EXPERIMENTS = ("challengers", "improvement", "learning-curve")
GAMES = ("keepout", "goofspiel")

#: Tiny sizes that exercise every step in about a minute on two cores.
SMOKE = {
    "keepout": {"algorithms": ["wolf", "fast"], "runs": 2, "train_trials": 20,
                "freeze_at": [10, 20], "challenger_trials": 10, "eval_trials": 10,
                "checkpoint_every": 5, "block": 5},
    "goofspiel": {"sizes": [4], "runs": 2, "train_games": 200, "snapshot_every": 100,
                  "challenger_games": 200, "eval_games": 100, "curve_size": 4,
                  "curve_every": 50, "curve_eval_games": 50},
}


#: One core's seconds per unit of work (a keepout trial, a goofspiel game), for the estimate
#: printed before a sweep starts (README, Benchmarks: 4,000 keepout training trials took
#: 259 s under load; goofspiel self-play runs 2,033 games/s at n = 13, its largest size).
PRIOR_SECONDS = {"keepout": 0.065, "goofspiel": 0.0005}
#: A sweep estimated longer than this on this machine runs only with --yes, s.
ASK_ABOVE_S = 3600.0


def register(subparsers: argparse._SubParsersAction) -> None:
    parser = subparsers.add_parser(
        "experiment", help="run the thesis's evaluations as a Ray sweep",
        description="Challengers (Figures 6.3, 6.8), improvement over the initial policy "
                    "(6.4, 6.5, 6.9) and value while learning (6.6, 6.10) for keepout or "
                    "goofspiel. Every independent run is a Ray task; a stopped sweep resumes "
                    "where it stopped. Writes OUT/<experiment>/{config.json, results.csv, "
                    "*.png, report.md}.")
    parser.add_argument("experiment", choices=EXPERIMENTS)
    parser.add_argument("--game", choices=GAMES, default="keepout")
    parser.add_argument("--config", metavar="FILE",
                        help="settings from a JSON or TOML file (flags override it)")
    parser.add_argument("--preset", choices=("full", "smoke"), default="full",
                        help="starting sizes: the thesis's (full) or tiny ones (smoke)")
    parser.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                        help="one setting (value as JSON, else a string); dotted keys reach "
                             "nested ones, e.g. keepout.collision_rule=false; repeatable")
    parser.add_argument("--runs", type=numbers.count, help="independent runs per algorithm")
    parser.add_argument("--seed", type=numbers.seed, help="base seed of the sweep")
    parser.add_argument("--algorithms", help="comma-separated, of wolf,fast,slow")
    parser.add_argument("--out", help="sweep folder (default: runs/experiments/<game>)")
    from keepout.realism import add_realism_argument

    add_realism_argument(parser, None, "thesis; keepout only: sets the sensing, and latency "
                                       "and position_noise unless the file or --set does")
    parser.add_argument("--address", help="join a Ray cluster (auto, ray://host:10001); "
                                          "the folder must be on a shared filesystem")
    parser.add_argument("--num-cpus", type=numbers.count, help="CPUs of the local Ray instance")
    parser.add_argument("--max-retries", type=numbers.count0, default=3,
                        help="times a task whose worker died is run again")
    parser.add_argument("--yes", action="store_true",
                        help="run even when the estimate exceeds an hour on this machine")
    parser.add_argument("--quiet", action="store_true",
                        help="no progress bar, no estimate, no Ray start-up lines")
    parser.set_defaults(func=run_experiment_command)


def _parse_value(text: str):
    try:
        return json.loads(text)
    except json.JSONDecodeError:
        return text


def settings(args: argparse.Namespace) -> dict:
    """Preset, then config file, then ``--set``, then named flags."""
    from keepout.experiments.files import load_config_file

    spec = json.loads(json.dumps(SMOKE[args.game])) if args.preset == "smoke" else {}
    if args.config:
        spec.update(load_config_file(args.config))
    for item in args.set:
        key, sep, value = item.partition("=")
        if not sep:
            raise ValueError(f"--set wants KEY=VALUE, got {item!r}")
        *parents, leaf = key.split(".")
        node = spec
        for parent in parents:
            node = node.setdefault(parent, {})
            if not isinstance(node, dict):
                raise ValueError(f"--set {item!r}: {parent} is not a table of settings")
        node[leaf] = _parse_value(value)
    for name in ("runs", "seed"):
        if getattr(args, name) is not None:
            spec[name] = getattr(args, name)
    if args.algorithms:
        spec["algorithms"] = [a.strip() for a in args.algorithms.split(",") if a.strip()]
    if args.realism is not None:
        if args.game != "keepout":
            raise ValueError(f"--realism: {args.game} builds no world (keepout only)")
        import dataclasses

        from keepout.realism import load_realism

        realism = load_realism(args.realism)
        spec["realism"], spec["sensing"] = realism.name, dataclasses.asdict(realism.world)
        spec.setdefault("latency", realism.world.total_latency)
        spec.setdefault("position_noise", realism.world.position_noise)
    return spec


def run_experiment_command(args: argparse.Namespace) -> int:
    from pathlib import Path

    from keepout.experiments import goofspiel_experiments, keepout_experiments
    from keepout.experiments.experiment import run_experiment
    from keepout.experiments.runner import RayOptions

    spec = settings(args)
    if args.game == "keepout":
        experiments = keepout_experiments.experiments(
            keepout_experiments.KeepoutExperimentConfig.from_dict(spec))
    else:
        experiments = goofspiel_experiments.experiments(
            goofspiel_experiments.GoofspielExperimentConfig.from_dict(spec))
    out = Path(args.out or f"runs/experiments/{args.game}")
    experiment = experiments[args.experiment]
    units, core_s = cost_estimate(experiment, out)
    cores = args.num_cpus or os.cpu_count() or 1
    hours = core_s / cores / 3600
    if not args.quiet:
        print(f"estimate: {units:,} {experiment.unit}s to run, about {core_s / 3600:.2f} "
              f"core-hours: {hours:.2f} h on {cores} core(s) of this machine", flush=True)
    if core_s / cores > ASK_ABOVE_S and not args.yes:
        raise ValueError(f"this sweep would take about {hours:.1f} h on this machine (over "
                         f"an hour): add --yes to run it, or use --preset smoke, fewer --runs "
                         f"or a cluster (--address)")
    from keepout.cli.warmup import announce

    announce(args.quiet)
    if args.game == "keepout":
        from keepout.cli.warmup import warm_up_keepout
        config = keepout_experiments.KeepoutExperimentConfig.from_dict(spec)
        warm_up_keepout(config.task, args.quiet)
    options = RayOptions(address=args.address, num_cpus=args.num_cpus,
                         max_retries=args.max_retries, quiet=args.quiet)
    report = run_experiment(experiment, out, options,
                            show_progress=not args.quiet)
    print(f"report:  {report}")
    print(f"results: {report.parent / 'results.csv'}")
    print(report.read_text().split("## Figures")[0].split("## Claims")[-1].strip())
    return 0


def cost_estimate(experiment, out) -> tuple[int, float]:
    """(units of work left, one core's seconds for them) of a sweep in ``out``: the tasks
    not complete there, at :data:`PRIOR_SECONDS`."""
    from keepout.experiments.runner import completed

    units = sum(task.cost for task in experiment.tasks if completed(out, task) is None)
    return units, units * PRIOR_SECONDS[experiment.game]
