"""The batched Newton-Raphson of the annular arcs equals the scalar one, and the closed forms of
the family's arcs equal both (psarc.annular_arcs)."""
import dataclasses

import numpy as np
import pytest

import psarc
from psarc.annular_arcs import arc_parameters, solve_arc, solve_arcs


@pytest.mark.parametrize("case,kw", [
    ("insert3d", dict()),
    ("insert3d", dict(state="active")),
    ("insert3d", dict(insert_half_angle_deg=20.0, insert_base_radius_m=0.25)),
    ("rathole3d", dict(cohesion_Pa=2000.0, rathole_half_angle_deg=5.0)),
])
def test_batched_arcs_equal_scalar_arcs(case, kw):
    # Same guesses and stopping rule; the only difference is numpy's vectorised sin/cos against
    # math's, so the converged arcs agree to a few ulps (1e-13 relative, lengths to the piece's
    # size; angles absolute).
    fam = psarc.build_scene(case, n_cells=6, **kw).family
    for piece in fam.pieces:
        ts = np.linspace(piece.t_lo, piece.t_hi, 9)
        if piece is fam.pieces[-1]:
            ts = ts[1:]  # the last piece may end on a degenerate arc (apex/outlet)
        u, du = solve_arcs(ts, piece, fam.alpha, fam.theta_w, s=fam.s)
        for t, ub, dub in zip(ts, u, du, strict=True):
            us, dus, _ = solve_arc(float(t), piece, fam.alpha, fam.theta_w, s=fam.s)
            scale = max(abs(float(t)), 1.0)
            np.testing.assert_allclose(ub[:2], us[:2], rtol=1e-13, atol=1e-13 * scale)
            assert abs(ub[2] - us[2]) <= 1e-13
            np.testing.assert_allclose(dub, dus, rtol=1e-11, atol=1e-11)


@pytest.mark.parametrize("case,kw", [
    ("insert3d", dict()),
    ("insert3d", dict(state="active")),
    ("insert3d", dict(insert_half_angle_deg=20.0, insert_base_radius_m=0.25)),
    ("insert3d", dict(phi_wi_deg=27.0, state="active")),
    ("rathole3d", dict(cohesion_Pa=2000.0, rathole_half_angle_deg=5.0)),
])
def test_closed_form_arcs_equal_newton_raphson(case, kw):
    # The family's arcs (closed forms I-3c, I-3d) against the Newton-Raphson of the contact
    # conditions: the same arcs to round-off (lengths to the arc's radius, angles absolute;
    # the t-derivatives to the piece's largest).
    fam = psarc.build_scene(case, n_cells=6, **kw).family
    for piece in fam.pieces:
        ts = np.linspace(piece.t_lo, piece.t_hi, 33)
        if piece is fam.pieces[-1]:
            ts = ts[1:]
        p, dp = arc_parameters(ts, piece, fam.alpha, fam.theta_w, s=fam.s)
        u, du = solve_arcs(ts, piece, fam.alpha, fam.theta_w, s=fam.s)
        R = u[:, 1]
        np.testing.assert_allclose(p[:, 2], R, rtol=1e-13)
        assert np.max(np.abs(p[:, 3] - u[:, 2])) <= 1e-14
        n_w = np.array([np.sin(fam.theta_w), fam.s * np.cos(fam.theta_w)])
        w = piece.wall_label(ts)[:, None] * np.array([np.sin(fam.alpha), np.cos(fam.alpha)])
        assert np.max(np.abs(p[:, :2] - (w - R[:, None] * n_w)) / R[:, None]) <= 1e-13
        assert np.max(np.abs(dp[:, 2:] - du[:, 1:])) <= 1e-13 * np.max(np.abs(du[:, 1:]))


def test_closed_form_arcs_refuse_as_newton_raphson():
    fam = psarc.build_scene("insert3d", n_cells=6).family
    ins = fam.pieces[-1]
    # a line far below the wall contact: the arc would need a negative radius
    low = dataclasses.replace(ins, origin=(0.0, 1.5), direction=(0.5, -np.sqrt(0.75)))
    # a line parallel to n(theta_w) - n(theta_c): the contact conditions are singular
    dn = np.array([np.sin(fam.theta_w) - np.sin(ins.theta_c),
                   np.cos(fam.theta_w) - np.cos(ins.theta_c)])
    par = dataclasses.replace(ins, direction=tuple(dn / np.linalg.norm(dn)))
    ts = np.array([0.1, 0.2])
    for piece, match in ((low, "no annulus arc with label t=0.1 m"),
                         (par, "no arc with label t=0.1 m on the insert: the contact "
                               "conditions are singular")):
        for solve in (arc_parameters, solve_arcs):
            with pytest.raises(ValueError, match=match):
                solve(ts, piece, fam.alpha, fam.theta_w)


