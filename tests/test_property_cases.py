"""Property-based tests over each case's whole input space, from the Param ranges of
``psarc.CASES[case].PARAMS``: valid inputs give finite results in which the wall friction
``tau_w = tan(phi_w) (sigma_w + T)`` and the slice balance ``force_bottom - force_top = weight -
wall_support`` hold (1e-10 relative), or one of the documented refusals (grid larger than the
memory cap, arcs folding past the horizontal, ...); invalid inputs give a ValueError every time.

Grid-size parameters (cells, heights, hopper angles) are drawn over their whole ranges, but
examples whose automatic grid exceeds MAX_STEPS are discarded before the march (``assume``) so
the set stays fast; the refusal of grids beyond the memory cap is tested in
tests/test_numerics_stability.py.
"""
import math
import re
import warnings

import numpy as np
import pytest
from hypothesis import HealthCheck, Phase, assume, given, settings
from hypothesis import strategies as st

import psarc
from psarc.params import MAX_LENGTH, MIN_LENGTH

CASES = list(psarc.CASES)
MAX_STEPS = 800
#: Documented refusals of valid-range inputs (message fragments).
REFUSALS = re.compile("|".join([
    r"above the limit of \d+ steps",                    # grid-size cap (psarc.grid.arc_grid)
    r"alpha_deg \+ beta must be below 90 deg",          # passive arcs fold past the horizontal
    r"cohesion_Pa > 0 needs phi_deg > 0",
    r"outlet_half_width_m must be below",
    r"no apex similarity",
    r"must lie inside the hopper",                       # insert / rat-hole geometry
    r"Newton-Raphson did not converge",                 # annular contact conditions
    r"no arc with label",
    r"leaves a tensile effective stress",               # silo-hopper transition (psarc.vessel)
    r"last arc's wall length underflows",                # apex_cutoff below the float range
    r"leaves no wall between the top arc and the last arc",  # rat hole: apex_cutoff -> 1
    r"underflow to 0 or overflow in double precision",   # a vanishing alpha (hopper, insert)
    r"cell areas and volumes must be normal doubles",    # psarc.grid.check_normal_cells
    r"= T must be at most",                             # tensile parameter c / tan(phi) cap
    # geometric rules of the annular cases (insert, rat hole), each naming the rule
    r"needs concave-down arcs", r"no concave-down arc", r"no annulus arc with label",
    r"must be below height_m", r"insert contact angle",
]))
#: Cases with a slow solver (annular families, ~1-3 s a solve): fewer examples, no shrinking.
SLOW = {"insert3d", "rathole3d"}
SETTINGS = settings(max_examples=12, deadline=None, derandomize=True,
                    suppress_health_check=[HealthCheck.filter_too_much, HealthCheck.too_slow])

# Scales for the parameters without an upper bound (SI units), drawn log-uniformly; the
# lengths over their physical bounds (MIN_LENGTH to MAX_LENGTH).
WIDE = {"rho_kg_m3": (1e-3, 1e5), "g": (1e-2, 1e2), "surcharge_Pa": (1e-3, 1e9),
        "cohesion_Pa": (1e-3, 1e7), "J": (1.0, 1e3)}


def log_uniform(lo, hi):
    # clipped: exp(log(lo)) may round below lo
    return st.floats(math.log(lo), math.log(hi)).map(lambda v: min(max(math.exp(v), lo), hi))


def param_strategy(p):
    """Values of one Param over its valid range."""
    if p.kind == "choice":
        return st.sampled_from(p.choices)
    if p.kind == "int":
        hi = p.hi if p.name != "n_cells" else min(p.hi, 12)
        s = st.integers(int(p.lo), int(hi))
        return st.none() | s if p.optional else s
    if p.lo is not None and p.hi is not None:
        s = st.floats(p.lo, p.hi, exclude_min=p.lo_open, exclude_max=p.hi_open)
    else:
        lo, hi = (p.bound_lo, p.bound) if p.bound_lo is not None else WIDE[p.name]
        s = log_uniform(lo, hi)
        if p.lo == 0.0 and not p.lo_open:
            s = st.just(0.0) | s
    return st.none() | s if p.optional else s


