"""The tactics: one robot's behaviours (thesis §7.1.2, Tables 7.1 and 7.6), at decision rate.

A tactic reads its robot's :class:`RobotView` -- what that robot's own tracker estimates,
never the true state, in the team's frame (+x towards the opponents' goal) -- and writes a
:class:`Order` (go to a pose, stop, hold a velocity, kick, dribble), which the match turns
into the robot's row of the command record. :meth:`Tactic.step` returns its
:class:`Status`: ``SUCCEEDED`` once its sub-goal is reached (a shot or pass kicked, a
position held, the ball under control), ``FAILED`` when it cannot go on.

:func:`make_tactic` builds one from play text (``"shoot Aim"``, ``"defend_point {-1400 250}
500 1000"``) or a parsed :class:`~keepout.soccer.play.TacticCall`, with the play language's
checks. Implemented: all 28 tactics of Table 7.1 (with Table 7.6's parameters), plus
``none``; :data:`MISSING` (now empty) lists any of Table 7.1 not implemented.
"""

from __future__ import annotations

import enum
import math
from dataclasses import dataclass, field

import numpy as np

from keepout.soccer.field import FieldPreset
from keepout.soccer.play import Circle, Coordinate, Rectangle, TacticCall
from keepout.soccer.play_language import parse_tactic
from keepout.soccer.shot import AIM_POINTS, best_shot_y, dribble_point, shot_clearances
from keepout.soccer.tactic_specs import TACTICS
from keepout.soccer.vec2 import hypot, sign_or_one, unit, xy

ROBOT_RADIUS = 0.09  # m
BALL_RADIUS = 0.0215  # m
TOUCH = ROBOT_RADIUS + BALL_RADIUS  # robot centre to ball centre when touching, m
AT_POSITION = 0.05  # a position counts as reached within this, m
KICK_ALIGNMENT = math.radians(8)  # kick only when the heading is this close to the aim
KICKED_SPEED = 0.5  # a ball this fast (m/s) is taken as kicked, m/s


class Status(enum.Enum):
    RUNNING = "running"
    SUCCEEDED = "succeeded"
    FAILED = "failed"


@dataclass
class RobotView:
    """One robot's view at one decision, team frame (m, m/s, rad, s).

    Attributes:
        pose: own ``[x, y, theta]`` estimate.
        velocity: own ``[vx, vy]`` estimate.
        ball: the ball's estimated position; ``ball_velocity`` its velocity.
        teammates: (k, 2) the robots of the team, by team index (own row: own estimate).
        opponents: (m, 2) the other team's robots, by their team index.
        index: own team index; ``kicks``: how many times own kicker has fired.
        field: the preset (goals at x = -+ half_length).
        teammate_seen, opponent_seen: (k,) and (m,) whether own tracker has seen each robot
            yet: the robot axes are fixed (robot ``j`` is always row ``j``), and a robot not
            seen is a NaN row. Left out, each row's finiteness.
    """

    pose: np.ndarray
    velocity: np.ndarray
    ball: np.ndarray
    ball_velocity: np.ndarray
    teammates: np.ndarray
    opponents: np.ndarray
    index: int
    kicks: int
    field: FieldPreset
    time: float = 0.0
    teammate_seen: np.ndarray | None = None
    opponent_seen: np.ndarray | None = None

    def __post_init__(self) -> None:
        if self.teammate_seen is None:
            self.teammate_seen = np.isfinite(np.reshape(self.teammates, (-1, 2))).all(axis=1)
        if self.opponent_seen is None:
            self.opponent_seen = np.isfinite(np.reshape(self.opponents, (-1, 2))).all(axis=1)

    @property
    def position(self) -> np.ndarray:
        return self.pose[:2]

    @property
    def seen_opponents(self) -> np.ndarray:
        """(m', 2) the opponents own tracker has seen, the others left out: for what reads
        them all (a shot's clearance), not one by its index."""
        return self.opponents[self.opponent_seen]

    @property
    def their_goal(self) -> np.ndarray:
        return np.array([self.field.half_length, 0.0])

    @property
    def our_goal(self) -> np.ndarray:
        return np.array([-self.field.half_length, 0.0])

    def ball_at_front(self, slack: float = 0.03) -> bool:
        """Whether the ball, as seen, is at the robot's front (kicker and dribbler)."""
        rel = self.ball - self.position
        c, s = math.cos(self.pose[2]), math.sin(self.pose[2])
        along, across = rel[0] * c + rel[1] * s, -rel[0] * s + rel[1] * c
        return TOUCH - 0.02 < along < TOUCH + slack and abs(across) < 0.04


@dataclass
class Order:
    """What a tactic asks of its robot this decision, team frame."""

    mode: str = "stop"  # "stop", "pose" or "velocity"
    x: float = 0.0
    y: float = 0.0
    heading: float | None = None
    vx: float = 0.0
    vy: float = 0.0
    omega: float = 0.0
    kick_speed: float = 0.0
    dribble: float = 0.0

    def go_to(self, point: np.ndarray, heading: float | None = None) -> None:
        self.mode, self.x, self.y, self.heading = "pose", float(point[0]), float(point[1]), \
            None if heading is None else float(heading)

    def stop(self) -> None:
        self.mode = "stop"

    def hold_velocity(self, vx: float, vy: float, omega: float) -> None:
        self.mode, self.vx, self.vy, self.omega = "velocity", vx, vy, omega


def _angle(v: np.ndarray) -> float:
    return math.atan2(float(v[1]), float(v[0]))


def _wrap(a: float) -> float:
    return math.pi - (math.pi - a) % (2 * math.pi)


def _unit(v: np.ndarray) -> np.ndarray:
    return np.array(unit(*xy(v)))


def _inside_xy(view: RobotView, x: float, y: float,
               margin: float = ROBOT_RADIUS + 0.03) -> tuple[float, float]:
    """(x, y) clamped to the field, ``margin`` in from its walls (floats: :func:`_inside`)."""
    f = view.field
    hl, hw = f.half_length - margin, f.half_width - margin
    return min(max(x, -hl), hl), min(max(y, -hw), hw)


def _inside(view: RobotView, point: np.ndarray, margin: float = ROBOT_RADIUS + 0.03) -> np.ndarray:
    return np.array(_inside_xy(view, *xy(point), margin))


def _resolve_xy(view: RobotView, value: Coordinate | Rectangle | Circle) -> tuple[float, float]:
    """A coordinate or a region's centre, on the field (a region's point to go to)."""
    bx, by = xy(view.ball)
    y_sign = sign_or_one(by)
    if isinstance(value, Coordinate):
        return value.resolve_xy(bx, by, y_sign)
    if isinstance(value, Rectangle):
        sx, sy = value.start.resolve_xy(bx, by, y_sign)
        ex, ey = value.end.resolve_xy(bx, by, y_sign)
        return (sx + ex) / 2, (sy + ey) / 2
    return value.centre.resolve_xy(bx, by, y_sign)


def _resolve(view: RobotView, value: Coordinate | Rectangle | Circle) -> np.ndarray:
    """:func:`_resolve_xy` as an array."""
    return np.array(_resolve_xy(view, value))


WALL_PULL_SPEED = 0.25  # m/s, backing away from a wall with the ball on the dribbler
ROUND_BALL = TOUCH + 0.12  # m, ball centre to the point a kicker rounds the ball to


