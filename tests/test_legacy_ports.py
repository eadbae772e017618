"""The line-for-line ports of the QB64 programs agree with psarc's explicit march.

Cross-implementation agreement: the same inputs through ``psarc.legacy.<case>.run`` (the
port of ``legacy_qb64/<case>.bas``) and through ``psarc.solve(case, method="explicit")``
(psarc.march.explicit_march with psarc.scene.coefficients) give the same grid, the same
coefficients and the same stresses.

Tolerances: the two evaluate the same expressions in the same order; they differ only where
numpy's vectorised sin/cos/power/sum and libm's scalar ones round differently (a few ulp) and
where the program computes ``asin`` and ``hypot`` through ``ATN`` and ``SQR``. Those ulp-level
differences are carried through a few hundred march steps with no amplification (the scheme
is a positive, stable average), so 1e-12 relative holds with a margin (measured on the cases
below: centred cases, largest 1.4e-14 on the raw stresses; annular cases (insert3d, rathole3d,
Newton-Raphson arcs), 1.7e-13; printed wall tables 1.7e-13). Normal stresses are compared
as effective stresses (see the comment in the test).
"""
from __future__ import annotations

import re

import numpy as np
import pytest
from numpy.testing import assert_allclose

import psarc
from psarc.legacy import (PROMPTS, AnswersExhausted, LegacyInputError, format_answers, parse_answers,
                          port, read_output, run)
from psarc.solve import build_scene, march_scene

RTOL = 1e-12  # the ports' agreement requirement; ulp-level differences only, see the module docstring

# Small grids keep the pure-Python ports fast (whole module < 10 s).
SMALL = {
    "silo2d": dict(n_cells=6, height_m=3.0),
    "silo3d": dict(n_cells=6, height_m=3.0),
    "wedge2d": dict(n_cells=6, apex_cutoff=0.05),
    "cone3d": dict(n_cells=6, apex_cutoff=0.05),
    "rathole3d": dict(n_cells=6, cohesion_Pa=2000.0, rathole_half_angle_deg=5.0),
    "insert3d": dict(n_cells=6),
}
# Variants: cohesion and surcharge (T enters the top row and every output), a rough wall
# (phi_w = phi: the Delta = 90 deg branch) with a J override, a smooth wall (phi_w = 0: flat
# arcs in the silo), for hoppers an outlet with uniform spacing, for the rat hole its diameter
# form and a given n_arcs.
VARIANTS = {
    "plain": {},
    "cohesive": dict(cohesion_Pa=800.0, surcharge_Pa=2500.0, rho_kg_m3=1400.0),
    "rough_J": dict(phi_w_deg=30.0, J=2.5),
    "smooth": dict(phi_w_deg=0.0),
}
CASE_VARIANTS = {
    "silo2d": VARIANTS, "silo3d": VARIANTS,
    "wedge2d": dict(VARIANTS, outlet_uniform=dict(outlet_half_width_m=0.25, spacing="uniform")),
    "cone3d": dict(VARIANTS, outlet_uniform=dict(outlet_half_width_m=0.25, spacing="uniform")),
    "rathole3d": {
        "plain": {},
        "cohesive": dict(cohesion_Pa=800.0, surcharge_Pa=2500.0, rho_kg_m3=1400.0),
        "smooth_J": dict(phi_w_deg=0.0, J=2.5),
        "diameter": dict(rathole_half_angle_deg=None, rathole_top_diameter_m=1.0, alpha_deg=25.0),
        "given_n_arcs": dict(n_arcs=80),
    },
    "insert3d": {
        "plain": {},
        "cohesive": dict(cohesion_Pa=800.0, surcharge_Pa=2500.0, rho_kg_m3=1400.0),
        "insert_friction_J": dict(phi_wi_deg=25.0, J=2.5),
        "smooth_insert_cohesive": dict(phi_wi_deg=0.0, cohesion_Pa=500.0),
        "small_insert": dict(insert_base_radius_m=0.05),  # the family ends in the apex zone
        "given_n_arcs": dict(n_arcs=100),
    },
}
ANNULAR = ("rathole3d", "insert3d")
#: States each program has (the rat hole: active only, as psarc.cases.rathole3d).
STATES = {case: ("passive", "active") for case in PROMPTS}
STATES["rathole3d"] = ("active",)


