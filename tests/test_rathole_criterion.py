"""Rat-hole stability from the face hoop stress (psarc/rathole.py, docs/rathole.md).

The criterion is the closed form (R-4) of docs/rathole.md, derived from both balances at the free
face. The tests check the closed form against the solved fields of both solvers (grid
convergence, explicit march against the characteristics) and the properties a rat-hole
criterion must have: scaling invariance, a weightless solid, monotonicity, existence of
D_crit, error paths.
"""

import math

import numpy as np
import pytest

import psarc
from psarc.loads import unconfined_yield_strength
from psarc.rathole import (
    EXAMPLE,
    assess,
    critical_diameter,
    face_hoop_stress,
    face_table,
    jenike_critical_diameter,
    jenike_G_leung_2019,
    largest_half_angle_deg,
    stability_index,
)

BASE = EXAMPLE   # the reference rat-hole example of docs/rathole.md
SIGMA_C = unconfined_yield_strength(BASE["cohesion_Pa"], BASE["phi_deg"])


def _below_top_quarter(ft):
    """Face rows below the top quarter of the face (clear of the corner: the top arc's jump, or
    for J = 1 the kink of the field along the vertical through the corner)."""
    z = ft["z_m"].to_numpy()
    return z <= z[0] - 0.25 * (z[0] - z[-1])


def _field_index(method, n_cells, **kw):
    """Largest face hoop stress over sigma_c from the solved field, and from the closed form on the
    same arcs, over the face below its top quarter."""
    p = dict(BASE, **kw)
    ft = face_table(psarc.solve("rathole3d", method=method, n_cells=n_cells, **p))
    sel = _below_top_quarter(ft)
    sc = unconfined_yield_strength(p["cohesion_Pa"], p["phi_deg"])
    col = "sigma_phi_lower_Pa" if p.get("J") == 1.0 else "sigma_phi_exact_Pa"
    return ft["sigma_phi_field_Pa"][sel].max() / sc, ft[col][sel].max() / sc


# ---- the closed form against the solved fields ------------------------------------------------


@pytest.mark.parametrize("J", [None, 2.0, 1.0])
def test_face_identity_matches_the_characteristics(J):
    """(R-2) is what the accurate solver's field gives at the face, for the model's ratio and for
    ratios below yield (measured at 80 cells: 1.2e-3 for J_MC, 1e-6 for J = 1)."""
    ft = face_table(psarc.solve("rathole3d", method="accurate", n_cells=80, J=J, **BASE))
    sel = _below_top_quarter(ft)
    err = np.abs(ft["sigma_phi_field_Pa"] - ft["sigma_phi_exact_Pa"])[sel].max()
    assert err / ft["sigma_phi_exact_Pa"][sel].abs().max() < 3e-3


def test_index_from_field_converges_at_second_order_with_the_characteristics():
    """Field estimate of the index (J = 1) against the closed form: error falls about fourfold per
    doubling (the linear extrapolation of the two innermost cells), 4e-6 at the default grid."""
    errs = [abs(f / e - 1.0) for f, e in (_field_index("accurate", n, J=1.0) for n in (10, 20, 40))]
    assert errs[-1] < 1e-5
    assert errs[1] / errs[0] < 0.35 and errs[2] / errs[1] < 0.35


def test_index_from_field_converges_at_first_order_with_the_explicit_march():
    """The explicit march's face hoop stress is first order: the error halves per doubling from the
    default grid on. At the default grid it is 5e-2 (not 1e-2): the explicit field is too coarse
    next to the face to give the hoop stress (a derivative) to 1e-2; the criterion itself is the
    closed form and does not depend on it."""
    errs = [
        abs(f / e - 1.0) for f, e in (_field_index("explicit", n, J=1.0) for n in (40, 80, 160))
    ]
    orders = [math.log2(a / b) for a, b in zip(errs, errs[1:], strict=False)]
    assert min(orders) > 0.9, (errs, orders)
    assert errs[0] < 0.1  # measured 5.4e-2 at the default grid
    assert errs[-1] < 2e-2


@pytest.mark.xfail(
    strict=True,
    reason="the explicit march's face hoop stress (J = 1) is 2.9e-2 off the characteristics "
    "at the default grid (first order; the jump-following grid keeps the wall stress, not the "
    "face hoop stress, within 2e-2); the criterion uses the closed form (R-4)",
)
def test_explicit_face_hoop_within_1e_2_of_the_characteristics_at_the_default_grid():
    fe, _ = _field_index("explicit", 40, J=1.0)
    fa, _ = _field_index("accurate", 40, J=1.0)
    assert abs(fe / fa - 1.0) < 1e-2


