"""Test-only oracles: plain, independently written versions of the compiled kernels
(filterpy's Kalman filter, ruckig's Python binding, the numpy GraWoLF step) that the tests
hold production to. Production never imports them; each works on a production object's
state, installed on that object (or a copy of it) by the tests."""
