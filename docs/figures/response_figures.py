"""The unbalance-response example of docs/flexible.md ("Unbalance response against ROSS"):
a rotor built here (the geometry of the stability example, on bearings without
cross-coupling), saved by ROSS 2.3, run through ``rebdyn response`` from a case file, and
compared with ROSS's ``run_unbalance_response``: a table of the largest differences and a
Bode figure (rebdyn lines, ROSS markers).

Run from the repository root:  python docs/figures/response_figures.py
"""

from __future__ import annotations

import contextlib
import io
import json
import math
import tempfile
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
COEF = {"kxx": 5e6, "kyy": 8e6, "cxx": 300.0, "cyy": 400.0}  # N/m, N s/m
NODES = (0, 9)
UNB = ((2, 2e-4, 0.0), (11, 1e-4, 120.0))  # node, kg m, deg
STATIONS = (("disk0", 2), ("disk1", 11), ("B0", 0), ("B9", 9))
SPEEDS = "300:15000:200"  # rpm

CASE = """[rotor]
ross = "rotor.toml"

[reduction]
cutoff = "200000 rad/s"
""" + "".join(f"""
[[supports]]
name = "B{n}"
node = {n}
linear = {{kxx = "{COEF['kxx']} N/m", kyy = "{COEF['kyy']} N/m", cxx = "{COEF['cxx']} N*s/m", \
cyy = "{COEF['cyy']} N*s/m"}}
""" for n in NODES) + "".join(f"""
[[unbalance]]
node = {n}
amount = "{u} kg*m"
angle = "{a} deg"
""" for n, u, a in UNB)


def ross_rotor(rs):
    """Twelve 60 mm elements of a 40 mm steel shaft, a 200 mm disk at node 2 and an
    overhung 300 mm disk at node 11, bearings at nodes 0 and 9."""
    steel = rs.materials.steel
    sh = [rs.ShaftElement(0.06, 0.0, 0.04, material=steel, shear_effects=True,
                          rotary_inertia=True, gyroscopic=True) for _ in range(12)]
    dk = [rs.DiskElement.from_geometry(n=2, material=steel, width=0.04, i_d=0.04, o_d=0.2),
          rs.DiskElement.from_geometry(n=11, material=steel, width=0.06, i_d=0.04, o_d=0.3)]
    return rs.Rotor(sh, dk, [rs.BearingElement(n=n, **COEF) for n in NODES])


def main() -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from rebdyn.cli import main as cli
    from rebdyn.flexible._ross import import_ross

    rs = import_ross()
    rotor = ross_rotor(rs)
    with tempfile.TemporaryDirectory() as tmp:
        rotor.save(Path(tmp) / "rotor.toml")
        (Path(tmp) / "case.toml").write_text(CASE)
        out = io.StringIO()
        with contextlib.redirect_stdout(out):
            assert cli(["response", str(Path(tmp) / "case.toml"), "--speeds", SPEEDS,
                        "--json"]) == 0
    d = json.loads(out.getvalue())
    lo, hi, count = (float(v) for v in SPEEDS.split(":"))
    n = np.linspace(lo, hi, int(count))
    w = n * math.pi / 30
    ross = rotor.run_unbalance_response([u[0] for u in UNB], [u[1] for u in UNB],
                                        [math.radians(u[2]) for u in UNB], w).forced_resp
    print("| station | axis | largest amplitude (µm) | largest difference / largest "
          "| largest phase difference (deg) |\n|---|---|---|---|---|")
    fig, (a1, a2) = plt.subplots(2, 1, sharex=True, figsize=(8.0, 6.0),
                                 gridspec_kw={"height_ratios": [2, 1]})
    for name, node in STATIONS:
        for k, axis in enumerate("xy"):
            ref = ross[6 * node + k]
            amp = np.array(d["stations"][name][axis]["amplitude"])
            ph = np.array(d["stations"][name][axis]["phase"])
            big = np.abs(ref).max()
            keep = np.abs(ref) > 1e-2 * big
            dph = (ph[keep] - np.degrees(np.angle(ref[keep])) + 180.0) % 360.0 - 180.0
            print(f"| {name} | {axis} | {big * 1e6:.2f} | "
                  f"{np.max(np.abs(amp - np.abs(ref))) / big:.1e} | {np.max(np.abs(dph)):.1e} |")
            if axis == "y" and name.startswith("disk"):
                (line,) = a1.semilogy(n, amp * 1e6, label=f"{name} y, rebdyn")
                a1.semilogy(n[::5], np.abs(ref[::5]) * 1e6, "o", mfc="none",
                            color=line.get_color(), label=f"{name} y, ROSS")
                a2.plot(n, ph, color=line.get_color())
                a2.plot(n[::5], np.degrees(np.angle(ref[::5])), "o", mfc="none",
                        color=line.get_color())
    a1.set_ylabel("amplitude of y (µm)")
    a2.set_ylabel("phase of y (deg)")
    a2.set_yticks([-180, -90, 0, 90, 180])
    a2.set_xlabel("shaft speed (rpm)")
    for ax in (a1, a2):
        ax.grid(True, which="both", alpha=0.3)
    a1.set_title("unbalance response: rebdyn response (lines) and ROSS 2.3 (markers)")
    a1.legend(loc="lower right", fontsize=8)
    fig.tight_layout()
    fig.savefig(HERE / "flexible-response-ross.png", dpi=110)


if __name__ == "__main__":
    main()
