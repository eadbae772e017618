"""Stiff and extreme inputs (docs/numerics.md section 6.5): every solver gives a finite result
within its stated
error, or a clear ValueError; never a NaN, an infinity or a floating-point warning
(docs/numerics.md section 6.5). Runs with warnings as errors and np.errstate(all="raise",
under="ignore"): underflow of a decayed transient to zero is exact enough."""
import math
import warnings

import numpy as np
import pytest

import psarc

N = 8    # cells: small grids keep the set fast; the inputs, not the grid, are extreme

SILO = [
    ("phi_w = 0", dict(phi_w_deg=0.0), None),
    ("phi_w = 1e-7 deg", dict(phi_w_deg=1e-7), None),
    ("phi_w = phi", dict(phi_deg=30.0, phi_w_deg=30.0), None),
    ("phi_w = phi - 1e-12", dict(phi_deg=30.0, phi_w_deg=30.0 - 1e-12), None),
    ("phi = 0", dict(phi_deg=0.0, phi_w_deg=0.0), None),
    ("phi = 1e-7", dict(phi_deg=1e-7, phi_w_deg=5e-8), None),
    ("J = 1", dict(J=1.0), None),
    ("surcharge 1e12 Pa", dict(surcharge_Pa=1e12), None),
    ("cohesion 1e8 Pa", dict(cohesion_Pa=1e8), None),
    ("rho 1e-9", dict(rho_kg_m3=1e-9), None),
    ("H/b = 100", dict(height_m=100.0, half_width_m=1.0), None),
    ("silo of 1 mm (the length bound)", dict(half_width_m=1e-3, height_m=1e-3), None),
    ("b = 1e-9 m", dict(half_width_m=1e-9, height_m=1e-8),
     r"half_width_m must be at least 0.001 \[m\] \(physical bound"),
    ("J = 1e6", dict(J=1e6), {"passive": "above the limit of 1000000 steps", "active": None}),
    ("H/b = 1e6 (the length bounds)", dict(height_m=1e3, half_width_m=1e-3),
     "above the limit of 1000000 steps"),
    ("H = 1e7 m", dict(height_m=1e7), r"height_m must be at most 1000 \[m\] \(physical bound"),
    ("phi_w > phi", dict(phi_deg=30.0, phi_w_deg=30.000001), "phi_w_deg must not exceed phi_deg"),
    (
        "c > 0 at phi = 0",
        dict(phi_deg=0.0, phi_w_deg=0.0, cohesion_Pa=1.0),
        "cohesion_Pa > 0 needs phi_deg > 0",
    ),
    ("J < 1", dict(J=0.999), r"J must be in \[1, inf\)"),
]
HOPPER = [
    ("phi_w = 0", dict(phi_w_deg=0.0), None),
    ("phi_w = 1e-7 deg", dict(phi_w_deg=1e-7), None),
    ("phi_w = phi - 1e-12", dict(phi_deg=30.0, phi_w_deg=30.0 - 1e-12), None),
    ("phi = 0", dict(phi_deg=0.0, phi_w_deg=0.0), None),
    ("J = 1", dict(J=1.0), None),
    ("surcharge 1e12 Pa", dict(surcharge_Pa=1e12), None),
    ("cohesion 1e8 Pa", dict(cohesion_Pa=1e8), None),
    ("steep alpha = 1 deg", dict(alpha_deg=1.0), None),
    ("alpha + beta = 89.6 deg", dict(alpha_deg=58.0), None),
    ("outlet 1 mm under a 1 km wall", dict(height_m=1e3, outlet_half_width_m=1e-3), None),
    ("outlet 1e-12 m", dict(outlet_half_width_m=1e-12),
     r"outlet_half_width_m must be 0 or at least 0.001 \[m\] \(physical bound"),
    ("apex_cutoff 1e-15", dict(apex_cutoff=1e-15), None),
    ("uniform, outlet 0.5 m", dict(spacing="uniform", outlet_half_width_m=0.5), None),
    (
        "alpha + beta > 90 deg",
        dict(alpha_deg=60.0),
        {"passive": "alpha_deg \\+ beta must be below 90 deg", "active": None},
    ),
    ("alpha = 1e-6 deg", dict(alpha_deg=1e-6), "above the limit of 1000000 steps"),
    (
        "uniform to 1e-7 of the top",
        dict(spacing="uniform", apex_cutoff=1e-7),
        "use spacing='geometric'",
    ),
    (
        "outlet wider than the top",
        dict(outlet_half_width_m=10.0),
        "outlet_half_width_m must be below",
    ),
]
CASES = ([("silo2d", *x) for x in SILO] + [("silo3d", *x) for x in SILO]
         + [("wedge2d", *x) for x in HOPPER] + [("cone3d", *x) for x in HOPPER])