def cases_and_variants():
    for case in PROMPTS:
        for name, extra in CASE_VARIANTS[case].items():
            for state in STATES[case]:
                yield pytest.param(case, state, extra, id=f"{case}-{state}-{name}")


def _core_march(case, scene):
    """psarc's explicit march of the scene: ``sigma, wall_flux, A, B, W, dr``."""
    if case == "insert3d":
        from psarc.solve import march_annular

        sigma, wall_flux, insert_flux, A, B, W, dr = march_annular(scene)
        return sigma, wall_flux - insert_flux, A, B, W, dr  # the program's WFLX: both faces
    if case == "rathole3d":
        from psarc.solve import march_annular
        from psarc.cases.rathole3d import free_surface_stress

        sigma, wall_flux, _, A, B, W, dr = march_annular(scene, free_surface_stress(scene))
        return sigma, wall_flux, A, B, W, dr
    return march_scene(scene)


def _both(case, state, extra):
    params = dict(SMALL[case], state=state, **extra)
    answers = format_answers(case, **params)
    text, V = port(case).run(answers)
    res = psarc.solve(case, method="explicit", **parse_answers(case, answers))
    return text, V, res, parse_answers(case, answers)


def _rows(arr2d, lo):
    """QBasic 2D list (rows 0.., columns lo..) as an ndarray."""
    return np.array([row[lo:] for row in arr2d])


@pytest.mark.parametrize("case, state, extra", list(cases_and_variants()))
def test_port_equals_explicit_march(case, state, extra):
    text, V, res, params = _both(case, state, extra)
    scene = build_scene(case, **params)
    sigma, wall_flux, A, B, W, dr = _core_march(case, scene)
    # Same grid: arcs and faces.
    assert V.NA == dr.size == res.meta["n_arcs"]
    assert_allclose(np.array(V.TL if case in ANNULAR else V.R), scene.r, rtol=RTOL)
    assert_allclose(np.array(V.EF), scene.eta_faces, rtol=0, atol=0)  # linspace, exactly
    # Same coefficients (atol for the exact zeros at the crown and for cancellations near it).
    assert_allclose(_rows(V.A, 1), A, rtol=RTOL)
    assert_allclose(_rows(V.BF, 0), B, rtol=RTOL, atol=RTOL * np.abs(B).max())
    # W: the annular cell volumes are first moments of small quadrilaterals from absolute
    # co-ordinates (psarc.annular._polygon_moment, a shoelace sum): its terms are of size
    # 2 z^2 |x| / 6, far above the cell's moment near the outlet, so round-off is an ulp of the
    # terms, not of W. Allowed: 1e-12 relative, or 16 ulp of the terms (measured: below 1 ulp).
    W_port = _rows(V.W, 1)
    tol = RTOL * np.abs(W)
    if case in ANNULAR:
        Z, X = np.array(V.ZFA), np.array(V.XFA)
        terms = V.GAM * 4 * 2 * np.maximum(Z[:-1, 1:], Z[:-1, :-1]) ** 2 * np.abs(X[:-1, 1:]) / 6
        tol = np.maximum(tol, 16 * np.finfo(float).eps * terms)
    excess = np.abs(W_port - W) / tol
    assert excess.max() <= 1.0, f"W differs beyond tolerance at {np.unravel_index(excess.argmax(), W.shape)}"
    # Same stresses, raw (before printing), every cell of every arc.
    assert_allclose(_rows(V.SIG, 1), sigma, rtol=RTOL)
    assert_allclose(np.array(V.WFLX), wall_flux, rtol=RTOL, atol=RTOL * np.abs(wall_flux).max())
    assert V.NUMAX == pytest.approx(res.meta["max_courant"], rel=RTOL)
    # The printed output file, read back, equals the wall and field tables.
    out = read_output(text)
    # Normal stresses are computed as effective stresses s' and printed as s = s' - T: with
    # cohesion a real stress near zero has lost the relative accuracy of s' to that
    # subtraction, so they are compared as s + T (identical to s when T = 0).
    T = scene.T
    for col in ("sigma_w_Pa", "sigma_R_axis_Pa", "sigma_R_Pa", "sigma_theta_Pa"):
        assert_allclose(out.wall[col] + T, res.wall[col] + T, rtol=RTOL, err_msg=col)
    for col in ("tau_w_Pa", "vertical_force_N", "r_m"):
        assert_allclose(out.wall[col], res.wall[col], rtol=RTOL, err_msg=col)
    for col in ("x_m", "z_m"):
        assert_allclose(out.wall[col], res.wall[col], rtol=RTOL, atol=RTOL * res.wall[col].abs().max())
    assert (out.wall["arc"].to_numpy() == res.wall["arc"].to_numpy()).all()
    assert (out.field[["arc", "cell"]].to_numpy() == res.field[["arc", "cell"]].to_numpy()).all()
    assert_allclose(out.field["eta"], res.field["eta"], rtol=RTOL)
    for col in ("sigma_R_Pa", "sigma_theta_Pa"):
        assert_allclose(out.field[col] + T, res.field[col] + T, rtol=RTOL, err_msg=col)
    for col in ("theta_rad", "z_m", "x_m"):
        ref = res.field[col]
        assert_allclose(out.field[col], ref, rtol=RTOL, atol=RTOL * max(ref.abs().max(), 1e-300),
                        err_msg=col)
    # Header: the inputs as read and the derived constants.
    assert out.inputs["state"] == state
    assert out.derived["J"] == pytest.approx(scene.J, rel=RTOL)
    assert out.derived["beta_rad"] == pytest.approx(scene.beta, rel=RTOL, abs=1e-300)
    assert out.derived["T_Pa"] == pytest.approx(scene.T, rel=RTOL)
    if case in ANNULAR:
        assert_allclose(out.wall["t_m"], res.wall["t_m"], rtol=RTOL)
        assert_allclose(out.field["t_m"], res.field["t_m"], rtol=RTOL)