def test_explicit_and_characteristics_agree_more_closely_as_both_refine():
    diffs = []
    for n in (20, 40, 80):
        fe, _ = _field_index("explicit", n, J=1.0)
        fa, _ = _field_index("accurate", n, J=1.0)
        diffs.append(abs(fe / fa - 1.0))
    assert diffs[2] < diffs[1] < diffs[0]
    assert diffs[2] < 0.03


# ---- the model's own field ----------------------------------------------------------------------


def test_model_field_is_never_admissible_at_the_face():
    """With the Mohr-Coulomb ratio the face hoop stress exceeds sigma_c by sigma_c z/(R sin a_r)
    plus the weight term: above 1 on every arc, even for a weightless solid (closed form and
    solved field)."""
    for rho in (1000.0, 1e-6):
        res = psarc.solve("rathole3d", method="accurate", **dict(BASE, rho_kg_m3=rho))
        ft = face_table(res)
        assert (ft["index_model"] > 1.0).all()
        sel = _below_top_quarter(ft)
        assert (ft["sigma_phi_field_Pa"][sel] / SIGMA_C > 1.0).all()
    # the old index is 1 by construction on the face (sigma_along = sigma_c)
    np.testing.assert_allclose(res.tables["rathole"]["sigma_along_Pa"], SIGMA_C, rtol=1e-12)


# ---- properties of the criterion ----------------------------------------------------------------


def test_exactly_invariant_under_the_model_scaling():
    """All lengths times L, cohesion times L, density and angles fixed: the index and
    D_crit / L are unchanged (closed form exactly; the solved fields to round-off)."""
    L = 7.3
    scaled = dict(
        BASE,
        height_m=BASE["height_m"] * L,
        outlet_half_width_m=BASE["outlet_half_width_m"] * L,
        rathole_top_diameter_m=BASE["rathole_top_diameter_m"] * L,
        cohesion_Pa=BASE["cohesion_Pa"] * L,
    )
    a = face_table(psarc.solve("rathole3d", method="accurate", **BASE))
    b = face_table(psarc.solve("rathole3d", method="accurate", **scaled))
    for col in ("index", "index_model"):
        np.testing.assert_allclose(b[col], a[col], rtol=1e-12)
    np.testing.assert_allclose(b["sigma_phi_field_Pa"] / L, a["sigma_phi_field_Pa"], rtol=1e-7)
    kw = dict(phi_deg=40.0, phi_w_deg=20.0, rho_kg_m3=1000.0, alpha_deg=20.0)
    d1 = critical_diameter(cohesion_Pa=12e3, height_m=3.0, outlet_half_width_m=0.1, **kw)
    dL = critical_diameter(
        cohesion_Pa=12e3 * L, height_m=3.0 * L, outlet_half_width_m=0.1 * L, **kw
    )
    assert dL / L == pytest.approx(d1, rel=1e-12)
    d1 = critical_diameter(cohesion_Pa=2e3, rathole_half_angle_deg=5.0, **kw)
    dL = critical_diameter(cohesion_Pa=2e3 * L, rathole_half_angle_deg=5.0, **kw)
    assert dL / L == pytest.approx(d1, rel=1e-12)


def test_weightless_cohesive_solid_is_stable():
    ft = face_table(
        psarc.solve("rathole3d", method="accurate", **dict(BASE, rho_kg_m3=1e-6, J=1.0))
    )
    assert ft["index"].max() < 1e-8
    assert ft["sigma_phi_field_Pa"].abs().max() < 1e-8 * SIGMA_C  # the stress-free field
    d = critical_diameter(
        phi_deg=40.0,
        phi_w_deg=20.0,
        rho_kg_m3=1e-6,
        cohesion_Pa=2000.0,
        alpha_deg=20.0,
        rathole_half_angle_deg=5.0,
    )
    assert d > 1e6


def test_stability_falls_as_cohesion_falls_or_the_hole_widens():
    a_r = math.radians(5.0)
    c = np.geomspace(30e3, 100.0, 12)
    idx = [
        float(stability_index(1.0, a_r, unconfined_yield_strength(ci, 40.0), 1000.0)) for ci in c
    ]
    assert np.all(np.diff(idx) > 0.0)
    # the hole widens at a fixed shape (half-angle): the index grows with the diameter
    d = np.linspace(0.3, 3.0, 10)
    assert np.all(np.diff(stability_index(d, a_r, SIGMA_C, 1000.0)) > 0.0)
    # the same from solved fields: a larger outlet at the same half-angle
    tops = []
    for b_o in (0.1, 0.2, 0.3):
        ft = face_table(
            psarc.solve(
                "rathole3d",
                method="accurate",
                J=1.0,
                **dict(
                    BASE,
                    outlet_half_width_m=b_o,
                    rathole_top_diameter_m=None,
                    rathole_half_angle_deg=5.0,
                ),
            )
        )
        tops.append(ft["index"].max())
    assert tops[0] < tops[1] < tops[2]


