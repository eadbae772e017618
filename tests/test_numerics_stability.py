"""Stability of the explicit march: the Courant number derived (fraction of a cell's force that
leaves through its outflow faces), the monotone limit 1 and the blow-up limit 2 measured, the
library's automatic grids inside the limit for every case, and the refusals (docs/numerics.md
section 6)."""
import re

import numpy as np
import pytest

import psarc
from psarc.grid import MAX_ARCS, MAX_GRID_CELLS
from psarc.scene import coefficients
from psarc.solvers.march import courant_numbers, explicit_march

CENTRED = ["silo2d", "wedge2d", "silo3d", "cone3d"]


def raw_march(scene, top=None, weight=True):
    """The march without the library's refusal; returns (sigma, Courant numbers per step)."""
    A, B, W, dr = coefficients(scene)
    nu = np.array([courant_numbers(A[i], B[i], dr[i]) for i in range(dr.size)])
    top = np.full(scene.n_cells, scene.sigma_top_eff) if top is None else top
    with np.errstate(over="ignore", invalid="ignore"):
        sigma, _ = explicit_march(A, B, W if weight else 0.0 * W, dr, top)
    return sigma, nu


def grid_for(case, nu_target, n_cells=12):
    """Scene of ``case`` with n_arcs chosen for a largest Courant number near ``nu_target``."""
    n0 = len(psarc.build_scene(case, n_cells=n_cells).r) - 1       # automatic: nu = 0.9
    return psarc.build_scene(case, n_cells=n_cells, n_arcs=max(1, round(n0 * 0.9 / nu_target)))


@pytest.mark.parametrize("case", CENTRED)
@pytest.mark.parametrize("state", ["passive", "active"])
def test_courant_number_is_outflow_fraction(case, state):
    """Derivation check: with W = 0 and a unit stress in cell j only, one step leaves the cell
    with the force A_j (1 - nu_j): nu_j is exactly the fraction that leaves through its outflow
    faces (docs/numerics.md 6.1). Round-off tolerance 1e-12."""
    sc = psarc.build_scene(case, state=state, n_cells=10)
    A, B, W, dr = coefficients(sc)
    nu = courant_numbers(A[0], B[0], dr[0])
    for j in range(sc.n_cells):
        top = np.zeros(sc.n_cells)
        top[j] = 1.0
        sigma, _ = explicit_march(A[:2], B[:1], 0.0 * W[:1], dr[:1], top)
        kept = A[1, j] * sigma[1, j] / A[0, j]
        assert kept == pytest.approx(1.0 - nu[j], abs=1e-12)


@pytest.mark.parametrize("case", CENTRED)
def test_monotone_up_to_one_not_above(case):
    """Maximum principle: a unit stress in the wall cell (largest nu) of the first arc and no
    weight stays non-negative for nu <= 1 and turns negative at once for nu > 1."""
    for target, positive in ((0.9, True), (1.0, True), (1.3, False)):
        sc = grid_for(case, target)
        _, nu = raw_march(sc)
        top = np.zeros(sc.n_cells)
        top[-1] = 1.0
        sigma, _ = raw_march(sc, top=top, weight=False)
        assert (np.min(sigma) >= 0.0) == positive, (target, float(nu.max()))


@pytest.mark.parametrize("case", ["silo2d", "wedge2d"])
def test_bounded_below_two_divergent_above(case):
    """Measured limit of boundedness: the step matrix is triangular (upwind from the crown,
    outflow at the wall), eigenvalues 1 - nu_j, so the march of the default inputs stays within
    2 % of the spectral solution at nu = 1.9 and diverges (error > 1e3, negative stresses) at
    nu = 2.5 (measured: 1e-2 and 1e22 to 1e127, docs/numerics.md 6.2)."""
    for target, bounded in ((1.9, True), (2.5, False)):
        sc = grid_for(case, target, n_cells=40)
        sigma, nu = raw_march(sc)
        ref = psarc.solvers.spectral.solve_accurate(sc, n_modes=12)["sigma"]
        with np.errstate(over="ignore", invalid="ignore"):
            err = np.max(np.abs(sigma - ref)) / np.max(np.abs(ref))
        if bounded:
            assert 1.0 < nu.max() < 2.0 and err < 0.02 and sigma.min() >= 0.0
        else:
            assert nu.max() > 2.0 and not (err < 1e3)