@pytest.mark.parametrize("case,kw", [
    ("insert3d", dict()),
    ("rathole3d", dict(cohesion_Pa=2000.0, rathole_half_angle_deg=5.0)),
])
def test_grid_evaluations_equal_the_arc_by_arc_ones(case, kw):
    # The coefficients of a whole grid (one evaluation of the angles; each arc's segments once in
    # the cell volumes of consecutive steps) are those of the arcs one at a time, to the bit.
    sc = psarc.build_scene(case, n_cells=8, **kw)
    fam, r, ef, k = sc.family, sc.r, sc.eta_faces, sc.k_ratio
    A, B = fam.coefficients(r, ef, k)
    np.testing.assert_array_equal(A, fam.projected_area(r, ef))
    np.testing.assert_array_equal(B, fam.flux_coefficient(r, ef, k))
    W = fam.cell_volume(r[1:], r[:-1], ef)
    for i in (0, 1, r.size // 2, r.size - 2):
        np.testing.assert_array_equal(W[i], fam.cell_volume(float(r[i + 1]), float(r[i]), ef))
        np.testing.assert_array_equal(A[i], fam.coefficients(float(r[i]), ef, k)[0])
    assert W.min() > 0.0


@pytest.mark.parametrize("case,kw", [
    ("insert3d", dict()),
    ("insert3d", dict(state="active")),
    ("rathole3d", dict(cohesion_Pa=2000.0, rathole_half_angle_deg=5.0)),
])
def test_angles_once_per_run_of_arcs_are_every_arcs_angles(case, kw):
    # sin and cos of the angles along the arcs are taken once per run of arcs with one inner
    # angle (psarc.annular_arcs._by_runs: a line piece's arcs share theirs): bit for bit what
    # each arc gives on its own, on the scene's grid (pieces of both kinds, runs and single arcs)
    scene = psarc.build_scene(case, **kw)
    fam, t, ef = scene.family, scene.r, scene.eta_faces
    p, _ = fam.arcs(t)
    assert np.unique(p[:, 3]).size < t.size / 2       # the runs are taken
    A, B = fam.coefficients(t, ef, scene.k_ratio)
    z, x = fam.points(t, ef)
    z_eta, x_eta = fam.eta_derivatives(t, ef)
    area = fam.projected_area(t, ef)
    for i in range(0, t.size, max(1, t.size // 40)):
        Ai, Bi = fam.coefficients(t[i], ef, scene.k_ratio)     # one arc: every angle its own
        zi, xi = fam.points(t[i], ef)
        ze, xe = fam.eta_derivatives(t[i], ef)
        for got, one in ((A[i], Ai), (B[i], Bi), (z[i], zi), (x[i], xi), (z_eta[i], ze),
                         (x_eta[i], xe), (area[i], Ai)):
            assert np.array_equal(got.view(np.int64), one.view(np.int64))


def test_courant_integrals_of_all_pieces_at_once_are_each_pieces_own():
    # psarc.grid.courant_integrals samples every piece in one evaluation of the coefficients:
    # bit for bit each piece's psarc.grid.courant_integral (each on a family of its own)
    from psarc.grid import courant_integral, courant_integrals

    def fresh():
        return psarc.build_scene("insert3d", state="active")

    scene = fresh()
    spans = [(p.t_hi, p.t_lo, 0.0) for p in scene.family.pieces]
    together = courant_integrals(fresh().family, spans, scene.eta_faces, scene.k_ratio)
    for span, (samples, cum) in zip(spans, together, strict=True):
        own = courant_integral(fresh().family, *span, scene.eta_faces, scene.k_ratio)
        assert np.array_equal(samples, own[0]) and np.array_equal(cum, own[1])
        assert cum[-1] > 0.0
