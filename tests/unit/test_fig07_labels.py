"""Fig. 7's names of the crossings at the top of a panel do not overlap (issue 28)."""

from __future__ import annotations

import itertools

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from rebdyn.reproduce.fig07 import _mark_crossings, label_crossings, stagger  # noqa: E402


def test_stagger_puts_close_names_on_other_rows():
    assert stagger([0.0, 1.0, 2.0], 0.5) == [0, 0, 0]
    assert stagger([0.0, 0.1, 0.2, 0.3], 0.5) == [0, 1, 2, 3]
    assert stagger([0.0, 0.1, 0.6], 0.5) == [0, 1, 0]


def test_the_names_of_close_crossings_do_not_overlap(tmp_path):
    """Crossings of three loads as close as in the reproduced figure (around 1250 and
    2450 Hz): every name is drawn, and no two of them overlap."""
    fig, ax = plt.subplots(figsize=(5.5, 4.4))
    ax.plot([500, 3600], [0, 25])
    groups = {"C0": [(1210, "2fb"), (1250, "fb/2"), (2440, "fb"), (2860, "fs")],
              "C1": [(1230, "2fb"), (1280, "fb/2"), (2450, "fb"), (2180, "fb/2")],
              "C2": [(1240, "2fb"), (1300, "fb/2"), (2460, "fb"), (600, "2fb")]}
    for color, marks in groups.items():
        _mark_crossings(ax, [{"fb": f, "line": n} for f, n in marks], color)
    label_crossings(ax)
    fig.savefig(tmp_path / "labels.png", dpi=150)
    fig.canvas.draw()
    texts = [t for t in ax.texts if t.get_text()]
    assert len(texts) == sum(len(m) for m in groups.values())
    boxes = [t.get_window_extent() for t in texts]
    for a, b in itertools.combinations(boxes, 2):
        assert not a.overlaps(b)
    assert all(np.isfinite([b.x0, b.y0]).all() for b in boxes)
    plt.close(fig)
