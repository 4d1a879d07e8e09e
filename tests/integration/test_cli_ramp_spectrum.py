"""``rebdyn plot --kind spectrum`` of a speed ramp: labels only at one speed (#19)."""

import re

import pytest

from .cli_helpers import rebdyn

RAMP = ("--set", "speed.end=20000 rpm", "--set", "speed.ramp_time=0.02 s",
        "--transient", "0 s", "--steps-per-rev", "128")


def _svg_texts(path) -> list[str]:
    return [t.strip() for t in re.findall(r"<text[^>]*>([^<]*)</text>", path.read_text())]


@pytest.fixture()
def svg_text(tmp_path, monkeypatch):
    """matplotlib writes SVG text as text (not paths), so the figure can be read back."""
    (tmp_path / "matplotlibrc").write_text("svg.fonttype: none\n")
    monkeypatch.setenv("MATPLOTLIBRC", str(tmp_path / "matplotlibrc"))
    return tmp_path


@pytest.mark.parametrize("duration,labelled", [("0.05 s", True), ("0.025 s", False)])
def test_ramp_spectrum_labels_only_a_constant_speed_window(svg_text, duration, labelled):
    run, fig = svg_text / "ramp.nc", svg_text / "spectrum.svg"
    res = rebdyn("run", "wang-zhu-2019", *RAMP, "--duration", duration, "--out", str(run),
                 "--quiet")
    assert res.returncode == 0, res.stderr
    res = rebdyn("plot", str(run), "--kind", "spectrum", "--out", str(fig))
    assert res.returncode == 0, res.stderr
    texts = _svg_texts(fig)
    note = " ".join(texts)
    combos = [t for t in texts if re.fullmatch(r"\d*fb([+-]\d*fs)?|\d*fs", t)]
    if labelled:
        # 30 ms at 20000 rpm after the 20 ms ramp: 10 revolutions, transformed alone
        assert "spectrum of t = 20" in note and "after the speed ramp" in note, note
        assert "fb" in combos, texts
    else:
        # 5 ms (1.7 revolutions) at 20000 rpm: no single fs, fb: peaks carry Hz only
        assert "not labelled" in note and "11000 rpm to 20000 rpm" in note, note
        assert combos == [], texts
        assert any(t.endswith(" Hz") for t in texts)