IDS = [f"{c}:{label}" for c, label, _, _ in CASES]


def solve_strict(case, method, **params):
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with np.errstate(all="raise", under="ignore"):
            return psarc.solve(case, method=method, **params)


def check_finite(res):
    assert np.all(np.isfinite(res.wall.select_dtypes("number").to_numpy()))
    assert np.all(np.isfinite(res.field.select_dtypes("number").to_numpy()))


@pytest.mark.parametrize("case,label,params,refusal", CASES, ids=IDS)
@pytest.mark.parametrize("state", ["passive", "active"])
def test_extreme_input(case, label, params, refusal, state):
    p = dict(dict(n_cells=N), **params, state=state)
    if isinstance(refusal, dict):
        refusal = refusal[state]
    if refusal is not None:
        for method in ("explicit", "accurate"):
            with pytest.raises(ValueError, match=refusal):
                solve_strict(case, method, **p)
        return
    ex = solve_strict(case, "explicit", **p)
    ac = solve_strict(case, "accurate", **p)
    check_finite(ex)
    check_finite(ac)
    # Explicit: exact slice balance (its stated property), 1e-10 of the largest term.
    s = ex.slices
    scale = np.max(
        np.abs(s[["force_top_N", "force_bottom_N", "weight_N", "wall_support_N"]].to_numpy())
    )
    np.testing.assert_allclose(s.force_bottom_N - s.force_top_N, s.weight_N - s.wall_support_N,
                               rtol=0, atol=1e-10 * scale)
    assert ex.meta["max_courant"] <= 0.9 + 1e-9
    # Accurate: its own estimate is its stated error: below 1e-8 except where the arcs nearly
    # fold back (theta_w = 89.6 deg: the wall is almost vertical to the arc, convergence slows,
    # measured 4e-6 at 24/36 modes, docs/numerics.md 6.5).
    bound = 1e-4 if label.startswith("alpha + beta") else 1e-8
    assert ac.meta["error_estimate"] < bound
    # The two agree to the explicit march's first-order error: with 8 cells the measured
    # differences are below 0.6 of the largest wall stress except with cohesion, where the real
    # stress is a small difference of effective stresses (T / rho g H up to 3e3 here), and in
    # the active state towards a tiny outlet, where the stress grows like a power of r and the
    # first-order error of the exponent grows like ln(r_top / r_end) (measured 0.65 to 0.75).
    tiny_end = "outlet 1 mm" in label or "cutoff 1e-15" in label
    if "cohesion" not in label and not (state == "active" and tiny_end):
        w_e, w_a = ex.wall["sigma_w_Pa"].to_numpy(), ac.wall["sigma_w_Pa"].to_numpy()
        assert np.max(np.abs(w_e - w_a)) < 0.6 * np.max(np.abs(w_a))


@pytest.mark.parametrize("case", ["silo2d", "wedge2d", "silo3d", "cone3d"])
def test_hydrostatic_limit(case):
    """phi -> 0 (J -> 1): without arching the radial stress equals the isotropic pressure of a
    column: on a silo's flat arcs (phi_w = 0) exactly rho g (H - x) at every point (one step,
    no side fluxes: exact to round-off)."""
    if case.startswith("silo"):
        res = solve_strict(case, "explicit", phi_deg=0.0, phi_w_deg=0.0, n_cells=N, height_m=7.0)
        sc = res.scene
        np.testing.assert_allclose(res.wall["sigma_R_Pa"], sc.gamma * (7.0 - res.wall["r_m"]),
                                   rtol=1e-13, atol=1e-9)
    else:
        res = solve_strict(case, "accurate", phi_deg=0.0, phi_w_deg=0.0, n_cells=N)
        assert res.meta["error_estimate"] < 1e-10
        # sigma_theta = sigma_R (J = 1): no wall shear
        np.testing.assert_allclose(res.wall["tau_w_Pa"], 0.0, atol=1e-9)