@pytest.mark.parametrize("case", [c for c in PROMPTS if c != "insert3d"])
def test_automatic_and_explicit_n_arcs_give_the_same_march(case):
    """n_arcs = 0 (automatic) and the same number given explicitly: identical output.

    Not insert3d: there a given number is shared among the arc pieces in proportion to their
    automatic counts, while the automatic grid takes the plain cone's grid on the axis piece
    (psarc.annular.family_grid), so the two grids differ by design."""
    auto = run(case, format_answers(case, **SMALL[case]))
    n = int(read_output(auto).derived["n_arcs"])
    given = read_output(run(case, format_answers(case, **SMALL[case], n_arcs=n)))
    assert given.inputs["n_arcs"] == n and read_output(auto).inputs["n_arcs"] == 0
    assert given.wall.equals(read_output(auto).wall) and given.field.equals(read_output(auto).field)


@pytest.mark.parametrize("case", tuple(PROMPTS))
def test_output_file_layout(case, tmp_path):
    """One wall line per arc, one field line per arc and cell, CRLF line ends and D exponents
    (as QB64 writes the file), fixed widths."""
    out_path = tmp_path / f"{case}.out"
    text = run(case, format_answers(case, **SMALL[case]), out_path=out_path)
    data_bytes = out_path.read_bytes()
    assert data_bytes == text.encode("ascii") and data_bytes.endswith(b"\r\n")
    assert data_bytes.count(b"\n") == data_bytes.count(b"\r\n") == len(text.splitlines())
    assert b"E+" not in data_bytes and b"E-" not in data_bytes and b"D+" in data_bytes
    lines = text.splitlines()
    assert lines[0].startswith(f"# psarc legacy QB64 program {case}.bas")
    out = read_output(text)
    n_arcs = int(out.derived["n_arcs"])
    assert len(out.wall) == n_arcs + 1 and len(out.field) == (n_arcs + 1) * SMALL[case]["n_cells"]
    data = [ln for ln in lines if not ln.startswith("#")]
    wall_width = 8 + (out.wall.shape[1] - 1) * 22  # FI$ for the arc, F$ for each number
    field_width = 2 * 8 + (out.field.shape[1] - 2) * 22
    assert {len(ln) for ln in data} == {wall_width, field_width}
    # The inputs echoed are the answers, in prompt order.
    assert list(out.inputs) == [name for name, _ in PROMPTS[case]]