def _take_ball(view: RobotView, order: Order, aim: np.ndarray) -> None:
    """Drive onto the ball along ``aim`` (from the side ``-aim``), dribbler on: first to a
    point behind it, then through it."""
    _take_ball_xy(view, order, *xy(aim))


def _take_ball_xy(view: RobotView, order: Order, ax: float, ay: float) -> None:
    """:func:`_take_ball` in floats."""
    order.dribble = 1.0
    bx, by = xy(view.ball)
    px, py = xy(view.pose)
    heading = math.atan2(ay, ax)
    if (px - bx) * ax + (py - by) * ay > -TOUCH + 0.02:
        gap = TOUCH + 0.1
    else:
        gap = TOUCH - 0.01
    order.go_to(_inside_xy(view, bx - ax * gap, by - ay * gap), heading)


def _others_xy(view: RobotView) -> list[tuple[float, float]]:
    """Every other robot own tracker has placed (finite rows), opponents first then
    teammates, as floats."""
    mates = np.asarray(view.teammates, dtype=float).reshape(-1, 2).tolist()
    opponents = np.asarray(view.opponents, dtype=float).reshape(-1, 2).tolist()
    me = view.index
    return [(x, y) for x, y in opponents + [m for j, m in enumerate(mates) if j != me]
            if math.isfinite(x) and math.isfinite(y)]


def _nearest(points: list[tuple[float, float]], x: float, y: float) -> float:
    """``min(hypot(px - x, py - y))`` over ``points`` (inf for none), the same double: the
    squared distances pick the few that can be nearest (within rounding of the least), and
    :func:`hypot` is taken of those only."""
    squares = [((px - x) * (px - x) + (py - y) * (py - y), px, py) for px, py in points]
    if not squares:
        return math.inf
    bound = min(squares)[0] * (1.0 + 1e-12)
    return min(hypot(px - x, py - y) for d, px, py in squares if d <= bound)


def _clear_side(view: RobotView, ox: float, oy: float) -> tuple[float, float]:
    """The direction nearest ``(ox, oy)`` (from the ball into the field) from which the ball can
    be taken: the robot's point there on the field, and both it and the point where the
    robot takes the ball (:func:`_take_ball`) clear of every other robot (a defender, or a
    teammate screening it, beside a ball in a corner leaves another side open)."""
    others = _others_xy(view)
    bx, by = xy(view.ball)
    best, best_room = (ox, oy), -math.inf
    for turn in (0.0, 0.5, -0.5, 1.0, -1.0, 1.4, -1.4):
        c, s = math.cos(turn), math.sin(turn)
        sx, sy = c * ox - s * oy, s * ox + c * oy
        x, y = bx + sx * (TOUCH + 0.1), by + sy * (TOUCH + 0.1)
        ix, iy = _inside_xy(view, x, y)
        if hypot(ix - x, iy - y) >= 0.01:
            continue  # off the field
        tx, ty = bx + sx * (TOUCH - 0.01), by + sy * (TOUCH - 0.01)  # where it takes the ball
        room = min(_nearest(others, x, y), _nearest(others, tx, ty))
        if room > 2 * ROBOT_RADIUS + 0.03:
            return sx, sy
        if room > best_room:
            best, best_room = (sx, sy), room
    return best  # none clear: the most open


def _pull_off_wall(view: RobotView, order: Order, aim: np.ndarray) -> bool:
    """A ball too near a wall (or a corner) to get behind on the line ``aim``: the 2002 field's
    sloped walls (§7.1.1) rolled such a ball back out; ours are upright, so the robot takes
    it from the field side and backs away with it on the dribbler. True while it does."""
    return _pull_off_wall_xy(view, order, *xy(aim))


def _pull_off_wall_xy(view: RobotView, order: Order, ax: float, ay: float) -> bool:
    """:func:`_pull_off_wall` in floats."""
    bx, by = xy(view.ball)
    x, y = bx - ax * ROUND_BALL, by - ay * ROUND_BALL
    ix, iy = _inside_xy(view, x, y)
    if hypot(ix - x, iy - y) < 0.02:
        return False
    ix, iy = _inside_xy(view, bx, by, 0.45)
    ox, oy = _clear_side(view, *unit(ix - bx, iy - by))
    if not view.ball_at_front(0.05):
        _take_ball_xy(view, order, -ox, -oy)
        return True
    order.hold_velocity(ox * WALL_PULL_SPEED, oy * WALL_PULL_SPEED,
                        3.0 * _wrap(math.atan2(-oy, -ox) - float(view.pose[2])))
    order.dribble = 1.0
    return True


def kick_towards(view: RobotView, order: Order, target: np.ndarray, speed: float) -> None:
    """Get behind the ball on the line to ``target``, then drive through it with the kicker
    armed: it fires when the ball is at the front (the heading then points at the target).
    A ball the robot cannot get behind for the wall is first pulled off it."""
    kick_towards_xy(view, order, *xy(target), speed)


def kick_towards_xy(view: RobotView, order: Order, tx: float, ty: float, speed: float) -> None:
    """:func:`kick_towards`, the target as floats (and computing in floats)."""
    bx, by = xy(view.ball)
    ax, ay = unit(tx - bx, ty - by)
    if _pull_off_wall_xy(view, order, ax, ay):
        return
    heading = math.atan2(ay, ax)
    px, py, theta = view.pose.tolist() if isinstance(view.pose, np.ndarray) else \
        (float(v) for v in view.pose)
    rx, ry = px - bx, py - by
    along = rx * ax + ry * ay  # < 0: behind the ball
    lateral = abs(rx * -ay + ry * ax)
    aligned = abs(_wrap(theta - heading)) < KICK_ALIGNMENT
    if along > -TOUCH + 0.02 or lateral > 0.06:
        # on the wrong side or off the line: round the ball to a point further behind it
        order.go_to(_inside_xy(view, bx - ax * ROUND_BALL, by - ay * ROUND_BALL), heading)
        return
    if aligned and lateral < 0.03:
        order.go_to(_inside_xy(view, bx + ax * 0.1, by + ay * 0.1, ROBOT_RADIUS + 0.011),
                    heading)
        order.kick_speed = speed
        order.dribble = 0.5
    else:
        gap = TOUCH + 0.01
        order.go_to(_inside_xy(view, bx - ax * gap, by - ay * gap), heading)


def pass_speed(distance: float, arrive: float = 1.0, limit: float = 5.0) -> float:
    """A kick speed that reaches ``distance`` (m) at about ``arrive`` m/s: the sliding
    phase keeps 5/7 of the speed, then it rolls at about 0.36 m/s^2."""
    rolling = math.sqrt(arrive ** 2 + 2 * 0.36 * distance)
    return min(limit, rolling * 7 / 5)


class Tactic:
    """One behaviour; ``call`` the parsed tactic with its arguments."""

    name = "none"

    def __init__(self, call: TacticCall | None = None) -> None:
        self.call = call
        self._kicks: int | None = None

    def arg(self, name: str) -> object:
        return None if self.call is None else self.call.arg(name)

    def text(self) -> str:
        return self.name if self.call is None else self.call.text()

    def step(self, view: RobotView, order: Order) -> Status:
        """Write ``order`` for this decision; report where the sub-goal stands."""
        order.stop()
        return Status.RUNNING

    def kicked(self, view: RobotView) -> bool:
        """Whether the kicker fired since this tactic first ran."""
        if self._kicks is None:
            self._kicks = view.kicks
        return view.kicks > self._kicks