@pytest.mark.parametrize("case", ["silo2d", "silo3d"])
def test_tall_silo_reaches_deep_silo_limit_both_solvers(case):
    """H/b = 100: both solvers reach rho g b / tan(phi_w) (2D; half in 3D) at the base to 1e-12
    (the passive decay length is below b; the explicit steady state satisfies the exact cell
    balance: measured 2e-15, docs/numerics.md section 5)."""
    exact = 1000.0 * 9.81 / math.tan(math.radians(20.0)) / (2.0 if case == "silo3d" else 1.0)
    for method in ("explicit", "accurate"):
        res = solve_strict(case, method, height_m=100.0, half_width_m=1.0, phi_deg=30.0,
                           phi_w_deg=20.0, n_cells=N)
        assert res.wall["sigma_w_Pa"].iloc[-1] == pytest.approx(exact, rel=1e-12)


@pytest.mark.skipif("insert3d" not in psarc.CASES, reason="insert3d not registered")
@pytest.mark.parametrize("fraction", [0.9, 0.999, 0.9999])
def test_insert_nearly_touching_wall(fraction):
    """Insert base edge at a fraction of the radius where it would touch the hopper wall: the
    result is finite, and its automatic grid stays inside the Courant limit (the sampled Courant
    integral missed the peak there, nu = 1.32 at 99.9 %, until psarc.annular.family_grid split
    the steps whose measured Courant number exceeds 0.9)."""
    t30, t20 = math.tan(math.radians(30.0)), math.tan(math.radians(20.0))
    touch = 1.5 * t20 / (1.0 + t20 / t30)   # default apex height 1.5 m, half-angles 30 / 20 deg
    res = solve_strict("insert3d", "explicit", insert_base_radius_m=fraction * touch)
    check_finite(res)
    assert res.meta["max_courant"] <= 0.9 + 1e-12
    # the method of characteristics resolves the narrowing gap (similar arcs about the point
    # where the insert line meets the wall, ln-spaced points, adaptive halving): its estimate
    # stays at the 1e-8 target of docs/numerics.md section 4 (measured 4e-12 to 8e-11)
    acc = solve_strict("insert3d", "accurate", insert_base_radius_m=fraction * touch)
    check_finite(acc)
    assert acc.meta["error_estimate"] < 1e-8


@pytest.mark.parametrize("label,params", [
    ("surcharge 1e9 Pa", dict(surcharge_Pa=1e9)),
    ("cohesion 1e7 Pa", dict(cohesion_Pa=1e7)),
    ("alpha = 58 deg", dict(alpha_deg=58.0)),
    ("outlet 1 mm (the length bound)", dict(outlet_half_width_m=1e-3)),
    ("phi_w = 0", dict(phi_w_deg=0.0)),
])
def test_rathole_extremes_accurate(label, params):
    """Rat hole (active, cohesive) on extreme inputs: both solvers finite, the characteristics'
    estimate at the 1e-8 target (measured 1e-14 to 7e-10, docs/numerics.md section 6)."""
    p = dict(dict(cohesion_Pa=2000.0, rathole_half_angle_deg=5.0), **params)
    for method in ("explicit", "accurate"):
        res = solve_strict("rathole3d", method, **p)
        check_finite(res)
    assert res.meta["error_estimate"] < 1e-8


def test_subnormal_apex_cutoff_is_refused():
    # found by a longer property run: a 2D cell area ~ r is subnormal at apex_cutoff 2.2e-313
    # and the march's division by it overflowed; now refused before the march
    with pytest.raises(ValueError, match="the last arc's wall length underflows the supported"):
        psarc.solve("wedge2d", state="active", phi_deg=4.0, phi_w_deg=0.0, alpha_deg=1.0,
                    height_m=1.0, apex_cutoff=2.2250738585e-313, n_cells=1)


@pytest.mark.parametrize("state", ["passive", "active"])
@pytest.mark.parametrize("label,params", [
    ("phi_w = 0", dict(phi_w_deg=0.0)),
    ("surcharge 1e9 Pa", dict(surcharge_Pa=1e9)),
    ("cohesion 1e7 Pa", dict(cohesion_Pa=1e7)),
    ("alpha = 58 deg", dict(alpha_deg=58.0)),
])
def test_insert_extremes_accurate(label, params, state):
    """Insert on extreme inputs, both states: both solvers finite, the characteristics'
    estimate at the 1e-8 target (measured 6e-15 to 9e-12; at alpha 58 deg the plain-cone
    part needs more modes, raised automatically, docs/theory-insert.md I-11)."""
    for method in ("explicit", "accurate"):
        res = solve_strict("insert3d", method, state=state, **params)
        check_finite(res)
    assert res.meta["error_estimate"] < 1e-8