@st.composite
def valid_inputs(draw, case):
    out = {}
    for p in psarc.CASES[case].PARAMS:
        if p.name == "n_arcs" or p.name.startswith("n_arcs_"):
            continue                                    # automatic (stable) grid
        if p.name.startswith("rathole_"):
            continue                                    # exactly one of two: set below
        out[p.name] = draw(param_strategy(p))
    if out.get("cohesion_Pa", 0.0) > 0.0 and out["phi_deg"] == 0.0:
        out["phi_deg"] = draw(st.floats(1e-9, 89.0))      # c > 0 needs phi > 0
    # phi_w <= phi (and every other wall friction angle, e.g. the insert's)
    for name in [k for k in out if k.startswith("phi_w")]:
        out[name] = draw(st.floats(0.0, out["phi_deg"]))
    names = {p.name for p in psarc.CASES[case].PARAMS}
    if out.get("outlet_half_width_m", 0.0) > 0.0 and "height_m" in out:
        # an outlet is valid below the top half-width (and inside the length bounds): draw it
        # log-uniformly up to that, or keep the first draw if the hopper top is narrower
        top = out["height_m"] * math.tan(math.radians(out["alpha_deg"]))
        hi = min(0.999 * top, MAX_LENGTH)
        if hi > MIN_LENGTH:
            out["outlet_half_width_m"] = draw(log_uniform(MIN_LENGTH, hi))
    if "rathole_half_angle_deg" in names:
        out["rathole_half_angle_deg"] = draw(st.floats(0.1, 0.9)) * out["alpha_deg"]
        assume(out["rathole_half_angle_deg"] > 0.0)     # (a subnormal alpha underflows it)
    return out


def solve_checked(case, method, params):
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with np.errstate(all="raise", under="ignore"):
            return psarc.solve(case, method=method, **params)


def check_result(res, params):
    w = res.wall
    num = w.select_dtypes("number").to_numpy()
    assert np.all(np.isfinite(num)), "non-finite wall table"
    assert np.all(np.isfinite(res.field.select_dtypes("number").to_numpy())), "non-finite field"
    sc = res.scene
    if params.get("J") is None and "phi_w_deg" in params:
        # Mohr-Coulomb ratio at yield: tau_w = tan(phi_w)(sigma_w + T), to round-off.
        rows = w["section"] != "insert" if "section" in w else slice(None)
        sig = (w["sigma_w_Pa"] + sc.T)[rows].to_numpy()
        tau = w["tau_w_Pa"][rows].to_numpy()
        expect = math.tan(math.radians(params["phi_w_deg"])) * sig
        np.testing.assert_allclose(
            tau, expect, rtol=1e-9, atol=1e-12 * max(np.max(np.abs(sig)), 1e-300)
        )
    if res.slices is not None:
        # every support column (wall; insert or free rat-hole surface where present)
        s = res.slices
        supports = [c for c in s.columns if c.endswith("_support_N")]
        terms = s[["force_top_N", "force_bottom_N", "weight_N", *supports]].to_numpy()
        scale = max(float(np.max(np.abs(terms))), 1e-300)
        np.testing.assert_allclose(s.force_bottom_N - s.force_top_N,
                                   s.weight_N - s[supports].sum(axis=1), rtol=0, atol=1e-10 * scale)


def check_valid(case, params):
    try:
        scene = psarc.build_scene(case, **params)
    except ValueError as exc:
        assert REFUSALS.search(str(exc)), f"undocumented refusal of a valid input: {exc}"
        return
    n_steps = sum(len(getattr(scene, s).r) for s in ("silo", "hopper") if hasattr(scene, s)) \
        if not hasattr(scene, "r") else len(scene.r)
    assume(n_steps <= MAX_STEPS)
    for method in ("explicit", "accurate"):
        try:
            res = solve_checked(case, method, params)
        except ValueError as exc:
            if "is not available for" in str(exc):      # a case without a spectral solver
                continue
            assert REFUSALS.search(str(exc)), f"undocumented refusal of a valid input: {exc}"
            return
        check_result(res, params)


@pytest.mark.parametrize("case", [c for c in CASES if c not in SLOW])
@SETTINGS
@given(data=st.data())
def test_valid_inputs_finite_and_balanced(case, data):
    check_valid(case, data.draw(valid_inputs(case)))


@pytest.mark.parametrize("case", [c for c in CASES if c in SLOW])
@settings(max_examples=6, deadline=None, derandomize=True, phases=[Phase.generate],
          suppress_health_check=[HealthCheck.filter_too_much, HealthCheck.too_slow])