class NoneTactic(Tactic):
    name = "none"


class Stop(Tactic):
    name = "stop"


class Position(Tactic):
    name = "position"

    def step(self, view: RobotView, order: Order) -> Status:
        point = _inside(view, _resolve(view, self.arg("coordinate")))
        theta = float(self.arg("theta"))
        order.go_to(point, theta)
        near = np.hypot(*(view.position - point)) < AT_POSITION
        return Status.SUCCEEDED if near and abs(_wrap(view.pose[2] - theta)) < 0.1 \
            else Status.RUNNING


class Velocity(Tactic):
    name = "velocity"

    def step(self, view: RobotView, order: Order) -> Status:
        order.hold_velocity(float(self.arg("vx")), float(self.arg("vy")),
                            float(self.arg("vtheta")))
        return Status.RUNNING


def best_shot(view: RobotView) -> np.ndarray:
    """The point of their goal mouth farthest (in angle, from the ball) from every opponent
    ahead of the ball: the Aim of ``shoot Aim`` (compiled: :mod:`keepout.soccer.shot`)."""
    ball, hl = view.ball, view.field.half_length
    opponents, seen = _opponent_arrays(view)
    y = best_shot_y(float(ball[0]), float(ball[1]), hl, _half_mouth(view), opponents, seen,
                    ROBOT_RADIUS + BALL_RADIUS)
    return np.array([hl, y])


def _half_mouth(view: RobotView) -> float:
    """Half the span (m) of their goal mouth that :func:`best_shot` aims into."""
    return view.field.goal_width / 2 - BALL_RADIUS - 0.03


def shot_room(view: RobotView, ball: np.ndarray | None = None) -> float:
    """The clearance (rad) of the best shot from ``ball`` (default: the ball as seen) at
    their goal mouth, past every opponent seen (:func:`best_shot`'s measure): > 0 when
    some aim point has a clear line, an open shot."""
    ball = view.ball if ball is None else ball
    opponents, seen = _opponent_arrays(view)
    out = np.empty(AIM_POINTS)
    shot_clearances(float(ball[0]), float(ball[1]), view.field.half_length, _half_mouth(view),
                    opponents, seen, ROBOT_RADIUS + BALL_RADIUS, out)
    return float(out.max())


def _opponent_arrays(view: RobotView) -> tuple[np.ndarray, np.ndarray]:
    """The view's opponents as an (m, 2) float array and their seen flags, for the kernels."""
    opponents, seen = view.opponents, view.opponent_seen
    if not (isinstance(opponents, np.ndarray) and opponents.ndim == 2):
        opponents = np.reshape(np.asarray(opponents, dtype=np.float64), (-1, 2))
    return opponents, np.asarray(seen, dtype=np.bool_)


#: ``shoot Aim`` with no open shot dribbles the ball to the point of this circle (m, about
#: the ball) with the most open shot (CMDragons'02's shoot: "dribbles to open shot when
#: nothing's open", a 400 mm circle about the ball)
DRIBBLE_CIRCLE = 0.4
#: a new dribble point replaces the one the shooter is taking the ball to only when its
#: shot is this much (rad) more open (it would otherwise follow the tracker's noise)
DRIBBLE_PREFERENCE = math.radians(1.0)


def _dribble_point(view: RobotView) -> tuple[np.ndarray, float]:
    """The point, within :data:`DRIBBLE_CIRCLE` of the ball, to dribble it to for the most
    open shot (:func:`shot_room` from there), and that room: points on the field, clear of
    every opponent seen, the ball's way there not through one (the kernel
    :func:`keepout.soccer.shot.dribble_point`)."""
    ball = view.ball
    opponents, seen = _opponent_arrays(view)
    margin = ROBOT_RADIUS + BALL_RADIUS + 0.03  # as far from a wall as the ball is carried
    x, y, room, moved = dribble_point(
        float(ball[0]), float(ball[1]), view.field.half_length - margin,
        view.field.half_width - margin, view.field.half_length, _half_mouth(view), opponents,
        seen, ROBOT_RADIUS + BALL_RADIUS, DRIBBLE_CIRCLE, (2 * ROBOT_RADIUS + 0.03) ** 2)
    return (np.array([x, y]) if moved else ball), room


class Shoot(Tactic):
    """Table 7.6's ``shoot``: ``Aim`` kicks at the most open spot of their goal
    (:func:`best_shot`) when a shot is open, and with none open dribbles the ball to where
    one is (:func:`_dribble_point`; CMDragons'02's shoot Aim did so too), kicking once
    it opens; ``NoAim`` kicks at the goal's centre at once, open or not; ``Deflect`` kicks
    at a teammate."""

    name = "shoot"

    def __init__(self, call: TacticCall | None = None) -> None:
        super().__init__(call)
        self._carrier: _Carrier | None = None
        self._dribble_to: np.ndarray | None = None

    def _dribble(self, view: RobotView, order: Order) -> None:
        """No open shot: take the ball and carry it to the dribble point, facing the goal
        there (the kick then needs no turn)."""
        point, room = _dribble_point(view)
        kept = self._dribble_to
        if kept is not None and float(np.hypot(*(kept - view.ball))) > 0.08 and \
                float(np.hypot(*(kept - view.ball))) < DRIBBLE_CIRCLE + 0.1 and \
                room < shot_room(view, kept) + DRIBBLE_PREFERENCE:
            point = kept
        self._dribble_to = point
        aim = _unit(point - view.ball) if float(np.hypot(*(point - view.ball))) > 0.08 \
            else _unit(view.their_goal - view.ball)
        if _pull_off_wall(view, order, aim):
            return
        self._carrier = self._carrier or _Carrier()
        if not self._carrier.holding(view, order, point):
            return
        facing = _unit(np.array([view.field.half_length, 0.0]) - point)
        _carry(view, order, point - facing * TOUCH, _angle(facing))

    def step(self, view: RobotView, order: Order) -> Status:
        if self.kicked(view):
            order.stop()
            return Status.SUCCEEDED
        mode = self.arg("mode")
        if mode == "aim":
            if shot_room(view) <= 0.0:
                self._dribble(view, order)
                return Status.RUNNING
            self._dribble_to = None
            target = best_shot(view)
        elif mode == "deflect":
            j = int(self.arg("target")) % len(view.teammates)
            target = view.teammates[j] if view.teammate_seen[j] else view.their_goal
        else:
            target = view.their_goal
        kick_towards(view, order, target, 5.0)
        return Status.RUNNING


class Pass(Tactic):
    name = "pass"

    def step(self, view: RobotView, order: Order) -> Status:
        if self.kicked(view):
            order.stop()
            return Status.SUCCEEDED
        role = int(self.arg("target"))
        if not 0 <= role < len(view.teammates) or role == view.index:
            return Status.FAILED
        if not view.teammate_seen[role]:  # not seen yet: wait for it
            order.stop()
            return Status.RUNNING
        mate = view.teammates[role]
        kick_towards(view, order, mate, pass_speed(float(np.hypot(*(mate - view.ball)))))
        return Status.RUNNING