def test_answers_past_the_end_stop_the_program():
    answers = format_answers("silo2d").splitlines()[:-2]
    with pytest.raises(AnswersExhausted, match=r"^ANSWERS ERROR: the answers file ends before "
                       r"answer 11 \(CELLS ACROSS EACH ARC N \(-\)\?\)$") as exc:
        run("silo2d", answers)
    assert exc.value.exit_code == 1


# Every BADINPUT of the programs (the program prints "INPUT ERROR: ..." and exits with 2).
BAD = [
    ("silo2d", dict(state="sideways"), None, "state must be 1"),
    ("silo2d", dict(phi_w_deg=35.0), None, "phi_w_deg must be in"),
    ("silo3d", dict(phi_deg=95.0), None, "phi_deg must be in"),
    ("silo2d", dict(rho_kg_m3=-1.0), None, "rho_kg_m3 must be positive"),
    ("silo2d", dict(cohesion_Pa=-5.0), None, "cohesion_Pa must not be negative"),
    ("silo2d", dict(cohesion_Pa=5.0, phi_deg=0.0, phi_w_deg=0.0), None, "needs phi_deg > 0"),
    ("silo2d", dict(J=0.5), None, "J must be 0"),
    ("silo2d", dict(g=0.0), None, "g must be positive"),
    ("silo2d", dict(half_width_m=0.0), None, "half_width_m must be positive"),
    ("silo3d", dict(height_m=-2.0), None, "height_m must be positive"),
    ("silo2d", dict(surcharge_Pa=-1.0), None, "surcharge_Pa must not be negative"),
    ("silo2d", {}, ("n_cells", "2.5"), "n_cells must be a whole number"),
    ("silo2d", {}, ("n_arcs", "-3"), "n_arcs must be 0"),
    ("silo2d", dict(n_arcs=3), None, "n_arcs makes the explicit march unstable"),
    ("wedge2d", dict(spacing="spiral"), None, "spacing must be 1"),
    ("wedge2d", dict(alpha_deg=90.0), None, "alpha_deg must be in"),
    ("cone3d", dict(apex_cutoff=1.0), None, "apex_cutoff must be in"),
    ("cone3d", dict(outlet_half_width_m=-0.1), None, "outlet_half_width_m must not be negative"),
    ("cone3d", dict(outlet_half_width_m=5.0), None, "outlet_half_width_m must be below"),
    ("wedge2d", dict(alpha_deg=70.0, phi_deg=50.0, phi_w_deg=40.0), None, "must be below 90 deg"),
    ("cone3d", dict(n_arcs=5), None, "n_arcs makes the explicit march unstable"),
    ("rathole3d", dict(state="passive"), None, "state must be 2 \\(active\\) for a rat hole"),
    ("rathole3d", dict(cohesion_Pa=0.0), None, "cohesion_Pa > 0 is required for a rat hole"),
    ("rathole3d", dict(rathole_top_diameter_m=1.0), None, "give exactly one of"),
    ("rathole3d", dict(rathole_half_angle_deg=None), None, "give exactly one of"),
    ("rathole3d", dict(rathole_half_angle_deg=None, rathole_top_diameter_m=0.1), None,
     "must lie between the outlet and the hopper top diameters"),
    ("rathole3d", dict(rathole_half_angle_deg=10.0), None, "no concave-down arc from the rat hole"),
    ("rathole3d", dict(rathole_half_angle_deg=25.0), None, "rat-hole half-angle must be in"),
    ("rathole3d", dict(outlet_half_width_m=0.0), None, "outlet_half_width_m must be positive"),
    ("rathole3d", dict(outlet_half_width_m=2.0), None, "outlet_half_width_m must be below the top"),
    ("rathole3d", dict(alpha_deg=10.0, phi_w_deg=25.0), None, "needs concave-down arcs"),
    ("rathole3d", dict(n_arcs=3), None, "n_arcs makes the explicit march unstable"),
    ("insert3d", dict(phi_wi_deg=35.0), None, "phi_wi_deg must be in"),
    ("insert3d", dict(insert_half_angle_deg=0.0), None, "insert_half_angle_deg must be in"),
    ("insert3d", dict(insert_base_radius_m=0.0), None, "insert_base_radius_m must be positive"),
    ("insert3d", dict(insert_apex_height_m=3.5), None, "insert_apex_height_m must be below"),
    ("insert3d", dict(insert_base_radius_m=2.0), None, "the insert base edge must lie inside"),
    ("insert3d", dict(insert_half_angle_deg=75.0), None, "insert contact angle must be in"),
    ("insert3d", dict(alpha_deg=70.0, phi_deg=50.0, phi_w_deg=40.0), None, "needs concave-down arcs"),
    ("insert3d", dict(n_arcs=2), None, "n_arcs must be at least the number of arc pieces"),
    ("insert3d", dict(n_arcs=20), None, "n_arcs makes the explicit march unstable"),
]


