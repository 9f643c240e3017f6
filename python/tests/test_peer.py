"""The smoothed model against an independent implementation of the same equations: the
SciPy peer (validation/peers/smoothed_scipy.py) run by `boomerang bench --scipy-peer` on
the same tables, constants and initial state."""

import re
import sys

from test_boomerang import cli


def test_the_scipy_peer_flies_the_smoothed_flight():
    for name in ["hess-6402", "classic-110"]:
        out = cli("bench", f"boomerangs/{name}.toml", "--scipy-peer", "--peer-python", sys.executable).stdout
        m = re.search(r"the flights end (\S+) m apart \(peer landed at t = (\S+) s, ours landed at t = (\S+) s\)", out)
        assert m, out
        apart_m, t_peer, t_ours = map(float, m.groups())
        # Both are Dormand-Prince at rtol 1e-7 on the same interpolant: their landings
        # differ by the integrators' error (tests/smoothed.rs: 1 cm), not by physics.
        assert apart_m < 0.01, out
        assert abs(t_peer - t_ours) < 1e-3, out