class ReceivePass(Tactic):
    """Stand on the ball's path facing it, dribbler on; succeeds with the ball at the
    front."""

    name = "receive_pass"

    def step(self, view: RobotView, order: Order) -> Status:
        order.dribble = 1.0
        if view.ball_at_front():
            order.stop()
            return Status.SUCCEEDED
        v = view.ball_velocity
        speed = float(np.hypot(*v))
        point = view.position
        if speed > 0.2:
            direction = v / speed
            rel = view.position - view.ball
            along = float(rel @ direction)
            if along > 0:  # coming our way: meet it on its line
                point = view.ball + direction * along
        facing = _angle(view.ball - view.position)
        order.go_to(_inside(view, point), facing)
        return Status.RUNNING


class Steal(Tactic):
    """Drive at the ball (from the side of our goal) with the dribbler on."""

    name = "steal"

    def step(self, view: RobotView, order: Order) -> Status:
        order.dribble = 1.0
        if view.ball_at_front():
            order.stop()
            return Status.SUCCEEDED
        _take_ball(view, order, _unit(view.ball - view.our_goal))
        return Status.RUNNING


class Clear(Tactic):
    """Kick the ball hard away from our goal."""

    name = "clear"

    def step(self, view: RobotView, order: Order) -> Status:
        if self.kicked(view):
            order.stop()
            return Status.SUCCEEDED
        bx, by = xy(view.ball)
        ux, uy = unit(bx - (-view.field.half_length), by - 0.0)
        kick_towards_xy(view, order, bx + ux * 2.0, by + uy * 2.0, 5.0)
        return Status.RUNNING


class DribbleToShoot(Tactic):
    """Take the ball and carry it into the region, facing their goal; succeeds there."""

    name = "dribble_to_shoot"

    def step(self, view: RobotView, order: Order) -> Status:
        goal = _inside(view, _resolve(view, self.arg("region")))
        order.dribble = 1.0
        if not view.ball_at_front(0.05):
            steal = Steal()
            steal.step(view, order)
            return Status.RUNNING
        heading = _angle(view.their_goal - view.position)
        step = goal - view.position
        if float(np.hypot(*step)) < 0.1:
            order.go_to(view.position, heading)
            return Status.SUCCEEDED
        order.go_to(view.position + _unit(step) * min(0.3, float(np.hypot(*step))), heading)
        return Status.RUNNING


def _on_segment_towards(a: np.ndarray, b: np.ndarray, lo: float, hi: float) -> np.ndarray:
    """The point ``lo``..``hi`` from ``a`` towards ``b``, as far as ``b`` allows."""
    d = float(np.hypot(*(b - a)))
    return a + _unit(b - a) * min(max(d - TOUCH - 0.05, lo), hi)


class DefendPoint(Tactic):
    """Between the point and the ball, ``min_dist``..``max_dist`` from the point."""

    name = "defend_point"

    def step(self, view: RobotView, order: Order) -> Status:
        anchor = _resolve(view, self.arg("coordinate_1"))
        point = _on_segment_towards(anchor, view.ball, float(self.arg("min_dist")),
                                    float(self.arg("max_dist")))
        order.go_to(_inside(view, point), _angle(view.ball - point))
        return Status.RUNNING


class DefendLine(Tactic):
    """On the segment, where the ball's line to our goal crosses it (else nearest the ball),
    kept ``min_dist``..``max_dist`` from the ball."""

    name = "defend_line"

    def step(self, view: RobotView, order: Order) -> Status:
        a = _resolve(view, self.arg("coordinate_1"))
        b = _resolve(view, self.arg("coordinate_2"))
        point = _segment_cross(a, b, view.ball, view.our_goal)
        gap = float(np.hypot(*(point - view.ball)))
        lo, hi = float(self.arg("min_dist")), float(self.arg("max_dist"))
        if gap < lo or gap > hi:
            point = view.ball + _unit(point - view.ball) * min(max(gap, lo), hi)
        order.go_to(_inside(view, point), _angle(view.ball - point))
        return Status.RUNNING


def _segment_cross(a: np.ndarray, b: np.ndarray, p: np.ndarray, q: np.ndarray) -> np.ndarray:
    """Where segment a-b meets line p-q, else the point of a-b nearest p."""
    d1, d2 = b - a, q - p
    den = d1[0] * d2[1] - d1[1] * d2[0]
    if abs(den) > 1e-9:
        t = ((p[0] - a[0]) * d2[1] - (p[1] - a[1]) * d2[0]) / den
        if 0.0 <= t <= 1.0:
            return a + t * d1
    t = float(np.clip((p - a) @ d1 / max(float(d1 @ d1), 1e-12), 0.0, 1.0))
    return a + t * d1


class DefendLane(Tactic):
    """On the lane between the two points, level with the ball."""

    name = "defend_lane"

    def step(self, view: RobotView, order: Order) -> Status:
        a = _resolve(view, self.arg("coordinate_1"))
        b = _resolve(view, self.arg("coordinate_2"))
        d = b - a
        t = float(np.clip((view.ball - a) @ d / max(float(d @ d), 1e-12), 0.0, 1.0))
        point = a + t * d
        order.go_to(_inside(view, point), _angle(view.ball - point))
        return Status.RUNNING


def _intercept(view: RobotView, px: float, py: float,
               slack: float = 0.1) -> tuple[float, float] | None:
    """Where to meet a ball kicked at our goal: the point of its tracked path nearest the
    robot, kept in front of our goal line; None unless it is moving fast enough towards our
    goal that its path crosses the goal line within ``slack`` of the mouth; the robot at
    (``px``, ``py``)."""
    bx, by = xy(view.ball)
    vx, vy = xy(view.ball_velocity)
    speed = hypot(vx, vy)
    line = -view.field.half_length
    if speed < KICKED_SPEED or vx >= -0.1 * speed:
        return None
    t = (line - bx) / vx  # s to the goal line
    y_line = by + vy * t
    if abs(y_line) > view.field.goal_width / 2 + slack:
        return None
    ux, uy = vx / speed, vy / speed
    along = (px - bx) * ux + (py - by) * uy
    front = line + ROBOT_RADIUS + 0.02
    reach = (front - bx) / ux  # along the path to where x = front
    along = min(max(along, 0.0), max(reach, 0.0))
    return bx + ux * along, by + uy * along


def _ball_goal_line(view: RobotView, lo: float, hi: float) -> tuple[float, float]:
    """On the ball's line to our goal's centre, ``lo``..``hi`` from the centre but never at
    or beyond the ball (a ball inside ``lo``: half-way between it and the goal)."""
    gx = -view.field.half_length
    bx, by = xy(view.ball)
    dx, dy = bx - gx, by - 0.0
    d = hypot(dx, dy)
    if d - TOUCH - 0.05 < lo:
        out = max(d / 2, ROBOT_RADIUS + 0.03)
    else:
        out = min(d - TOUCH - 0.05, hi)
    ux, uy = unit(dx, dy)
    return gx + ux * out, 0.0 + uy * out


class Block(Tactic):
    """On the ball's line to our goal's centre, ``min_dist``..``max_dist`` from the goal,
    offset to the preferred side by a robot radius; a ball kicked at our goal is met on its
    tracked path."""

    name = "block"

    def step(self, view: RobotView, order: Order) -> Status:
        bx, by = xy(view.ball)
        meet = _intercept(view, *xy(view.pose))
        if meet is not None:
            mx, my = meet
            order.go_to(_inside_xy(view, mx, my), math.atan2(by - my, bx - mx))
            return Status.RUNNING
        x, y = _ball_goal_line(view, float(self.arg("min_dist")),
                                  float(self.arg("max_dist")))
        side = int(self.arg("side_pref"))
        if side:
            nx, ny = unit(bx - (-view.field.half_length), by - 0.0)
            offset = side * ROBOT_RADIUS
            x, y = x + offset * -ny, y + offset * nx
        order.go_to(_inside_xy(view, x, y), math.atan2(by - y, bx - x))
        return Status.RUNNING