def test_in_a_given_hopper_a_wider_hole_is_flatter_and_more_stable():
    """With the outlet and the height fixed, widening the top flattens the face: the index falls
    (the opposite of Jenike's trend, docs/rathole.md section R-6)."""
    b_o, depth = 0.1, 3.0 - 0.1 / math.tan(math.radians(20.0))
    d = np.linspace(0.3, 1.5, 8)
    a_r = np.arctan((0.5 * d - b_o) / depth)
    assert np.all(np.diff(stability_index(d, a_r, SIGMA_C, 1000.0)) < 0.0)


def test_critical_diameter_exists_where_the_model_applies():
    kw = dict(phi_deg=40.0, phi_w_deg=20.0, rho_kg_m3=1000.0, alpha_deg=20.0)
    # fixed half-angle: closed form 2 sigma_c tan(a_r) / (rho g)
    d = critical_diameter(cohesion_Pa=2000.0, rathole_half_angle_deg=5.0, **kw)
    assert d == pytest.approx(
        2.0 * SIGMA_C * math.tan(math.radians(5.0)) / (1000.0 * 9.81), rel=1e-12
    )
    # a given hopper: stable above D_crit; the solved J = 1 field has face hoop = sigma_c at the
    # top there
    c = 12e3
    d = critical_diameter(cohesion_Pa=c, height_m=3.0, outlet_half_width_m=0.1, **kw)
    assert 0.2 < d < 2.0 * 3.0 * math.tan(math.radians(20.0))
    sc = unconfined_yield_strength(c, 40.0)
    res = psarc.solve(
        "rathole3d",
        method="accurate",
        J=1.0,
        n_cells=40,
        **dict(BASE, cohesion_Pa=c, rathole_top_diameter_m=d),
    )
    ft = face_table(res)
    assert ft["index"].iloc[0] == pytest.approx(1.0, rel=1e-9)
    # the solved field agrees on every arc whose two innermost cells lie inside the vertical through
    # the top of the face (J = 1: the characteristics are vertical; outside it the field comes from
    # the top arc and the face extrapolation crosses the kink), and stays below sigma_c there
    z_cells = res.field["z_m"].to_numpy().reshape(res.scene.r.size, -1)
    clear = z_cells[:, 2] < ft["z_m"].iloc[0]  # the hoop stencil reaches the third cell
    assert clear.sum() > 0.9 * clear.size
    np.testing.assert_allclose(
        ft["sigma_phi_field_Pa"][clear], ft["sigma_phi_lower_Pa"][clear], rtol=1e-4
    )
    assert 0.75 < ft["sigma_phi_field_Pa"][clear].max() / sc < 1.0
    for eps in (0.98, 1.02):  # narrower holes fail, wider ones stand (a given hopper)
        res = psarc.solve(
            "rathole3d", J=1.0, **dict(BASE, cohesion_Pa=c, rathole_top_diameter_m=d * eps)
        )
        assert (face_table(res)["index"].max() > 1.0) == (eps < 1.0)


def test_assess_gives_the_verdict_of_the_criterion():
    weak = assess(psarc.solve("rathole3d", **BASE))
    assert (
        not weak["stable"]
        and weak["critical_top_diameter_m"] is None
        and weak["index_model_min"] > 1.0
    )
    assert weak["stability_index"] == pytest.approx(
        face_table(psarc.solve("rathole3d", **BASE))["index"].max()
    )
    strong = assess(psarc.solve("rathole3d", **dict(BASE, cohesion_Pa=12e3)))
    assert strong["stable"] and strong["critical_top_diameter_m"] < BASE["rathole_top_diameter_m"]
    assert strong["D_over_D_f"] == pytest.approx(
        strong["face_top_diameter_m"] / strong["jenike_D_f_m"]
    )


