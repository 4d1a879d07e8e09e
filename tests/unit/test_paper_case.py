"""The paper case has its inputs in one place, the built-in TOML ``wang-zhu-2019``.

``rebdyn.cases.paper_case`` reads them there; the published numbers of the
paper (Wang & Zhu 2019, section 5 and Table 1) are expected values here.
"""

import math
import tomllib

import numpy as np
import pytest

from rebdyn.cases import builtin, builtin_data, derived_toml, paper_case, read_case
from rebdyn.cases.paper import paper_inputs
from rebdyn.errors import InputError
from rebdyn.system import pack


def test_inputs_are_the_papers():
    # Wang & Zhu (2019), section 5: NU306 ECJ, 60 um diametral clearance,
    # m = 2.14 kg, Rayleigh alpha = 1e-2 1/s, beta = 1e-6 s; Fig. 10 at
    # 11000 rpm, Wy = 3 kN, eps = 5 um; a roller on the +y load line
    p = paper_inputs()
    assert (p.designation, p.clearance, p.mass) == ("NU306 ECJ", 60e-6, 2.14)
    assert (p.alpha, p.beta, p.speed_rpm, p.Wy, p.eccentricity) == (1e-2, 1e-6, 11000.0,
                                                                    3000.0, 5e-6)
    assert p.phi0 == math.pi / 2 and p.unbalance == "paper"


def _packed(system):
    sf, x0 = pack(system, 2, system.u_static, np.zeros(5))
    return [np.asarray(a, dtype=float) for a in (*sf, x0)]


@pytest.mark.parametrize("kw", [{}, {"Wy": 1000.0, "speed_rpm": 20000.0, "eccentricity": 0.0},
                                {"clearance": None, "alpha": 0.0}])
def test_same_system_as_the_case_values_typed_in(kw):
    """paper_case() is the system its inputs give when typed as numbers, bit for bit."""
    from rebdyn.bearings import build_model, catalogue
    from rebdyn.rotor import Rotor, Unbalance
    from rebdyn.system import Speed, build_system

    args = {"speed_rpm": 11000.0, "Wy": 3000.0, "eccentricity": 5e-6, "alpha": 1e-2,
            "clearance": 60e-6} | kw
    typed = build_system(
        Rotor.solid_shaft(2.14, 0.03), build_model(catalogue.get("NU306 ECJ",
                                                                 clearance=args["clearance"])),
        [0.0, args["Wy"], 0.0, 0.0, 0.0], Speed.rpm(args["speed_rpm"]), force="restoring",
        unbalance=Unbalance("paper", args["eccentricity"]), alpha=args["alpha"], beta=1e-6,
        phi0=math.pi / 2)
    ours = paper_case(**kw)
    for a, b in zip(_packed(ours), _packed(typed), strict=True):
        assert np.array_equal(a, b, equal_nan=True)
    _same_description(ours, typed)


def _same_description(a, b):
    da, db = a.describe(), b.describe()
    assert da.keys() == db.keys()
    for k in da:
        assert np.array_equal(da[k], db[k], equal_nan=isinstance(da[k], float)), k


def test_simulation_paper_case_is_this_one():
    # rebdyn.simulation re-exports it (its inputs are nowhere else), and its rotor mass
    from rebdyn import simulation

    assert simulation.paper_case is paper_case
    assert simulation.PAPER_ROTOR_MASS == paper_inputs().mass == 2.14


def test_the_case_file_gives_the_same_inputs():
    from rebdyn.cases import resolve

    plan = resolve(builtin("wang-zhu-2019"))
    s = paper_case(force="wang-zhu", reading="step")
    assert plan.system.describe().keys() == s.describe().keys()
    for k, v in s.describe().items():
        w = plan.system.describe()[k]
        if isinstance(v, str):
            assert v == w, k
        else:  # the case file's speed and angle are SI to 15 digits (units.to_si)
            np.testing.assert_allclose(w, v, rtol=1e-14, atol=0, err_msg=k)


def test_builtin_refuses_a_file_name(tmp_path):
    with pytest.raises(InputError, match="is not built in"):
        builtin(str(tmp_path / "x.toml"))


def test_derived_case_keeps_the_sections_asked_for():
    text = derived_toml("wang-zhu-2019", "d", keep=("bearing", "loads"),
                        loads={"fy": "2 kN"}, speed={"shaft": "9000 rpm"}, damping=None)
    data = tomllib.loads(text)
    assert data["case"] == {"name": "d"}
    assert data["bearing"] == builtin_data("wang-zhu-2019")["bearing"]
    assert data["loads"] == {"fy": "2 kN"} and data["speed"] == {"shaft": "9000 rpm"}
    assert "damping" not in data and "rotor" not in data


def test_derived_case_reads_back(tmp_path):
    f = tmp_path / "c.toml"
    f.write_text(derived_toml("wang-zhu-2019", "same"), encoding="utf-8")
    c, _ = read_case(str(f))
    assert c.model_dump(exclude={"case"}) == builtin("wang-zhu-2019").model_dump(exclude={"case"})