SCREEN_GAP = 2 * ROBOT_RADIUS + 0.04  # m, a screener's centre from the screened robot's


def _screen_point(view: RobotView, opponent: np.ndarray) -> np.ndarray:
    """``mark ... from_shot``, a screen (Table 7.1: mark "preventing them from ... blocking a
    shot"; §7.3.2's screen plays): beside the opponent, between it and our shot's path from
    the ball to the open spot of their goal (:func:`best_shot`), never on that path; an
    opponent too near the path for a robot to fit between is screened from the ball."""
    ball = view.ball
    path = best_shot(view) - ball
    t = float(np.clip((opponent - ball) @ path / max(float(path @ path), 1e-12), 0.0, 1.0))
    nearest = ball + t * path
    room = float(np.hypot(*(opponent - nearest))) - (ROBOT_RADIUS + BALL_RADIUS + 0.02)
    if room >= SCREEN_GAP:
        return opponent + _unit(nearest - opponent) * SCREEN_GAP
    gap = float(np.hypot(*(ball - opponent))) - TOUCH - ROBOT_RADIUS - 0.05
    return opponent + _unit(ball - opponent) * min(SCREEN_GAP, max(gap, 0.0))


class Mark(Tactic):
    """Between the opponent and what it is marked from (the ball or a goal), 0.25 m from
    the opponent; ``from_shot`` screens it from our shot (:func:`_screen_point`)."""

    name = "mark"

    def step(self, view: RobotView, order: Order) -> Status:
        k = int(self.arg("opponent"))
        if not 0 <= k < len(view.opponents):
            return Status.FAILED
        if not view.opponent_seen[k]:  # not seen yet: wait for it
            order.stop()
            return Status.RUNNING
        opponent = view.opponents[k]
        source = self.arg("from")
        if source == "from_shot":
            point = _screen_point(view, opponent)
            order.go_to(_inside(view, point), _angle(view.ball - point))
            return Status.RUNNING
        bx, by = xy(view.ball)
        hl = view.field.half_length
        tx, ty = {"from_ball": (bx, by), "from_our_goal": (-hl, 0.0),
                  "from_their_goal": (hl, 0.0)}[source]
        gap = 0.25
        ox, oy = xy(opponent)
        dx, dy = tx - ox, ty - oy
        ux, uy = unit(dx, dy)
        reach = min(gap, max(hypot(dx, dy) - TOUCH, 0.0))
        x, y = ox + ux * reach, oy + uy * reach
        order.go_to(_inside_xy(view, x, y), math.atan2(by - y, bx - x))
        return Status.RUNNING


class PositionForPass(Tactic):
    """At the region's point, facing the ball; succeeds there."""

    name = "position_for_pass"

    def step(self, view: RobotView, order: Order) -> Status:
        x, y = _inside_xy(view, *_resolve_xy(view, self.arg("region")))
        bx, by = xy(view.ball)
        order.go_to((x, y), math.atan2(by - y, bx - x))
        px, py = xy(view.pose)
        return Status.SUCCEEDED if hypot(px - x, py - y) < AT_POSITION else Status.RUNNING


class PositionForRebound(PositionForPass):
    """In front of their goal on the far side from the ball (or at the region's point)."""

    name = "position_for_rebound"

    def step(self, view: RobotView, order: Order) -> Status:
        if self.arg("region") is not None:
            return super().step(view, order)
        side = -float(np.sign(view.ball[1]) or 1.0)
        point = _inside(view, np.array([view.field.half_length - 0.5,
                                        side * view.field.goal_width / 2]))
        order.go_to(point, _angle(view.ball - point))
        return Status.RUNNING


class ActiveDef(Tactic):
    """Table 7.1: "switches between steal and clear as appropriate": close the ball down
    from our goal's side and take it (``steal``), then ``clear`` it up the field; succeeds
    once the clear is kicked. (Holding a stolen ball is no defence of §7.3.2's kind: the
    attackers get it back only if it is cleared.)"""

    name = "active_def"

    def __init__(self, call: TacticCall | None = None) -> None:
        super().__init__(call)
        self._clear: Clear | None = None

    def step(self, view: RobotView, order: Order) -> Status:
        if self._clear is None and view.ball_at_front(0.05):
            self._clear = Clear()
        if self._clear is not None:
            if self._clear.step(view, order) is Status.SUCCEEDED:
                self._clear = None
                return Status.SUCCEEDED
            if float(np.hypot(*(view.ball - view.position))) > TOUCH + 0.3:
                self._clear = None  # lost it before the kick: steal again
            return Status.RUNNING
        Steal().step(view, order)
        return Status.RUNNING


#: an opponent whose centre is this near the ball (m) is lined up to kick it (touching, and
#: the few centimetres behind it a shooter waits before driving through)
SHOOTER_REACH = TOUCH + 0.06
#: how far ahead (s) the goalie meets a kicked ball's path from (about the rest of a
#: midfield shot's flight once the goalie has seen it)
KEEPER_LEAD = 0.2


def _mouth_angle(view: RobotView) -> tuple[tuple[float, float], float]:
    """The bisector (unit, from the ball) of the angle our goal mouth makes at the ball,
    and half that angle (rad)."""
    f = view.field
    line, post = -f.half_length, f.goal_width / 2
    bx, by = xy(view.ball)
    ax, ay = unit(line - bx, post - by)
    cx, cy = unit(line - bx, -f.goal_width / 2 - by)
    half = 0.5 * math.acos(min(max(ax * cx + ay * cy, -1.0), 1.0))
    return unit(ax + cx, ay + cy), half


def guard_point(view: RobotView, step_out: float,
                mouth: tuple[tuple[float, float], float]) -> tuple[float, float]:
    """The goalie's point: on the bisector of the angle the goal mouth makes at the ball,
    stepped out from the goal line towards the ball until the robot covers the whole
    mouth, but no more than ``step_out`` (m) and never nearer the ball than a robot's
    reach (the angle narrowed as far as is safe). A goalie off that line heads for it
    first, square to it (the quickest way to cover the ball's straight line), and steps
    out along it as it arrives. ``mouth``: :func:`_mouth_angle` of the view."""
    f = view.field
    bx, by = xy(view.ball)
    line = -f.half_length
    (ux, uy), half = mouth
    front = line + ROBOT_RADIUS + 0.02
    if ux > -1e-3 or bx <= front:  # the ball level with or behind our line
        return front, min(max(by, -f.goal_width / 2), f.goal_width / 2)
    to_line = (front - bx) / ux  # ball to the front line, m
    cover = TOUCH / max(math.sin(half), 1e-6)  # at this distance from the ball it covers all
    distance = min(max(cover, to_line - step_out, TOUCH + 0.12), to_line)
    px, py = xy(view.pose)
    rx, ry = px - bx, py - by
    along = rx * ux + ry * uy
    off = abs(rx * uy - ry * ux)
    distance = min(max(distance, along - 0.1 - 2 * off), to_line)
    x, y = bx + ux * distance, by + uy * distance
    if x < front + 0.1:  # on the goal line: between the posts
        y = min(max(y, -f.goal_width / 2), f.goal_width / 2)
    return _inside_xy(view, x, y)