def test_no_critical_diameter_raises():
    kw = dict(phi_deg=40.0, phi_w_deg=20.0, rho_kg_m3=1000.0, alpha_deg=20.0)
    with pytest.raises(
        ValueError, match="no critical diameter where the model applies.*none stable"
    ):
        critical_diameter(cohesion_Pa=2000.0, height_m=3.0, outlet_half_width_m=0.1, **kw)
    with pytest.raises(ValueError, match="rathole_half_angle_deg must be in"):
        critical_diameter(cohesion_Pa=2000.0, rathole_half_angle_deg=19.0, **kw)
    with pytest.raises(ValueError, match="give either rathole_half_angle_deg"):
        critical_diameter(cohesion_Pa=2000.0, rathole_half_angle_deg=5.0, height_m=3.0, **kw)
    with pytest.raises(ValueError, match="give both height_m and outlet_half_width_m"):
        critical_diameter(cohesion_Pa=2000.0, height_m=3.0, **kw)
    with pytest.raises(ValueError, match="cohesion_Pa must be a positive"):
        critical_diameter(cohesion_Pa=0.0, rathole_half_angle_deg=5.0, **kw)
    with pytest.raises(ValueError, match="no conical rat hole is supported"):
        largest_half_angle_deg(40.0, 20.0, 5.0)
    with pytest.raises(ValueError, match="half_angle_rad must be in"):
        face_hoop_stress(0.5, 1.0, 0.0, 0.0, 1000.0)
    with pytest.raises(ValueError, match="face_table needs a rathole3d result"):
        face_table(psarc.solve("cone3d"))


def test_largest_half_angle_is_the_models_limit():
    a = largest_half_angle_deg(40.0, 20.0, 20.0)
    psarc.build_scene(
        "rathole3d", **dict(BASE, rathole_top_diameter_m=None, rathole_half_angle_deg=a)
    )
    with pytest.raises(ValueError, match="concave-down arc"):
        psarc.build_scene(
            "rathole3d", **dict(BASE, rathole_top_diameter_m=None, rathole_half_angle_deg=a + 0.01)
        )


def test_psa_bound_lies_well_below_jenike_over_the_table():
    """docs/rathole.md R-6: for the flattest hole the model supports, D_crit rho g / sigma_c is
    below a quarter of Jenike's G for phi 30 to 60 deg and both tabulated wall frictions (measured
    0.09 to 0.22 of G), and does not depend on phi at a fixed half-angle."""
    c, rho, g = 1000.0, 1000.0, 9.81
    for phi_w in (10.0, 20.0):
        for phi in (30.0, 40.0, 50.0, 60.0):
            kw = dict(phi_deg=phi, phi_w_deg=phi_w, rho_kg_m3=rho, cohesion_Pa=c, alpha_deg=20.0)
            sc = unconfined_yield_strength(c, phi)
            a = largest_half_angle_deg(phi, phi_w, 20.0) * (1.0 - 1e-9)
            flat = critical_diameter(rathole_half_angle_deg=a, **kw) * rho * g / sc
            assert flat < 0.25 * float(jenike_G_leung_2019(phi))
            five = critical_diameter(rathole_half_angle_deg=5.0, **kw) * rho * g / sc
            assert five == pytest.approx(2.0 * math.tan(math.radians(5.0)), rel=1e-12)


# ---- Jenike's G(phi): the cubic fit --------------------------------------------------------------

# A second reading of Jenike's chart, as reproduced in D. Schulze, Powders and Bulk Solids (Springer
# 2008), Fig. 10.19 (digitised values found in public code); a chart read to about 2 %.
SCHULZE_CHART = {30: 2.39141, 40: 3.55303, 50: 5.05556, 60: 7.56818, 70: 11.6843}


def test_jenike_G_cubic_fit_against_a_second_reading_of_the_chart():
    phi = np.array(sorted(SCHULZE_CHART))
    np.testing.assert_allclose(jenike_G_leung_2019(phi), [SCHULZE_CHART[p] for p in phi], rtol=2e-2)
    # regression value of the cubic itself
    assert float(jenike_G_leung_2019(40.0)) == pytest.approx(3.59264, abs=1e-9)
    assert jenike_critical_diameter(40.0, 2000.0, 1000.0) == pytest.approx(
        float(jenike_G_leung_2019(40.0)) * SIGMA_C / 9810.0, rel=1e-14
    )
    with pytest.raises(ValueError, match=r"phi_deg must be in \[30, 70\]"):
        jenike_G_leung_2019(25.0)


def test_generated_docs_section_is_up_to_date():
    """docs/rathole.md's tables are those tools/rathole_dcrit_table.py generates now."""
    import importlib.util
    import pathlib

    path = pathlib.Path(__file__).resolve().parents[1] / "tools" / "rathole_dcrit_table.py"
    spec = importlib.util.spec_from_file_location("rathole_dcrit_table", path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    assert mod.main(["--check"]) == 0