@given(data=st.data())
def test_valid_inputs_slow_cases(case, data):
    check_valid(case, data.draw(valid_inputs(case)))


# ---- invalid inputs -------------------------------------------------------------------------
def invalid_values(p):
    """Values that break one Param's rule: outside the range, on an open end, non-finite, of the
    wrong type."""
    bad = [st.just(float("nan")), st.just(float("inf")), st.just("abc"), st.just(True)]
    if p.kind == "choice":
        return st.text(min_size=1, max_size=6).filter(lambda s: s not in p.choices)
    if p.lo is not None:
        bad.append(st.floats(max(p.lo - 1e6, -1e300), p.lo, exclude_max=not p.lo_open))
    if p.hi is not None:
        bad.append(st.floats(p.hi, p.hi + 1e6, exclude_min=not p.hi_open))
    if p.kind == "int":
        bad.append(st.floats(1.1, 100.0).filter(lambda x: not x.is_integer()))
    return st.one_of(bad)


@st.composite
def invalid_inputs(draw, case):
    base = {}
    for p in psarc.CASES[case].PARAMS:
        if p.default is None and not p.optional:
            base[p.name] = 1000.0 if p.hi is None else 0.5 * ((p.lo or 0.0) + p.hi)
    if any(p.name == "rathole_half_angle_deg" for p in psarc.CASES[case].PARAMS):
        base["rathole_half_angle_deg"] = 5.0
    kind = draw(st.sampled_from(["range", "unknown", "friction"]))
    if kind == "unknown":
        base[draw(st.text("abcxyz_", min_size=3, max_size=8).filter(
            lambda s: s not in {p.name for p in psarc.CASES[case].PARAMS}))] = 1.0
    elif kind == "friction":
        phi = draw(st.floats(0.0, 80.0))
        base.update(phi_deg=phi, phi_w_deg=draw(st.floats(phi, 89.9, exclude_min=True)))
    else:
        p = draw(st.sampled_from(psarc.CASES[case].PARAMS))
        base[p.name] = draw(invalid_values(p))
    return base


@pytest.mark.parametrize("case", CASES)
@settings(max_examples=25, deadline=None, derandomize=True)
@given(data=st.data())
def test_invalid_inputs_value_error(case, data):
    params = data.draw(invalid_inputs(case))
    with pytest.raises(ValueError):
        psarc.build_scene(case, **params)


def test_unknown_case_lists_valid_names():
    with pytest.raises(ValueError, match="unknown case 'silo4d'; valid cases: silo2d"):
        psarc.solve("silo4d")


@pytest.mark.parametrize("phi_deg", [1e-300, 2.2e-311])
def test_tiny_phi_with_cohesion(phi_deg):
    """Found by the property test (T = c / tan(phi) overflowed to inf, then NaN): now the
    tensile-parameter rule of psarc.params refuses it, naming the rule."""
    with pytest.raises(ValueError, match=r"T must be at most 1e12 Pa"):
        solve_checked("silo2d", "explicit", dict(phi_deg=phi_deg, phi_w_deg=0.0, cohesion_Pa=1.0,
                                                 n_cells=2))


def test_subnormal_angles():
    """Found by the property test (ZeroDivisionError in mohr_angle_delta): phi = phi_w = 5e-324
    deg is inside the ranges and now solves to finite stresses (phi_w = phi: Delta = 90 deg)."""
    res = solve_checked("cone3d", "explicit", dict(phi_deg=5e-324, phi_w_deg=5e-324, n_cells=2))
    assert np.all(np.isfinite(res.wall["sigma_w_Pa"]))
    assert res.scene.beta == pytest.approx(0.25 * np.pi)   # (phi_w + Delta) / 2 passive


def test_phi_near_90():
    """Found by the property test (ZeroDivisionError in material_ratio_mohr_coulomb): phi_deg is
    limited to 89 deg, so a value next to 90 is refused by its range."""
    with pytest.raises(ValueError, match=r"phi_deg must be in \[0, 89\]"):
        solve_checked("silo3d", "explicit", dict(phi_deg=89.99999999999997, phi_w_deg=0.0,
                                                 n_cells=2))
    res = solve_checked("silo3d", "explicit", dict(phi_deg=89.0, phi_w_deg=0.0, n_cells=2))
    assert np.all(np.isfinite(res.wall["sigma_w_Pa"]))