def shot_line(view: RobotView, slack: float = 0.1) -> np.ndarray | None:
    """The direction of the shot an opponent at the ball is lined up for, read from where
    it stands: from its centre through the ball (a kicker fires along its heading, and a
    shooter lines up behind the ball on its aim; the tracker's positions give this within a
    few degrees of the kick, the view has no opponent headings). None unless the opponent
    nearest the ball is at it (:data:`SHOOTER_REACH`) and that line crosses our goal line
    within ``slack`` (m) of the mouth."""
    u = _shot_line_xy(view, slack)
    return None if u is None else np.array(u)


def _seen_opponents_xy(view: RobotView) -> list[tuple[float, float]]:
    """:attr:`RobotView.seen_opponents` as floats."""
    opponents = np.asarray(view.opponents, dtype=float).reshape(-1, 2).tolist()
    return [(x, y) for (x, y), seen in zip(opponents, np.asarray(view.opponent_seen).tolist(),
                                           strict=True) if seen]


def _shot_line_xy(view: RobotView, slack: float = 0.1) -> tuple[float, float] | None:
    """:func:`shot_line` in floats."""
    bx, by = xy(view.ball)
    nearest, gap = None, math.inf
    for ox, oy in _seen_opponents_xy(view):
        d = hypot(bx - ox, by - oy)
        if nearest is None or d < gap:
            nearest, gap = (bx - ox, by - oy), d
    if nearest is None or gap > SHOOTER_REACH:
        return None
    ux, uy = unit(*nearest)
    line = -view.field.half_length
    if ux > -0.1:  # not towards our goal line
        return None
    y_line = by + uy * (line - bx) / ux
    return (ux, uy) if abs(y_line) <= view.field.goal_width / 2 + slack else None


def cover_point(view: RobotView, u: tuple[float, float], guard: tuple[float, float],
                half: float) -> tuple[float, float]:
    """The guard point turned about the ball towards the predicted shot (direction ``u``),
    by no more than the angle of the mouth the robot leaves open on each side from there
    (none once it covers the whole mouth, as at a penalty): the robot's cover stays inside
    the mouth, the side the shot is not lined up for opened no wider than the robot's
    width allows. ``half``: half the angle of the mouth at the ball."""
    bx, by = xy(view.ball)
    gx, gy = guard
    tx, ty = gx - bx, gy - by
    d_guard = hypot(tx, ty)
    if d_guard < 1e-6:
        return guard
    room = max(half - math.asin(min(1.0, TOUCH / d_guard)), 0.0)
    bis = math.atan2(ty, tx)
    turn = min(max(_wrap(math.atan2(u[1], u[0]) - bis), -room), room)
    x = bx + d_guard * math.cos(bis + turn)
    y = by + d_guard * math.sin(bis + turn)
    x = max(x, -view.field.half_length + ROBOT_RADIUS + 0.02)
    return _inside_xy(view, x, y)


def _keeper_intercept(view: RobotView) -> tuple[float, float] | None:
    """:func:`_intercept` from where the goalie will be :data:`KEEPER_LEAD` s on at its
    velocity: it meets the ball's path square to it without first braking what it was
    doing (a goalie stepping out keeps stepping out, its whole acceleration across the
    path)."""
    px, py = xy(view.pose)
    if _intercept(view, px, py) is None:
        return None
    vx, vy = xy(view.velocity)
    return _intercept(view, px + vx * KEEPER_LEAD, py + vy * KEEPER_LEAD)


class Goalie(Tactic):
    """Keeps goal: on the bisector of the ball's angle on the mouth, stepped out to narrow
    it (:func:`guard_point`), leaning towards the shot an opponent at the ball is lined up
    for (:func:`shot_line`, :func:`cover_point`: the 100 ms latency leaves too little of
    a midfield shot's 0.3 s flight to reach a corner after the kick); a ball kicked at
    the goal is met on its tracked path (:func:`_keeper_intercept`); a ball at rest in the
    defence area, with no opponent nearer, is cleared."""

    name = "goalie"
    #: how far (m) the goalie may step out from its goal line (keepout's choice)
    STEP_OUT = 0.45
    #: the defence area, from our goal line (m): depth and half-width
    AREA = (0.4, 0.5)

    def __init__(self, call: TacticCall | None = None) -> None:
        super().__init__(call)
        self._clear: Clear | None = None

    def _should_clear(self, view: RobotView) -> bool:
        bx, by = xy(view.ball)
        depth, half_width = self.AREA
        inside = bx < -view.field.half_length + depth and abs(by) < half_width
        if not inside or hypot(*xy(view.ball_velocity)) > 0.3:
            return False
        px, py = xy(view.pose)
        mine = hypot(px - bx, py - by)
        theirs = min((hypot(ox - bx, oy - by) for ox, oy in _seen_opponents_xy(view)),
                     default=math.inf)
        return theirs > max(mine, 0.35)

    def step(self, view: RobotView, order: Order) -> Status:
        bx, by = xy(view.ball)
        meet = _keeper_intercept(view)
        if meet is not None:
            self._clear = None
            mx, my = meet
            order.go_to(_inside_xy(view, mx, my), math.atan2(by - my, bx - mx))
            return Status.RUNNING
        if self._should_clear(view):
            self._clear = self._clear or Clear()
            if self._clear.step(view, order) is Status.SUCCEEDED:
                self._clear = None
            return Status.RUNNING
        self._clear = None
        mouth = _mouth_angle(view)
        point = guard_point(view, self.STEP_OUT, mouth)
        u = _shot_line_xy(view)
        if u is not None:  # a shot lined up: lean to it
            point = cover_point(view, u, point, mouth[1])
        x, y = point
        order.go_to(point, math.atan2(by - y, bx - x))
        return Status.RUNNING


# -- the rest of Table 7.1: dribbling, set plays, deflections, anticipation ---------------------

DRIBBLE_SPEED = 0.5  # m/s, the most a robot drives with the ball held (it keeps it, §7.1)
DRIBBLE_TURN = 2.0  # rad/s, the most it turns with the ball held


def _in_region(view: RobotView, region: Rectangle | Circle, point: np.ndarray) -> bool:
    """Whether ``point`` lies in the region (resolved against the ball now)."""
    y_sign = float(np.sign(view.ball[1]) or 1.0)
    if isinstance(region, Circle):
        centre = region.centre.resolve(view.ball, y_sign)
        return float(np.hypot(*(point - centre))) <= region.radius
    a, b = region.start.resolve(view.ball, y_sign), region.end.resolve(view.ball, y_sign)
    axis, length = _unit(b - a), float(np.hypot(*(b - a)))
    rel = point - a
    along, across = float(rel @ axis), float(rel[0] * -axis[1] + rel[1] * axis[0])
    return -1e-9 <= along <= length + 1e-9 and abs(across) <= region.width / 2


