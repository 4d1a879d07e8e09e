"""``rebdyn response`` on a flexible case against ROSS 2.3's ``run_unbalance_response``
(issue 31): a rotor built here only (a stepped shaft, a mid-span and an overhung disk, two
unbalances at different angles), saved by ROSS and read by the case file's ``[rotor] ross``,
on rebdyn ``linear`` supports with ROSS's bearing coefficients. docs/flexible.md
("Unbalance response against ROSS") has a second rotor."""

from __future__ import annotations

import json
import math

import numpy as np

from tests.unit.flexible_rotors import import_ross_or_skip

rs = import_ross_or_skip()

from rebdyn.cli import main  # noqa: E402

COEF = {"kxx": 3.0e7, "kyy": 4.5e7, "cxx": 800.0, "cyy": 1100.0}
NODES = (0, 6)
UNB = ((3, 1.0e-4, 0.0), (8, 5.0e-5, 90.0))  # node, kg m, deg


def rotor():
    """Eight 75 mm steel elements, 50 mm between the bearings and 40 mm outboard; a
    250 x 50 mm disk at node 3, an overhung 200 x 40 mm disk at node 8."""
    steel = rs.materials.steel
    sh = [rs.ShaftElement(0.075, 0.0, 0.05 if i < 6 else 0.04, material=steel,
                          shear_effects=True, rotary_inertia=True, gyroscopic=True)
          for i in range(8)]
    dk = [rs.DiskElement.from_geometry(n=3, material=steel, width=0.05, i_d=0.05, o_d=0.25),
          rs.DiskElement.from_geometry(n=8, material=steel, width=0.04, i_d=0.04, o_d=0.2)]
    return rs.Rotor(sh, dk, [rs.BearingElement(n=n, **COEF) for n in NODES])


CASE = """
[rotor]
ross = "rotor.toml"

[reduction]
cutoff = "200000 rad/s"

[[supports]]
name = "A"
node = 0
linear = {{kxx = "{kxx} N/m", kyy = "{kyy} N/m", cxx = "{cxx} N*s/m", cyy = "{cyy} N*s/m"}}

[[supports]]
name = "B"
node = 6
linear = {{kxx = "{kxx} N/m", kyy = "{kyy} N/m", cxx = "{cxx} N*s/m", cyy = "{cyy} N*s/m"}}

[[unbalance]]
node = 3
amount = "{u0} kg*m"
angle = "{a0} deg"

[[unbalance]]
node = 8
amount = "{u1} kg*m"
angle = "{a1} deg"
"""


def test_response_command_matches_ross_run_unbalance_response(tmp_path, capsys):
    """Over 500-15000 rpm (117 speeds, through the first criticals): the x and y amplitude
    at both disks and both supports within 1e-4 of ROSS's largest at that station (the issue
    asks 1 %; measured 1.2e-6: the reduced model's cut-off is far above the range) and the
    phase within 0.01 deg (measured 6e-5) where the amplitude is above 1 % of its largest.
    Turning the overhung unbalance to -90 deg misses by 5 % and 179 deg."""
    r = rotor()
    r.save(tmp_path / "rotor.toml")
    case = tmp_path / "case.toml"
    case.write_text(CASE.format(**COEF, u0=UNB[0][1], a0=UNB[0][2], u1=UNB[1][1],
                                a1=UNB[1][2]))
    assert main(["response", str(case), "--speeds", "500:15000:117", "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    w = np.linspace(500.0, 15000.0, 117) * math.pi / 30
    ross = r.run_unbalance_response([u[0] for u in UNB], [u[1] for u in UNB],
                                    [math.radians(u[2]) for u in UNB], w).forced_resp
    crit = np.sort(r.run_modal(0.0, num_modes=8).wn)[0]
    assert w[0] < crit < w[-1]  # the range holds a critical speed
    for name, node in (("disk0", 3), ("disk1", 8), ("A", 0), ("B", 6)):
        for k, axis in enumerate("xy"):
            ref = ross[6 * node + k]
            amp = np.array(d["stations"][name][axis]["amplitude"])
            ph = np.array(d["stations"][name][axis]["phase"])
            big = np.abs(ref).max()
            assert np.max(np.abs(amp - np.abs(ref))) < 1e-4 * big, (name, axis)
            keep = np.abs(ref) > 1e-2 * big
            dph = (ph[keep] - np.degrees(np.angle(ref[keep])) + 180.0) % 360.0 - 180.0
            assert np.max(np.abs(dph)) < 1e-2, (name, axis)
