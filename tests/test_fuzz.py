"""Seeded fuzz of psarc.solve over every case and both methods, and the invalid
values of every parameter: an accepted input gives finite, compressive stresses with a finite
error estimate at most psarc.solve.MAX_ERROR_ESTIMATE; anything else is a one-line ValueError
naming the parameter. The draws and the checks are those of tools/robustness_report.py, which
writes the counts to docs/robustness.md."""
import importlib.util
import math
from pathlib import Path

import numpy as np
import pytest

import psarc
from psarc.cases import CASES

ROOT = Path(__file__).resolve().parents[1]
_spec = importlib.util.spec_from_file_location("robustness_report",
                                               ROOT / "tools" / "robustness_report.py")
report = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(report)


def solve_or_refuse(case, method, draw):
    """None if the draw solves to a sound result or is refused in one line; else why not."""
    try:
        res = psarc.solve(case, method=method, **draw)
    except ValueError as exc:
        return None if "\n" not in str(exc) and str(exc) else f"bad message: {exc!r}"
    return report.check_result(res)


def fuzz(case, method, n, seed):
    rng = np.random.default_rng([seed, list(CASES).index(case), psarc.METHODS.index(method)])
    failures = []
    for _ in range(n):
        draw = report.bounded_draw(rng, case)
        why = solve_or_refuse(case, method, draw)
        if why is not None:
            failures.append((draw, why))
    return failures


@pytest.mark.parametrize("method", psarc.METHODS)
@pytest.mark.parametrize("case", list(CASES))
def test_fuzz_quick(case, method):
    # two draws per case and method in the default suite (a few seconds in all)
    n = 1 if case in report.COSTLY and method == "accurate" else 2
    assert fuzz(case, method, n, seed=1) == []


@pytest.mark.slow   # about a minute: 12 draws per case and method (3 for the costly solvers)
@pytest.mark.parametrize("method", psarc.METHODS)
@pytest.mark.parametrize("case", list(CASES))
def test_fuzz_solve(case, method):
    n = 3 if case in report.COSTLY and method == "accurate" else 12
    assert fuzz(case, method, n, seed=report.SEED) == []


@pytest.mark.parametrize("case", list(CASES))
def test_every_invalid_value_refused_in_one_line_naming_the_parameter(case):
    tried = 0
    for kw, name in report.invalid_values(case):
        if kw[name] is None:
            continue
        tried += 1
        with pytest.raises(ValueError) as info:
            psarc.build_scene(case, **kw)
        msg = str(info.value)
        assert name in msg and "\n" not in msg, (name, kw[name], msg)
    assert tried > 10 * len(CASES[case].PARAMS) // 2


@pytest.mark.parametrize("value,match", [
    (math.inf, r"n_modes must be a whole number, got inf"),
    (24.7, r"n_modes must be a whole number, got 24.7"),
    (3000, r"n_modes must be at most 256 \[-\] \(physical bound"),
    (20000, r"n_modes must be at most 256"),
    (2, r"n_modes must be at least 4, got 2"),
    ([24], r"n_modes must be a single value"),
])
@pytest.mark.parametrize("method", psarc.METHODS)
def test_n_modes_validated_for_both_methods(value, match, method):
    with pytest.raises(ValueError, match=match):
        psarc.solve("silo2d", method=method, n_modes=value, n_cells=4)


@pytest.mark.parametrize("kw,match", [
    (dict(rho_kg_m3=1e308), r"rho_kg_m3 must be at most 1e\+06 \[kg/m3\] \(physical bound"),
    (dict(g=1e299), r"g must be at most 100000 \[m/s2\]"),
    (dict(surcharge_Pa=1e15), r"surcharge_Pa must be at most 1e\+12 \[Pa\]"),
    (dict(cohesion_Pa=1e13), r"cohesion_Pa must be at most 1e\+12 \[Pa\]"),
    (dict(J=1e300), r"J must be at most 1e\+12"),
    (dict(height_m=1e200), r"height_m must be at most 1000 \[m\] \(physical bound: from a 1 mm "
                           r"laboratory model to a 1 km structure\), got 1e\+200"),
    (dict(half_width_m=1e-200), r"half_width_m must be at least 0.001 \[m\] \(physical bound"),
    (dict(spacing="uniform", outlet_half_width_m=5e-324),
     r"outlet_half_width_m must be 0 or at least 0.001 \[m\] \(physical bound.*got 5e-324"),
    (dict(phi_deg=10**400), r"phi_deg must be finite \[deg\], got an integer of 401 digits"),
    (dict(n_cells=10**400), r"n_cells must be in \[1, 5000\] \[-\], got 1000.*\(401 characters"),
    (dict(state=np.array(["passive", "active"])), r"state must be a single value"),
    (dict(phi_deg=np.array([30.0])), r"phi_deg must be a single value"),
    (dict(spacing=["geometric"]), r"spacing must be a single value"),
])
def test_overflowing_and_non_scalar_inputs_refused(kw, match):
    case = "cone3d" if "spacing" in kw else "silo2d"
    with pytest.raises(ValueError, match=match):
        psarc.solve(case, **kw)