def _nearest_in_region(view: RobotView, region: Rectangle | Circle,
                       point: np.ndarray) -> np.ndarray:
    """The point of the region nearest ``point``."""
    y_sign = float(np.sign(view.ball[1]) or 1.0)
    if isinstance(region, Circle):
        centre = region.centre.resolve(view.ball, y_sign)
        gap = float(np.hypot(*(point - centre)))
        return point if gap <= region.radius else centre + _unit(point - centre) * region.radius
    a, b = region.start.resolve(view.ball, y_sign), region.end.resolve(view.ball, y_sign)
    axis, length = _unit(b - a), float(np.hypot(*(b - a)))
    normal = np.array([-axis[1], axis[0]])
    rel = point - a
    along = min(max(float(rel @ axis), 0.0), length)
    across = min(max(float(rel @ normal), -region.width / 2), region.width / 2)
    return a + axis * along + normal * across


def _carry(view: RobotView, order: Order, target: np.ndarray,
           heading: float | None) -> bool:
    """Drive the held ball to ``target`` gently (velocity mode, facing the way it goes, at
    most :data:`DRIBBLE_SPEED` and :data:`DRIBBLE_TURN`, slowing as it arrives), then turn
    to ``heading`` (None: no final turn); True once there."""
    order.dribble = 1.0
    rel = target - view.position
    distance = float(np.hypot(*rel))
    arrived = distance < 0.08
    want = (view.pose[2] if heading is None else heading) if arrived else _angle(rel)
    error = _wrap(want - float(view.pose[2]))
    omega = min(max(3.0 * error, -DRIBBLE_TURN), DRIBBLE_TURN)
    if arrived:
        order.hold_velocity(0.0, 0.0, omega)
        return abs(error) < 0.15
    speed = min(DRIBBLE_SPEED, 1.5 * distance) if abs(error) < 0.5 else 0.0
    c, s = math.cos(view.pose[2]), math.sin(view.pose[2])
    order.hold_velocity(speed * c, speed * s, omega)
    return False


def _behind(view: RobotView, direction: np.ndarray, gap: float) -> np.ndarray:
    """Where to go to stand ``gap`` (m, beyond touching) behind the ball on ``direction``
    (unit, the way the ball is to go): there, or from the ball's far side first beside and
    behind it, wide of it (a straight run to the point behind would push the ball)."""
    rel = view.position - view.ball
    if float(rel @ direction) > -TOUCH:  # on the ball's far side: round it, wide
        side = np.array([-direction[1], direction[0]])
        side = side if float(rel @ side) >= 0 else -side
        return _inside(view, view.ball + _unit(side - direction) * (TOUCH + 0.15))
    return _inside(view, view.ball - direction * (TOUCH + gap))


def _take(view: RobotView, order: Order, towards: np.ndarray) -> None:
    """Drive onto the ball with the dribbler on from its side away from ``towards`` (where
    the ball is to go: the robot then holds it facing that way), lined up behind it first."""
    order.dribble = 1.0
    ball = view.ball
    far = float(np.hypot(*(towards - ball))) > 0.1
    aim = _unit(towards - ball) if far else _unit(ball - view.position)
    rel = view.position - ball
    lateral = abs(float(rel[0] * -aim[1] + rel[1] * aim[0]))
    if float(rel @ aim) < -TOUCH + 0.02 and lateral < 0.04:
        order.go_to(_inside(view, ball - aim * (TOUCH - 0.01), ROBOT_RADIUS + 0.011), _angle(aim))
    else:
        order.go_to(_behind(view, aim, 0.1), _angle(aim))


class _Carrier(Tactic):
    """A tactic that takes the ball (:func:`_take`) and keeps it: the ball counts as held
    once at the front and while it stays within reach after (the tracker's straight-line
    prediction of a ball carried round a turn lags, so the front test alone flickers and
    would send the robot back to take a ball it has)."""

    def __init__(self, call: TacticCall | None = None) -> None:
        super().__init__(call)
        self._holding = False

    def holding(self, view: RobotView, order: Order, towards: np.ndarray) -> bool:
        """Whether the ball is held; if not, ``order`` takes it towards ``towards``."""
        near = float(np.hypot(*(view.ball - view.position))) < TOUCH + 0.05
        self._holding = view.ball_at_front(0.05) or (self._holding and near)
        if not self._holding:
            _take(view, order, towards)
        return self._holding


class DribbleToPosition(_Carrier):
    """Take the ball and carry it to the coordinate, then turn to ``theta`` with it;
    succeeds there with the ball held."""

    name = "dribble_to_position"

    def step(self, view: RobotView, order: Order) -> Status:
        target = _inside(view, _resolve(view, self.arg("coordinate")))
        if not self.holding(view, order, target):
            return Status.RUNNING
        if _carry(view, order, target, float(self.arg("theta"))):
            return Status.SUCCEEDED
        return Status.RUNNING


class DribbleToRegion(_Carrier):
    """Take the ball and carry it towards the region's centre; succeeds once the ball is in
    the region, held, and the robot has slowed to a walk (stopping at once from the carry's
    speed would lose the ball)."""

    name = "dribble_to_region"

    def step(self, view: RobotView, order: Order) -> Status:
        region = self.arg("region")
        centre = _inside(view, _resolve(view, region))
        if not self.holding(view, order, centre):
            return Status.RUNNING
        _carry(view, order, centre, None)
        slow = float(np.hypot(*view.velocity)) < 0.15
        return Status.SUCCEEDED if slow and _in_region(view, region, view.ball) \
            else Status.RUNNING


class SpinToRegion(_Carrier):
    """Take the ball, spin on the spot with it held until facing the region's centre, and
    flick it there (a kick at the speed that reaches the centre at about 0.2 m/s); succeeds
    once kicked."""

    name = "spin_to_region"

    def step(self, view: RobotView, order: Order) -> Status:
        if self.kicked(view):
            order.stop()
            return Status.SUCCEEDED
        target = _resolve(view, self.arg("region"))
        if not self.holding(view, order, view.ball + _unit(view.ball - view.position)):
            return Status.RUNNING
        order.dribble = 1.0
        error = _wrap(_angle(target - view.position) - float(view.pose[2]))
        order.hold_velocity(0.0, 0.0, min(max(3.0 * error, -DRIBBLE_TURN), DRIBBLE_TURN))
        if abs(error) < KICK_ALIGNMENT / 2 and view.ball_at_front(0.05):
            order.kick_speed = pass_speed(float(np.hypot(*(target - view.ball))), arrive=0.2)
        return Status.RUNNING


class ChargeBall(Tactic):
    """Set plays (kick-off): run at the ball from behind, towards their goal, and drive
    through it with the kicker at a moderate 3 m/s, without picking a gap; succeeds once
    kicked."""

    name = "charge_ball"

    def step(self, view: RobotView, order: Order) -> Status:
        if self.kicked(view):
            order.stop()
            return Status.SUCCEEDED
        kick_towards(view, order, view.their_goal, 3.0)
        return Status.RUNNING


class _BehindBall(Tactic):
    """Stand ``gap`` behind the ball on its line to ``aim``, facing along it, without
    touching it (a set play's kicker waiting for the referee); succeeds there."""

    gap = 0.15  # m, robot centre to ball centre beyond touching

    def aim(self, view: RobotView) -> np.ndarray:
        return view.their_goal

    def step(self, view: RobotView, order: Order) -> Status:
        direction = _unit(self.aim(view) - view.ball)
        point = _behind(view, direction, self.gap)
        heading = _angle(direction)
        order.go_to(point, heading)
        if float((view.position - view.ball) @ direction) > -TOUCH:  # still rounding it
            return Status.RUNNING
        there = float(np.hypot(*(view.position - point))) < AT_POSITION and \
            float(np.hypot(*view.velocity)) < 0.1  # settled, not passing through
        return Status.SUCCEEDED if there and abs(_wrap(view.pose[2] - heading)) < 0.1 \
            else Status.RUNNING


