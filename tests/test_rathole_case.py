"""Case rathole3d: free-surface condition, balance, stability (docs/theory-insert.md I-6, I-8)."""
import math

import numpy as np
import pytest

import psarc
from psarc import material as mat
from psarc.azimuthal import hoop_stress_equilibrium
from psarc.loads import jenike_rathole_diameter, unconfined_yield_strength

BASE = dict(phi_deg=40.0, phi_w_deg=20.0, alpha_deg=20.0, height_m=3.0, cohesion_Pa=2000.0,
            outlet_half_width_m=0.2, rathole_half_angle_deg=5.0, n_cells=24)


@pytest.fixture(scope="module")
def res():
    return psarc.solve("rathole3d", **BASE)


def test_free_surface_condition_holds_to_round_off(res):
    sc = res.scene
    tab = res.tables["rathole"]
    # arcs normal to the surface, no normal stress, no shear (a principal plane)
    assert np.max(np.radians(tab.angle_to_normal_deg)) <= 1e-10
    assert np.max(np.abs(tab.sigma_normal_Pa)) <= 1e-12 * sc.T
    assert np.max(np.abs(tab.tau_Pa)) == 0.0
    # real vertical traction on the free surface: effective flux B0(k) T/k minus the isotropic
    # part B0(1) T (I-6): zero up to round-off of m = 0.
    fam, t, ef = sc.family, sc.r[:-1], np.array([0.0])
    b_k = fam.flux_coefficient(t, ef, sc.k_ratio)[:, 0]
    b_1 = fam.flux_coefficient(t, ef, 1.0)[:, 0]
    assert np.all(b_k < 0.0)  # inflow face: the free surface supplies the boundary value
    np.testing.assert_allclose(b_k * sc.T / sc.k_ratio, b_1 * sc.T, rtol=1e-12)


def test_surface_stress_along_is_sigma_c_when_active():
    r = psarc.solve("rathole3d", **BASE)
    sigma_c = unconfined_yield_strength(2000.0, 40.0)
    # active: sigma_R = (J - 1) T = 2 c cos(phi)/(1 - sin(phi)) at the surface (identity)
    np.testing.assert_allclose(r.tables["rathole"].sigma_along_Pa, sigma_c, rtol=1e-12)
    assert r.meta["sigma_c_Pa"] == pytest.approx(sigma_c, rel=1e-15)
    # the meridian plane is at yield by construction: the index cannot fall below 1
    assert r.tables["rathole"].stability_index.min() >= 1.0 - 1e-12


def test_slice_balance_with_free_surface_term(res):
    s = res.slices
    resid = (
        s.force_top_N + s.weight_N - s.wall_support_N - s.free_surface_support_N - s.force_bottom_N
    )
    assert np.max(np.abs(resid)) <= 1e-10 * max(s.force_top_N.abs().max(), s.weight_N.abs().max())
    fam, t = res.scene.family, res.scene.r
    vol = np.array([fam.slice_volume(lo, hi) for lo, hi in zip(t[1:], t[:-1], strict=True)])
    # tiny corner slices lose relative accuracy to cancellation of absolute co-ordinates
    np.testing.assert_allclose(s.weight_N, 2 * math.pi * res.scene.gamma * vol, rtol=1e-10,
                               atol=1e-12 * s.weight_N.max())


def test_wall_friction(res):
    w = res.wall.iloc[1:]
    np.testing.assert_allclose(
        w.tau_w_Pa / (w.sigma_w_Pa + res.scene.T), math.tan(math.radians(20.0)), rtol=1e-10
    )


def test_top_diameter_equals_half_angle():
    alpha = math.radians(20.0)
    x_o = 0.2 / math.tan(alpha)
    a_r = math.radians(5.0)
    dia = 2 * (0.2 + (3.0 - x_o) * math.tan(a_r))
    p = {k: v for k, v in BASE.items() if k != "rathole_half_angle_deg"}
    r1 = psarc.solve("rathole3d", **p, rathole_top_diameter_m=dia)
    assert r1.meta["rathole_half_angle_deg"] == pytest.approx(5.0, rel=1e-12)


