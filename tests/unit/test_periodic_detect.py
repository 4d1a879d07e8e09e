"""Bifurcation detection along a branch (rebdyn.periodic.arclength.detect, docs/periodic.md):
one fold reported once when the test function oscillates about zero across it."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from rebdyn.periodic.arclength import MERGE_POINTS, Branch, Point, detect
from rebdyn.periodic.floquet import FOLD, NS, floquet, is_stable
from tests.hypothesis_profiles import examples


def _point(lam, M):
    M = np.asarray(M, dtype=float)
    mu = floquet(M)
    return Point(float(lam), np.array([lam, 0.0]), 1.0, mu, M, is_stable(mu))


def _real(m1, m2=0.6):
    return np.diag([m1, m2])


def _rot(r, angle):
    c, s = np.cos(angle), np.sin(angle)
    return r * np.array([[c, -s], [s, c]])


def _run(points, span):
    br = Branch()
    for i, p in enumerate(points):
        br.points.append(p)
        if i:
            detect(br, i, span)
    return br


# the leading multiplier and the speed (rpm) of points 101-108 of the balanced-rotor
# branch from 5000 rpm (range 25000 rpm): the branch creeps over the fold at 6650 rpm and
# the multiplier crosses +1 three times (1.003 -> 0.974 -> 1.028)
FOLD_6650 = [(6650.672, 0.96535), (6649.888, 0.95635), (6650.092, 1.00313),
             (6650.243, 0.97388), (6650.211, 1.02850), (6649.876, 1.04329),
             (6648.865, 1.08696), (6646.931, 1.11537)]


def test_a_fold_crossed_three_times_is_one_fold():
    br = _run([_point(lam, _real(m)) for lam, m in FOLD_6650], span=25000.0)
    kinds = [b.kind for b in br.bifurcations]
    assert kinds == [FOLD]
    assert abs(br.bifurcations[0].lam - 6650.2) < 0.5
    assert br.bifurcations[0].counts == (0, 1)


# the same fold followed with smaller steps: the branch zigzags by < 1 rpm over 22 points
# (88-110) and the multiplier crosses +1 five times
FOLD_6650_FINE = [(6650.688, 0.96654), (6650.731, 1.00558), (6649.718, 1.01242),
                  (6649.833, 0.95714), (6650.134, 0.99765), (6650.131, 1.00474),
                  (6650.092, 1.00313), (6650.086, 0.99769), (6650.259, 0.97874),
                  (6650.280, 1.00231), (6650.152, 1.03342), (6645.859, 1.14347)]


def test_a_fold_crossed_five_times_is_one_fold():
    br = _run([_point(lam, _real(m)) for lam, m in FOLD_6650_FINE], span=25000.0)
    assert [b.kind for b in br.bifurcations] == [FOLD]
    assert abs(br.bifurcations[0].lam - 6650.3) < 0.5


def test_separate_crossings_are_kept():
    # a Neimark-Sacker pair leaving and re-entering the circle over two steps of 200 rpm
    # is a real unstable stretch (points 302-304 of the same branch): two bifurcations
    pts = [_point(9080.5, _rot(0.97, 1.0)), _point(9497.4, _rot(1.05, 1.0)),
           _point(9710.1, _rot(0.98, 1.0))]
    br = _run(pts, span=25000.0)
    assert [b.kind for b in br.bifurcations] == [NS, NS]
    # two folds 26 rpm apart (6650 and 6624 rpm on the balanced rotor, range 25000 rpm):
    # both reported
    pts = [_point(lam, _real(m)) for lam, m in [(6649.0, 0.96), (6650.3, 1.05), (6640.0, 1.1),
                                                (6624.5, 1.02), (6623.4, 0.93)]]
    assert [b.kind for b in _run(pts, span=25000.0).bifurcations] == [FOLD, FOLD]


@settings(max_examples=examples(60), deadline=None)
@given(signs=st.lists(st.booleans(), min_size=2, max_size=30),
       size=st.floats(1e-4, 0.05))
def test_jitter_about_plus_one_reports_the_net_change(signs, size):
    """Multipliers jittering about +1 from one point to the next within a tiny stretch of
    the parameter (below MERGE_SPAN of the range): the folds reported are the net change
    of stability, 0 or 1, whatever the sequence."""
    pts = [_point(100.0 + 1e-6 * k, _real(1.0 + size if s else 1.0 - size))
           for k, s in enumerate(signs)]
    br = _run(pts, span=1.0)
    assert all(b.kind == FOLD for b in br.bifurcations)
    net = int(signs[-1]) - int(signs[0])
    crossings = [k for k in range(1, len(signs)) if signs[k] != signs[k - 1]]
    if np.all(np.diff(crossings) < MERGE_POINTS):  # each crossing near the one before
        assert len(br.bifurcations) == abs(net)
    assert len(br.bifurcations) % 2 == abs(net) % 2