class PositionForKick(_BehindBall):
    """A free kick's kicker: 0.15 m behind the ball on its line to their goal's centre."""

    name = "position_for_kick"


class PositionForPenalty(_BehindBall):
    """A penalty's kicker: 0.25 m behind the ball (a run-up) on its line to the best shot
    past their goalie (:func:`best_shot`), the corner picked once, at the start: against a
    goalie in the middle the two corners are as good, and picking afresh each decision
    would follow the tracker's noise from one to the other and never settle."""

    name = "position_for_penalty"
    gap = 0.25

    def __init__(self, call: TacticCall | None = None) -> None:
        super().__init__(call)
        self._aim: np.ndarray | None = None

    def aim(self, view: RobotView) -> np.ndarray:
        if self._aim is None:
            self._aim = best_shot(view)
        return self._aim


class PositionForStart(Position):
    """A kick-off place: the coordinate and heading of ``position``, kept in our own half
    and outside the centre circle (the kick-off rule)."""

    name = "position_for_start"

    def step(self, view: RobotView, order: Order) -> Status:
        point = _resolve(view, self.arg("coordinate"))
        x = min(float(point[0]), -(ROBOT_RADIUS + 0.02))
        point = np.array([x, float(point[1])])
        clear = view.field.centre_circle_radius + ROBOT_RADIUS + 0.02
        if float(np.hypot(*point)) < clear:
            point = _unit(point if np.hypot(*point) > 1e-6 else np.array([-1.0, 0.0])) * clear
            point[0] = min(point[0], -(ROBOT_RADIUS + 0.02))
        point = _inside(view, point)
        theta = float(self.arg("theta"))
        order.go_to(point, theta)
        near = float(np.hypot(*(view.position - point))) < AT_POSITION
        return Status.SUCCEEDED if near and abs(_wrap(view.pose[2] - theta)) < 0.1 \
            else Status.RUNNING


class PositionForLooseBall(Tactic):
    """Anticipate a loose ball: the point of the region nearest the ball, facing it;
    succeeds there."""

    name = "position_for_loose_ball"

    def step(self, view: RobotView, order: Order) -> Status:
        point = _inside(view, _nearest_in_region(view, self.arg("region"), view.ball))
        order.go_to(point, _angle(view.ball - point))
        return Status.SUCCEEDED if np.hypot(*(view.position - point)) < AT_POSITION \
            else Status.RUNNING


def _deflect_heading(view: RobotView, point: np.ndarray) -> float:
    """Halfway between facing the ball and facing their goal, from ``point``."""
    a, b = _angle(view.ball - point), _angle(view.their_goal - point)
    return _wrap(a + _wrap(b - a) / 2)


class PositionForDeflection(Tactic):
    """At the region's point, turned halfway between the ball and their goal (ready to
    deflect a pass at the goal); succeeds there, so turned and settled (not passing
    through on the way, still turning)."""

    name = "position_for_deflection"

    def step(self, view: RobotView, order: Order) -> Status:
        point = _inside(view, _resolve(view, self.arg("region")))
        heading = _deflect_heading(view, point)
        order.go_to(point, heading)
        there = float(np.hypot(*(view.position - point))) < AT_POSITION and \
            float(np.hypot(*view.velocity)) < 0.1
        return Status.SUCCEEDED if there and abs(_wrap(view.pose[2] - heading)) < 0.1 \
            else Status.RUNNING


class ReceiveDeflection(Tactic):
    """Meet a pass with the kicker: facing the best shot at their goal, placed so that the
    ball's tracked path crosses its kicker, the kicker armed at full speed (a one-touch
    shot); waits facing the goal while the ball is slow. A pass that dies near it, or
    glances off its front and stops, it shoots from where it lies (once the ball is nearer
    it than any teammate: not still at the passer's feet). Succeeds once kicked."""

    name = "receive_deflection"
    #: a slow ball this near (m), and nearer than any teammate, is shot where it lies
    LOOSE = 0.5

    def _loose(self, view: RobotView) -> bool:
        mine = float(np.hypot(*(view.ball - view.position)))
        others = np.arange(len(view.teammates)) != view.index
        rel = np.asarray(view.teammates)[others & view.teammate_seen] - view.ball
        theirs = float(np.min(np.hypot(rel[:, 0], rel[:, 1]))) if len(rel) else math.inf
        return mine < min(self.LOOSE, theirs)

    def step(self, view: RobotView, order: Order) -> Status:
        if self.kicked(view):
            order.stop()
            return Status.SUCCEEDED
        v = view.ball_velocity
        speed = float(np.hypot(*v))
        if speed < KICKED_SPEED and self._loose(view):
            kick_towards(view, order, best_shot(view), 5.0)
            return Status.RUNNING
        aim = _unit(best_shot(view) - view.position)
        heading = _angle(aim)
        order.kick_speed = 5.0
        point = view.position
        if speed > KICKED_SPEED:
            u = v / speed
            kicker = view.position + aim * TOUCH
            along = float((kicker - view.ball) @ u)
            if along > 0:  # coming our way: put the kicker on its path
                point = view.ball + u * along - aim * TOUCH
        order.go_to(_inside(view, point), heading)
        return Status.RUNNING


#: The tactics implemented, by name.
TACTIC_CLASSES: dict[str, type[Tactic]] = {cls.name: cls for cls in (
    NoneTactic, Stop, Position, Velocity, Shoot, Pass, ReceivePass, Steal, Clear,
    DribbleToShoot, DefendPoint, DefendLine, DefendLane, Block, Mark, PositionForPass,
    PositionForRebound, ActiveDef, Goalie, DribbleToPosition, DribbleToRegion, SpinToRegion,
    ChargeBall, PositionForKick, PositionForPenalty, PositionForStart, PositionForLooseBall,
    PositionForDeflection, ReceiveDeflection)}
#: Table 7.1's tactics not implemented yet.
MISSING: tuple[str, ...] = tuple(sorted(set(TACTICS) - set(TACTIC_CLASSES)))


def make_tactic(spec: str | TacticCall) -> Tactic:
    """The tactic written ``spec`` (play text, millimetres, or parsed); an unknown tactic,
    one not implemented yet, or wrong parameters is a clear ValueError."""
    if isinstance(spec, str):
        text = spec.strip()
        if text == "none":
            return NoneTactic()
        call = parse_tactic(text, source=f"tactic {text!r}")
    else:
        call = spec
    cls = TACTIC_CLASSES.get(call.tactic)
    if cls is None:
        raise ValueError(f"tactic {call.tactic!r} is not implemented yet (implemented: "
                         f"{', '.join(sorted(TACTIC_CLASSES))})")
    return cls(call)


@dataclass
class Assignment:
    """A robot's tactic and its last status (what the recording shows)."""

    tactic: Tactic
    status: Status = Status.RUNNING
    order: Order = field(default_factory=Order)


__all__ = ["MISSING", "TACTIC_CLASSES", "Order", "RobotView", "Status", "Tactic",
           "best_shot", "kick_towards", "make_tactic"]