@pytest.mark.parametrize("case, params, raw, match", BAD)
def test_bad_inputs_stop_with_the_programs_message(case, params, raw, match):
    """Each refusal of the program (BADINPUT); psarc refuses the same inputs (ValueError)."""
    words = {k: v for k, v in params.items() if k in ("state", "spacing")}
    numbers = {k: v for k, v in params.items() if k not in words}
    lines = format_answers(case, **dict(SMALL[case], **numbers)).splitlines()
    for name, word in words.items():
        lines[[n for n, _ in PROMPTS[case]].index(name)] = word
    if raw is not None:
        lines[[n for n, _ in PROMPTS[case]].index(raw[0])] = raw[1]
    with pytest.raises(LegacyInputError, match=match):
        run(case, lines)
    if raw is None and "state" not in words or case == "rathole3d":
        with pytest.raises(ValueError):
            psarc.solve(case, **dict(parse_answers(case, format_answers(case, **dict(SMALL[case], **numbers))),
                                     **words))


def test_unstable_n_arcs_message_gives_the_limit_psarc_gives():
    """The program's refusal names the same minimum n_arcs as psarc.scene.arc_grid."""
    with pytest.raises(ValueError, match=r"use n_arcs >= (\d+)") as ours:
        run("silo2d", format_answers("silo2d", n_cells=6, height_m=3.0, n_arcs=3))
    with pytest.raises(ValueError, match=r"use n_arcs >= (\d+)") as core:
        psarc.solve("silo2d", n_cells=6, height_m=3.0, n_arcs=3)
    assert (re.search(r">= ?(\d+)", str(ours.value)).group(1)
            == re.search(r">= ?(\d+)", str(core.value)).group(1))


def test_unknown_case():
    with pytest.raises(ValueError, match="unknown legacy case 'hopper9'; valid: silo2d"):
        port("hopper9")


@pytest.mark.slow
@pytest.mark.parametrize("name", ["silo2d", "wedge2d", "silo3d", "cone3d", "cone3d_app6",
                                  "cone3d_app7", "rathole3d", "insert3d"])
def test_built_in_examples(name):
    """The answers files shipped in legacy_qb64/inputs/: port == psarc, default grids.

    rathole3d and insert3d at their default 40 cells: 1e-10, not 1e-12. Their cell volumes
    (psarc.annular.AnnularFamily.cell_volume) are shoelace moments of thin quadrilaterals in
    absolute co-ordinates; the cancellation turns ulp differences of the arc points (LAPACK
    against the program's Gaussian elimination, numpy's vectorised power against libm's) into
    up to ~1e-9 relative in the thinnest cells, and 3.6e-12 (rathole3d) and 1.2e-12
    (insert3d) in the stresses (measured); on the 6-cell grids of
    test_port_equals_explicit_march they stay below 2e-13.
    """
    from psarc.legacy._qbasic import BAS_DIR

    case = name.split("_")[0]
    rtol = 1e-10 if case in ANNULAR else RTOL
    path = BAS_DIR / "inputs" / f"{name}.txt"
    out = read_output(run(case, path))
    res = psarc.solve(case, method="explicit", **parse_answers(case, path))
    T = res.scene.T  # normal stresses compared as effective stresses, see above
    for col in ("sigma_w_Pa", "sigma_R_axis_Pa"):
        assert_allclose(out.wall[col] + T, res.wall[col] + T, rtol=rtol, err_msg=col)
    assert_allclose(out.wall["tau_w_Pa"], res.wall["tau_w_Pa"], rtol=rtol)
    assert_allclose(out.field["sigma_R_Pa"] + T, res.field["sigma_R_Pa"] + T, rtol=rtol)
