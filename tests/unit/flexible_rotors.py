"""The rotors the flexible-rotor tests share (docs/flexible.md, "Against ROSS on the same
rotor"); the fixtures of ``tests/unit/conftest.py`` build each once per session."""

from __future__ import annotations

#: the ROSS bearings' coefficients and the rebdyn linear supports' (N/m, N s/m)
KXX, KYY, KXY, KYX, CXX, CYY = 1.0e7, 1.5e7, 2.0e5, -2.0e5, 200.0, 300.0
UNB_NODE, UNB = 3, 1e-4


def import_ross_or_skip():
    """ROSS's module, or skip the calling test module (CI installs the flexible extra)."""
    import pytest

    from rebdyn.errors import InputError

    try:
        from rebdyn.flexible._ross import import_ross

        return import_ross()
    except InputError as exc:  # pragma: no cover
        pytest.skip(f"ROSS does not import here: {exc}", allow_module_level=True)


def ross_test_rotor(rs, bearings=True):
    """Six 0.1 m elements of a 50 mm steel shaft, a 28 cm disk at node 3, ROSS bearings with
    the coefficients above at nodes 0 and 6."""
    steel = rs.materials.steel
    sh = [rs.ShaftElement(0.1, 0.0, 0.05, material=steel, shear_effects=True,
                          rotary_inertia=True, gyroscopic=True) for _ in range(6)]
    dk = [rs.DiskElement.from_geometry(n=3, material=steel, width=0.07, i_d=0.05, o_d=0.28)]
    br = [rs.BearingElement(n=n, kxx=KXX, kyy=KYY, kxy=KXY, kyx=KYX, cxx=CXX, cyy=CYY)
          for n in (0, 6)]
    return rs.Rotor(sh, dk, br)
