"""Mohr-Coulomb utilisation of the full 3D stress state (sigma_R, sigma_theta, sigma_phi):
the ``mc_utilisation`` field column, its ``meta`` summary and the warning of ``psarc run``
(psarc.admissibility.mc_utilisation, docs/hoop-admissibility.md)."""
import contextlib
import io

import numpy as np
import pytest

import psarc
from psarc import admissibility as az
from psarc.cli import main
from psarc.material import material_ratio_mohr_coulomb

# silo3d with a 10 kPa surcharge: no hoop tension at the top, the equilibrium hoop stress
# stays between the in-plane stresses everywhere (an admissible field).
ADMISSIBLE = dict(case="silo3d", state="passive", surcharge_Pa=10000.0, n_cells=16)


def hand_utilisation(sR, sT, sP, phi_deg):
    """Largest Mohr circle over the Mohr-Coulomb circle of the same centre, one point."""
    s1, s3 = max(sR, sT, sP, 0.0), max(min(sR, sT, sP), 0.0)  # tension counted as zero
    return (s1 - s3) / ((s1 + s3) * np.sin(np.radians(phi_deg)))


def test_utilisation_is_one_on_yield_and_grows_outside():
    J = material_ratio_mohr_coulomb(30.0)  # 3
    assert az.mc_utilisation(3.0, 1.0, 2.0, J) == pytest.approx(1.0, rel=1e-15)
    assert az.mc_utilisation(3.0, 1.0, 6.0, J) == pytest.approx(hand_utilisation(3, 1, 6, 30))
    assert az.mc_utilisation(2.0, 2.0, 2.0, J) == 0.0
    assert az.mc_utilisation(1.0, 1.5, 1.2, J) < 1.0
    # effective tension is counted as zero (the apex): the largest value, finite
    assert az.mc_utilisation(1.0, 1.0 / 3.0, -2.0, J) == pytest.approx(2.0, rel=1e-15)
    assert az.mc_utilisation(-1.0, -1.0 / 3.0, -2.0, J) == pytest.approx(2.0, rel=1e-15)
    assert az.mc_utilisation(0.0, 0.0, 0.0, J) == 0.0
    assert az.mc_utilisation(1.0, 1.0, 1.0 + 1e-13, 1.0) == 1.0  # J = 1: isotropic is yield
    assert az.mc_utilisation(3.0, 3.0, 1.0, 1.0) == pytest.approx(1.5)  # J = 1: 1 + sin(phi_m)
    with pytest.raises(ValueError, match="J must be finite and at least 1"):
        az.mc_utilisation(1.0, 1.0, 1.0, 0.5)


def test_the_stress_ratio_utilisation_meets_the_mohr_coulomb_utilisation_at_yield():
    """docs/nomenclature.md: loads.stress_ratio_utilisation (I-8, the rat-hole face column
    ``stability_index``) and admissibility.mc_utilisation are both 1 on yield
    (``sigma_1' = J sigma_3'``) and both above 1 beyond it; the old name warns and agrees."""
    from psarc.loads import stability_index, stress_ratio_utilisation

    J, T = material_ratio_mohr_coulomb(30.0), 500.0   # J = 3
    on, beyond = (3.0 - T, 1.0 - T, 2.0 - T), (6.0 - T, 1.0 - T, 2.0 - T)  # real stresses
    assert stress_ratio_utilisation(*on, J, T) == pytest.approx(1.0, rel=1e-15)
    assert az.mc_utilisation(*(s + T for s in on), J) == pytest.approx(1.0, rel=1e-15)
    assert stress_ratio_utilisation(*beyond, J, T) == pytest.approx(2.0, rel=1e-15)
    assert az.mc_utilisation(*(s + T for s in beyond), J) > 1.0
    with pytest.warns(DeprecationWarning, match="use psarc.loads.stress_ratio_utilisation"):
        assert stability_index(*beyond, J, T) == stress_ratio_utilisation(*beyond, J, T)


@pytest.mark.parametrize("case,method", [("silo_cone3d", "explicit"), ("cone3d", "accurate"),
                                         ("insert3d", "explicit")])
def test_every_3d_field_carries_the_column_against_a_hand_computation(case, method):
    kw = dict(n_cells=12, cohesion_Pa=500.0, phi_deg=35.0, phi_w_deg=20.0)
    res = psarc.solve(case, method=method, **kw)
    f = res.field
    assert "mc_utilisation" in f
    T = 500.0 / np.tan(np.radians(35.0))
    rows = np.linspace(0, len(f) - 1, 25).astype(int)
    for i in rows:
        sR, sT, sP = (f[c].iloc[i] + T for c in ("sigma_R_Pa", "sigma_theta_Pa", "sigma_phi_Pa"))
        if np.isnan(sP):
            continue
        expected = hand_utilisation(sR, sT, sP, 35.0)
        assert f["mc_utilisation"].iloc[i] == pytest.approx(expected, rel=1e-12)
    u = f["mc_utilisation"].to_numpy()
    assert np.nanmin(u) >= 1.0 - 1e-9  # the in-plane pair is at yield: never below 1
    assert res.meta["mc_utilisation_max"] == np.nanmax(u)


def test_2d_fields_have_no_column():
    res = psarc.solve("silo2d", n_cells=8)
    assert "mc_utilisation" not in res.field and "mc_utilisation_max" not in res.meta


def test_meta_says_where_silo_cone3d_exceeds_one():
    res = psarc.solve("silo_cone3d", state="active", n_cells=16)
    m, f = res.meta, res.field
    u = f["mc_utilisation"].to_numpy()
    above = u > 1.0 + az.MC_TOLERANCE
    assert m["mc_utilisation_share_above_1"] == pytest.approx(above.mean())
    assert m["mc_utilisation_share_above_1"] > 0.5  # active: most of the hopper (hoop > sigma_1)
    assert m["mc_utilisation_max"] > 1.5
    i = int(np.argmax(u))
    assert (m["mc_utilisation_max_z_m"], m["mc_utilisation_max_x_m"]) == (f["z_m"][i],
                                                                          f["x_m"][i])
    assert m["mc_utilisation_above_1_min_x_m"] == f["x_m"][above].min()
    assert "exceeds the Mohr-Coulomb strength" in m["mc_utilisation_warning"]


def test_admissible_field_has_no_warning():
    res = psarc.solve(**ADMISSIBLE)
    assert res.meta["mc_utilisation_share_above_1"] == 0.0
    assert res.meta["mc_utilisation_max"] == pytest.approx(1.0, abs=1e-12)
    assert res.meta["mc_utilisation_warning"] == ""


def cli(*args):
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        rc = main([str(a) for a in args])
    return rc, out.getvalue(), err.getvalue()


def test_run_warns_on_stderr_for_silo_cone3d_and_still_succeeds():
    rc, out, err = cli("run", "silo_cone3d", "--defaults", "--n-cells", "8")
    assert rc == 0
    lines = [ln for ln in err.splitlines() if "warning" in ln]
    assert len(lines) == 1 and "utilisation > 1" in lines[0], err
    assert out.startswith("#") or "sigma_w" in out  # the wall table still goes to stdout


def test_run_is_silent_for_an_admissible_case():
    rc, _, err = cli("run", "silo3d", "--defaults", "--n-cells", "16", "--surcharge-Pa", "10000")
    assert rc == 0
    assert "warning" not in err, err