def test_hoop_stress_of_an_isotropic_field_is_the_pressure():
    # k = 1 and a uniform sigma: sigma_zz = p, sigma_zx = 0 everywhere, so the horizontal balance
    # gives sigma_phi = p exactly (up to the finite-difference round-off).
    r = psarc.solve("rathole3d", **{**BASE, "J": 1.0})
    sc = r.scene
    sigma = np.full((sc.r.size, sc.n_cells), 5000.0)
    np.testing.assert_allclose(hoop_stress_equilibrium(sc, sigma), 5000.0 - sc.T, rtol=1e-9)


def test_stability_index_and_jenike_comparison(res):
    from psarc.compare import compare_with_jenike
    from psarc.loads import stress_ratio_utilisation as stability_index
    J = mat.material_ratio_mohr_coulomb(40.0)
    T = mat.tensile_parameter(2000.0, 40.0)
    sigma_c = unconfined_yield_strength(2000.0, 40.0)
    # a free surface carrying exactly sigma_c is at yield; half of it is at (sigma_c/2 + T)/(J T)
    assert stability_index(0.0, sigma_c, 0.0, J, T) == pytest.approx(1.0, rel=1e-14)
    assert stability_index(0.0, 0.5 * sigma_c, 0.0, J, T) == pytest.approx(
        (0.5 * sigma_c + T) / (J * T)
    )
    assert stability_index(-2 * T, 0.0, 0.0, J, T) == np.inf
    cmp = compare_with_jenike(res, G=2.0)
    assert cmp["jenike_D_f_m"] == pytest.approx(2.0 * sigma_c / 9810.0)
    assert cmp["psa_stability_index_max"] >= 1.0 - 1e-12


def test_hoop_stress_of_a_manufactured_field():
    # k = 1 (J = 1): sigma is isotropic in the meridian plane, sigma_zz = p, sigma_zx = 0, and the
    # horizontal balance gives sigma_phi = p + z dp/dz. With p = 1000 + 500 z^2 that is
    # 1000 + 1500 z^2; the second-order differences are exact for quadratics in (t, eta) only up
    # to the map's curvature, so the tolerance is 1e-3 relative (measured below 1e-4).
    r = psarc.solve("rathole3d", **{**BASE, "J": 1.0})
    sc = r.scene
    z, _ = sc.family.points(sc.r, sc.eta_centres)
    hoop = hoop_stress_equilibrium(sc, 1000.0 + 500.0 * z * z) + sc.T
    np.testing.assert_allclose(hoop, 1000.0 + 1500.0 * z * z, rtol=1e-3)


@pytest.mark.parametrize("grid", ["solved", "uniform", "half uniform"])
def test_hoop_stress_by_blocks_of_arcs_is_that_of_one_pass(monkeypatch, grid):
    # the hoop stress is computed by blocks of arcs, each with the neighbours of its differences
    # (psarc.scene.Differences): at any block size it is the one-pass value, bit for bit, also
    # where the spacing is uniform in parts or throughout (numpy.gradient's other formula)
    import dataclasses

    import psarc.azimuthal as az
    sc = psarc.solve("rathole3d", **BASE).scene
    top, h = np.floor(sc.r[0] * 2.0 ** 20) / 2.0 ** 20, 3.0 * 2.0 ** -12   # exactly uniform steps
    t = {"solved": sc.r, "uniform": top - h * np.arange(sc.r.size),
         "half uniform": np.concatenate([top - h * np.arange(20), sc.r[20:]])}[grid]
    sc = dataclasses.replace(sc, r=t)
    z, _ = sc.family.points(t, sc.eta_centres)
    sigma = 1000.0 + 500.0 * z * z + np.cos(7.0 * z)
    monkeypatch.setattr(az, "ROWS_PER_BLOCK", t.size)
    one_pass = hoop_stress_equilibrium(sc, sigma)
    for rows in (1, 2, 3, 5, 64):
        monkeypatch.setattr(az, "ROWS_PER_BLOCK", rows)
        assert np.array_equal(hoop_stress_equilibrium(sc, sigma), one_pass)
        assert np.array_equal(hoop_stress_equilibrium(sc, sigma, inner=True), one_pass[:, 0])