def required_inputs(case):
    """Values for a case's required parameters (no default): cohesion 1 kPa, else mid-range."""
    out = {}
    for p in psarc.CASES[case].PARAMS:
        if p.default is None and not p.optional:
            out[p.name] = 1000.0 if p.hi is None else 0.5 * ((p.lo or 0.0) + p.hi)
    if any(p.name == "rathole_half_angle_deg" for p in psarc.CASES[case].PARAMS):
        out["rathole_half_angle_deg"] = 5.0      # one of two optional sizes is needed
    return out


#: Every (case, state) pair the cases accept (the rat hole: active only).
CASE_STATES = [(case, state) for case, mod in psarc.CASES.items()
               for state in next(p.choices for p in mod.PARAMS if p.name == "state")]


@pytest.mark.parametrize("case, state", [cs for cs in CASE_STATES if cs[0] != "rathole3d"])
@pytest.mark.parametrize("n_cells", ["fewest", 17])
def test_default_grid_inside_limit(case, state, n_cells):
    """The automatic grid keeps the largest Courant number at or below the 0.9
    target (so below the limit 1) for every case, state and cell count (the fewest cells a case
    accepts, at least 3, and 17). Not the rat hole: its grid puts the cell that the corner's
    jump crosses at Courant number 1 and its march is stable above 1
    (tests/test_rathole_march.py)."""
    if n_cells == "fewest":
        n_cells = max(3, next(p.lo for p in psarc.CASES[case].PARAMS if p.name == "n_cells"))
    res = psarc.solve(case, state=state, n_cells=n_cells, **required_inputs(case))
    assert 0.0 <= res.meta["max_courant"] <= 0.9 + 1e-9


@pytest.mark.parametrize("case", CENTRED)
def test_given_unstable_grid_refused_with_limit(case):
    """A given n_arcs above the limit is refused by the explicit solver with the largest Courant
    number in the message, and accepted by the accurate solver (no step restriction)."""
    with pytest.raises(ValueError, match=r"n_arcs=3 makes the explicit march unstable \(largest "
                                         r"Courant number [0-9.]+ > 1\); use n_arcs >= \d+"):
        psarc.solve(case, n_cells=8, n_arcs=3)
    res = psarc.solve(case, method="accurate", n_cells=8, n_arcs=3)
    assert np.all(np.isfinite(res.wall["sigma_w_Pa"]))


@pytest.mark.parametrize("case", CENTRED)
def test_suggested_n_arcs_is_stable(case):
    """The n_arcs that the refusal suggests must itself be accepted."""
    with pytest.raises(ValueError) as info:
        psarc.solve(case, n_cells=8, n_arcs=3)
    need = int(re.search(r"n_arcs >= (\d+)", str(info.value)).group(1))
    assert psarc.solve(case, n_cells=8, n_arcs=need).meta["max_courant"] <= 1.0
    # ... and it is the smallest such number (psarc.grid.minimum_stable_n_arcs).
    with pytest.raises(ValueError, match="unstable"):
        psarc.solve(case, n_cells=8, n_arcs=need - 1)


@pytest.mark.parametrize("case", ["wedge2d", "cone3d"])
def test_uniform_steps_towards_apex(case):
    """Uniform steps: the Courant number grows like 1/r, so the geometric step count used as
    uniform steps exceeds the limit near the apex and the march blows up there; the library
    refuses it (explicit), refuses uniform steps whose stable count exceeds the grid cap, and
    builds a stable uniform grid when there is an outlet."""
    n_geo = len(psarc.build_scene(case, apex_cutoff=1e-2).r) - 1
    sc = psarc.build_scene(case, apex_cutoff=1e-2, spacing="uniform", n_arcs=n_geo)
    sigma, nu = raw_march(sc)
    per_step = nu.max(axis=1)
    assert per_step[0] < 1.0 < per_step[-1]            # stable at the top, unstable at the apex
    assert per_step[-1] > 0.5 * per_step[0] * sc.r[0] / sc.r[-2]   # grows like 1/r
    assert not (np.nanmax(np.abs(sigma)) < 1e12)        # blown up (measured up to 1e57)
    with pytest.raises(ValueError, match="makes the explicit march unstable"):
        psarc.solve(case, apex_cutoff=1e-2, spacing="uniform", n_arcs=n_geo)
    with pytest.raises(ValueError, match=r"above the limit of 1000000 steps and 10000000 cells: "
                                         r"use spacing='geometric'"):
        psarc.solve(case, spacing="uniform", apex_cutoff=1e-4)
    res = psarc.solve(case, n_cells=8, spacing="uniform", outlet_half_width_m=0.3)
    assert res.meta["max_courant"] <= 0.9 + 1e-9


