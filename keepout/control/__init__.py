"""Control stack of one robot: tracker -> ERRT navigator -> trapezoidal motion control.

See docs/design.md, Control. :class:`Agent` runs the column for one robot once a camera frame.
"""