@pytest.mark.parametrize("spacing", ["random", "decreasing", "exactly uniform", "half uniform"])
def test_differences_are_those_of_numpy_gradient(spacing):
    # psarc.scene.Differences: numpy.gradient's second-order formulas with the coefficients
    # computed once, on blocks of rows: the same values bit for bit
    from psarc.scene import Differences
    rng = np.random.default_rng(3)
    uniform = 1.0 - 3.0 * 2.0 ** -12 * np.arange(40)
    x = {"random": np.sort(rng.uniform(0.0, 3.0, 40)),
         "decreasing": np.sort(rng.uniform(0.0, 3.0, 40))[::-1],
         "exactly uniform": uniform,
         "half uniform": np.concatenate([uniform[:20], np.sort(rng.uniform(-2.0, 0.9, 20))[::-1]])
         }[spacing]
    f = rng.standard_normal((40, 7))
    d = Differences(x)
    assert d.uniform == (spacing == "exactly uniform")
    for rows in (1, 2, 3, 7, 40):
        blocks = [d.rows(f[lo:hi], lo, i0, i1) for i0, i1, lo, hi in d.blocks(rows)]
        assert np.array_equal(np.concatenate(blocks), np.gradient(f, x, axis=0, edge_order=2))
    assert np.array_equal(d.columns(f.T), np.gradient(f.T, x, axis=1, edge_order=2))
    with pytest.raises(ValueError, match="at least 3 points"):
        Differences(x[:2])


def test_jenike_criterion_form():
    sigma_c = unconfined_yield_strength(2000.0, 40.0)
    J = mat.material_ratio_mohr_coulomb(40.0)
    assert sigma_c == pytest.approx((J - 1.0) * mat.tensile_parameter(2000.0, 40.0), rel=1e-14)
    assert jenike_rathole_diameter(sigma_c, 1000.0, 9.81, 2.0) == pytest.approx(
        2 * sigma_c / 9810.0
    )
    with pytest.raises(ValueError, match="G must be positive"):
        jenike_rathole_diameter(sigma_c, 1000.0, 9.81, 0.0)


def test_errors():
    with pytest.raises(ValueError, match="cohesion_Pa is required"):
        psarc.solve("rathole3d", **{k: v for k, v in BASE.items() if k != "cohesion_Pa"})
    with pytest.raises(ValueError, match="cohesion_Pa must be in"):
        psarc.solve("rathole3d", **{**BASE, "cohesion_Pa": 0.0})
    with pytest.raises(ValueError, match="exactly one of"):
        psarc.solve("rathole3d", **{**BASE, "rathole_top_diameter_m": 1.0})
    with pytest.raises(ValueError, match="exactly one of"):
        psarc.solve("rathole3d", **{k: v for k, v in BASE.items() if k != "rathole_half_angle_deg"})
    with pytest.raises(ValueError, match="rat-hole half-angle must be in"):
        psarc.solve("rathole3d", **{**BASE, "rathole_half_angle_deg": 25.0})
    with pytest.raises(ValueError, match="rathole_top_diameter_m must lie between"):
        p = {k: v for k, v in BASE.items() if k != "rathole_half_angle_deg"}
        psarc.solve("rathole3d", **p, rathole_top_diameter_m=0.3)
    with pytest.raises(ValueError, match="outlet_half_width_m must be below"):
        psarc.solve("rathole3d", **{**BASE, "outlet_half_width_m": 1.5})
    with pytest.raises(ValueError, match="state must be one of active; got 'passive'"):
        psarc.solve("rathole3d", **{**BASE, "state": "passive"})
    with pytest.raises(ValueError, match="last arc's wall length underflows"):
        psarc.solve("rathole3d", **{**BASE, "apex_cutoff": 1e-29})   # found by the property test
    with pytest.raises(ValueError, match="leaves no wall between the top arc and the last arc"):
        psarc.solve("rathole3d", **{**BASE, "apex_cutoff": 1.0 - 2e-16})
    with pytest.raises(ValueError, match="alpha_deg"):
        psarc.solve("rathole3d", **{**BASE, "alpha_deg": 5e-324, "rathole_half_angle_deg": 5e-324})
    with pytest.raises(ValueError, match="method must be one of"):
        psarc.solve("rathole3d", method="spectral", **BASE)


def test_plot(res):
    from psarc.output.plotting import plot_rathole
    fig = plot_rathole(res)
    assert len(fig.axes) == 2