@pytest.mark.parametrize("params,what", [
    (dict(n_cells=5000), "cells"),
    (dict(height_m=1e3, half_width_m=1e-2), "steps"),
])
def test_grid_cap_refuses_before_allocating(params, what):
    """A stable grid larger than MAX_ARCS steps or MAX_GRID_CELLS cells is refused with the
    size it would need (it would not fit in memory): hopper with 5000 cells (2.6e5 steps), silo
    with H/b = 1e5 (4.4e6 steps; the lengths at their physical bounds allow H/b up to 1e6)."""
    case = "wedge2d" if "n_cells" in params else "silo2d"
    with pytest.raises(ValueError, match=r"the stable grid \(largest Courant number 0.9\) needs "
                                         r"n_arcs=\d+ steps x n_cells=\d+"):
        psarc.build_scene(case, **params)
    assert MAX_ARCS == 10**6 and MAX_GRID_CELLS == 10**7


def test_given_grid_above_cap_refused():
    with pytest.raises(ValueError, match=r"the grid has n_arcs=1000000 steps x n_cells=40"):
        psarc.build_scene("silo2d", n_arcs=10**6, n_cells=40)


@pytest.mark.parametrize("case,params,name", [
    ("wedge2d", dict(height_m=1e200), "height_m"),
    ("silo3d", dict(half_width_m=1e-200, height_m=1e-3), "half_width_m"),
    ("silo3d", dict(half_width_m=1e200, height_m=1.0), "half_width_m"),
    ("cone3d", dict(outlet_half_width_m=1e-200), "outlet_half_width_m"),
])
def test_lengths_beyond_their_physical_bounds_refused(case, params, name):
    """Lengths whose cell areas or volumes would underflow to 0 or overflow (NaN in the march
    before) are outside the physical bounds of psarc.params: refused there, naming the input,
    the bound and the value, with no floating-point warning on the way."""
    value = params[name]
    with np.errstate(all="raise"):
        with pytest.raises(ValueError) as info:
            psarc.build_scene(case, n_cells=4, **params)
    msg = str(info.value)
    assert msg.startswith(f"{name} must be ") and "(physical bound: from a 1 mm" in msg
    assert msg.endswith(f"got {value!r}") and "\n" not in msg


@pytest.mark.parametrize("params", [
    dict(height_m=1e-3, apex_cutoff=1.01e-100, n_cells=1),     # 3D volumes ~ r^3 at 1e-103 m
    dict(alpha_deg=1e-300, phi_w_deg=0.0, apex_cutoff=0.5),    # wall angle theta_w = alpha
])
def test_cells_that_underflow_inside_the_bounds_are_refused_by_the_rule_of_normal_cells(params):
    """Inside the length bounds a cone's cells still underflow at an apex cutoff near the
    supported 1e-100 of the wall, or at a vanishing wall angle: psarc.grid.check_normal_cells
    refuses them before anything is allocated, naming the rule and the labels."""
    with np.errstate(all="raise"):
        with pytest.raises(ValueError, match=r"cell areas and volumes must be normal doubles "
                                             r"\(from 2.23e-308\): the cells between r = "
                                             r".* underflow; use a larger apex_cutoff or "
                                             r"alpha_deg"):
            psarc.build_scene("cone3d", **params)


def test_apex_cutoff_below_the_supported_range_refused():
    with pytest.raises(ValueError, match=r"the last arc's wall length underflows the supported "
                                         r"range \(apex_cutoff=1e-200"):
        psarc.build_scene("cone3d", apex_cutoff=1e-200, n_cells=4)


def test_vanishing_hopper_angle_refused_not_divided_by_zero():
    """alpha_deg = 1e-55: the step ratio 1 - 0.9/c rounds to 1 (log gave 0, ZeroDivisionError);
    with log1p the stable grid is computed (~1e55 steps) and refused by the grid cap."""
    with pytest.raises(ValueError, match=r"needs n_arcs=\d+ steps x n_cells=1"):
        psarc.build_scene("wedge2d", alpha_deg=1e-55, apex_cutoff=0.5, n_cells=1, phi_deg=1.0,
                          phi_w_deg=1.0)