@pytest.mark.parametrize("lengths", [dict(height_m=100.0), dict(half_width_m=1e3, height_m=1e3),
                                     dict(half_width_m=1e-3, height_m=1e-3)])
def test_physical_bounds_leave_the_extremes_finite(lengths):
    # at the bounds themselves every product stays finite (the reason for the bounds)
    res = psarc.solve("silo2d", rho_kg_m3=1e6, g=1e5, surcharge_Pa=1e12, cohesion_Pa=1e11,
                      phi_deg=60.0, phi_w_deg=30.0, n_cells=8, **lengths)
    assert report.check_result(res) is None


def test_a_hopper_at_the_length_bounds_is_finite():
    # a 1 km cone to a 1 mm outlet, and a 1 mm cone marched to its apex
    for kw in (dict(height_m=1e3, alpha_deg=45.0, outlet_half_width_m=1e-3, n_cells=4),
               dict(height_m=1e-3, alpha_deg=45.0, n_cells=4)):
        assert report.check_result(psarc.solve("cone3d", **kw)) is None


# the rat-hole inputs that once gave NaN, -1.8e22 Pa or ran for minutes
VANISHING_CELLS = dict(phi_deg=40.5, phi_w_deg=5.15, rho_kg_m3=147.8, cohesion_Pa=1.6, J=3.9e7,
                       alpha_deg=66.8, height_m=0.0122, outlet_half_width_m=0.0015,
                       rathole_top_diameter_m=0.0373, apex_cutoff=3e-12, n_cells=401)
GARBAGE = [
    dict(phi_deg=64.9, phi_w_deg=5.42, cohesion_Pa=172.0, alpha_deg=62.6, height_m=1.9e-3,
         outlet_half_width_m=2.0e-3, rathole_half_angle_deg=8.2, n_cells=19, apex_cutoff=1e-9),
    dict(phi_deg=64.9, phi_w_deg=5.42, cohesion_Pa=172.0, alpha_deg=62.6, height_m=1.9e-3,
         outlet_half_width_m=2.0e-3, rathole_half_angle_deg=8.2, n_cells=19, apex_cutoff=1e-11),
]


@pytest.mark.slow   # each runs to the budget of rate evaluations: seconds
@pytest.mark.parametrize("kw", GARBAGE)
def test_unresolved_rathole_fields_are_refused_not_returned(kw):
    with pytest.raises(ValueError, match=r"budget of \d+ rate evaluations|error_estimate must "
                                         r"be at most|must be compressive|must be finite"):
        psarc.solve("rathole3d", method="accurate", **kw)
    ex = psarc.solve("rathole3d", method="explicit", **kw)    # the march is sound there
    assert report.check_result(ex) is None


@pytest.mark.parametrize("method", ["explicit", "accurate"])
def test_vanishing_cells_of_the_rat_hole_grid_are_refused(method):
    # 401 faces of equal crossing time: the narrowest cell's area at the last arc, 9e-14 m
    # above the outlet edge, cancels to 0 (the march would divide by it)
    with pytest.raises(ValueError, match=r"cell areas and volumes must be normal doubles .* use "
                                         r"a larger apex_cutoff"):
        psarc.solve("rathole3d", method=method, **VANISHING_CELLS)


def test_error_estimate_above_the_threshold_is_an_error(monkeypatch):
    import sys

    monkeypatch.setattr(sys.modules["psarc.solve"], "MAX_ERROR_ESTIMATE", 1e-20)
    with pytest.raises(ValueError, match=r"silo2d \(accurate\): error_estimate must be at most "
                                         r"1e-20 \(the two resolutions must agree\)"):
        psarc.solve("silo2d", method="accurate", n_cells=4)


def test_characteristics_refused_at_their_budget(monkeypatch):
    from psarc.solvers import tracing

    monkeypatch.setattr(tracing, "MAX_EVALS", 50)
    with pytest.raises(ValueError, match=r"exceeded its budget of 50 rate evaluations"):
        psarc.solve("rathole3d", method="accurate", cohesion_Pa=2000.0,
                    rathole_half_angle_deg=5.0, n_cells=4)
