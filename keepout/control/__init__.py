"""Control stack of one robot: tracker -> ERRT navigator -> trapezoidal motion control.

See docs/design.md, Control. :class:`~keepout.control.agent.RobotController` runs the column
for one robot once a camera frame.
"""
