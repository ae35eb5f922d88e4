"""The thesis's own numbers for the experiments we reproduce, each with where it is stated,
so that every report and figure can put them beside ours.

Bowling's thesis gives its Chapter 6 results as plots; its text states only a few of their
values. What is here is what the text states (its section and the line of the thesis's text
where it stands), nothing guessed: no value is read off a plot, since the figures' images
are not part of the text we work from. A figure whose values the text does not state says so
in the report's table (:func:`unstated`), beside where our values are.

Chapter 7's Table 7.8 (the play comparison) lives with the plays:
:data:`keepout.soccer.adaptation.THESIS_TABLE_7_8`, reported by
:mod:`keepout.soccer.evaluation` with our rates beside it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from keepout.experiments.stats import Sample


@dataclass(frozen=True)
class Stated:
    """A value the thesis states: what it measures, the value, as printed, and where."""

    quantity: str
    value: float
    printed: str
    where: str


@dataclass(frozen=True)
class Beside:
    """One row of a report's thesis table: the thesis's value (or that it states none), ours,
    whether the thesis's value lies in our 95% interval, and where the thesis states it."""

    quantity: str
    thesis: str
    ours: str
    inside: str
    where: str


#: §6.4.2, "Challengers": "the attacker uses its winning (slow) learning rate for 92% of
#: its updates, while the defender only uses it for 85%" (WoLF in self-play, 4,000 trials).
WINNING_RATE = {
    "attacker": Stated("WoLF attacker: fraction of updates at the winning rate δ_w", 0.92,
                       "92%", "§6.4.2 Challengers (thesis text line 2380)"),
    "defender": Stated("WoLF defender: fraction of updates at the winning rate δ_w", 0.85,
                       "85%", "§6.4.2 Challengers (thesis text line 2380)"),
}

#: §6.4.2, "Learned Policies": "the most probable action in any state visited has
#: probability on average around 40% in the attacker's learned policy, and 70% in the
#: defender's". Ours: the mean over the decisions of WoLF's LL v. LL evaluation.
MOST_PROBABLE_ACTION = {
    "attacker": Stated("WoLF's learned attacker: mean probability of its most probable "
                       "action (LL v. LL decisions)",
                       0.40, "around 40%", "§6.4.2 Learned Policies (thesis text line 2413)"),
    "defender": Stated("WoLF's learned defender: mean probability of its most probable "
                       "action (LL v. LL decisions)",
                       0.70, "around 70%", "§6.4.2 Learned Policies (thesis text line 2413)"),
}

#: Each reproduced figure: its title, its caption's line in the thesis text, what the text
#: states about its values (none of them numerically), and that statement's line.
FIGURES = {
    "6.3": ("Goofspiel: results against challengers", 2313,
            "WoLF above random, Fast and Slow after 40,000 games, significant at 95% for "
            "n = 4, 8, 13", 2313),
    "6.4": ("Goofspiel: learned policies versus the random policy", 2318,
            "learned policies significantly better than random for all three n", 2322),
    "6.5": ("Goofspiel: learned policies versus random throughout learning", 2329,
            "improvement early, then levelling off or diminishing; the numbers printed on "
            "its bars are in the image only", 2324),
    "6.6": ("Goofspiel: expected value while learning", 2342,
            "oscillates around zero, with lower amplitude for WoLF", 2333),
    "6.8": ("Keepout: results against challengers", 2372,
            "WoLF's defender significantly more robust than Fast's and Slow's; its attacker "
            "better than Fast's, indistinguishable from Slow's", 2378),
    "6.9": ("Keepout: learned policies versus the random policy", 2399,
            "LL v. R > LL v. LL (holds); LL v. LL > R v. LL not significant; LL v. R "
            "significantly above R v. LL", 2390),
    "6.10": ("Keepout: expected value of policies while learning", 2404,
             "no conclusion drawn", 2392),
}


def beside(stated: Stated, ours: Sample) -> Beside:
    """The thesis's value beside our sample's mean and 95% interval, as percentages (the
    values stated here are fractions: the interval is clipped to ``[0, 1]``), and whether
    the thesis's value lies in it."""
    half = ours.half_width
    if math.isnan(half):
        inside, shown = "untestable (one value)", f"{ours.mean:.1%} (n={ours.n} {ours.unit})"
    else:
        low, high = max(ours.mean - half, 0.0), min(ours.mean + half, 1.0)
        inside = "yes" if low <= stated.value <= high else "no"
        shown = f"{ours.mean:.1%} [{low:.1%}, {high:.1%}] (n={ours.n} {ours.unit})"
    return Beside(stated.quantity, stated.printed, shown, inside, stated.where)


def not_measured(stated: Stated, why: str) -> Beside:
    """A value the thesis states that these experiments do not measure."""
    return Beside(stated.quantity, stated.printed, f"not measured ({why})", "–",
                  stated.where)


def unstated(figure: str, ours: str) -> Beside:
    """A figure whose values the thesis's text does not state: what it does state, and
    where our values are."""
    title, caption, statement, said = FIGURES[figure]
    return Beside(f"Figure {figure} ({title}): plotted values",
                  f"not stated in the text (it states: {statement})", ours, "–",
                  f"Figure {figure}: caption at thesis text line {caption}, the statement "
                  f"at line {said}")
