"""The spectral solver: exponential convergence in the number of modes, exact limits, round-off
behaviour of the split (particular + homogeneous) march and its fall-back, and agreement of
the block-power march with step-by-step exponentials (docs/numerics.md sections 2, 3 and 5)."""
import math

import numpy as np
import pytest
from scipy.linalg import expm

import psarc
from psarc.similarity import apex_exponent, apex_f0
from psarc.solvers import chebyshev, spectral

CENTRED = ["silo2d", "wedge2d", "silo3d", "cone3d"]


def wall_at(scene, m):
    return chebyshev.interpolate_even(spectral.solve_nodes(scene, m), m, np.array([1.0, 0.0]))


@pytest.mark.parametrize("case", CENTRED)
def test_spectral_convergence_is_exponential(case):
    """Error of the wall and axis stress against a 32-mode solution on the same arcs falls by at
    least ~0.8 decades per mode between 4 and 8 modes (measured: 1.1 to 1.7 decades per mode,
    docs/numerics.md section 3) and is at round-off (< 1e-12 of the largest stress) by 12 modes."""
    sc = psarc.build_scene(case, n_cells=8)
    ref = wall_at(sc, 32)
    scale = np.max(np.abs(ref), axis=0)
    err = {m: float(np.max(np.abs(wall_at(sc, m) - ref) / scale)) for m in (4, 8, 12)}
    assert err[8] < err[4] * 10 ** (-0.8 * 4)
    assert err[12] < 1e-12


@pytest.mark.parametrize("case", CENTRED)
@pytest.mark.parametrize("state", ["passive", "active"])
def test_error_estimate_reaches_round_off(case, state):
    """The default 24/36-mode estimate is at round-off on the default inputs (it stalled at ~1e-8
    before the homogeneous part was marched on its own: docs/numerics.md section 3). 1e-12 leaves
    two decades above the measured 4e-15 to 8e-14."""
    res = psarc.solve(case, method="accurate", state=state, n_cells=8)
    assert res.meta["error_estimate"] < 1e-12


def test_split_march_matches_augmented_exponential():
    """The particular + homogeneous march equals the augmented exponential applied from the top
    to each arc (the former implementation) where that one is accurate: a short silo of 12
    steps, where round-off has no room to grow (agreement to 1e-12 relative)."""
    sc = psarc.build_scene("silo2d", height_m=0.5, n_cells=8)
    m = 12
    M, q, g = spectral.semi_discrete_system(sc.family, sc.k_ratio, sc.gamma, m)
    aug = np.zeros((m + 1, m + 1))
    aug[:m, :m], aug[:m, m], aug[m, m] = M, q, g
    tau = spectral.march_variable(sc.family, sc.r)
    y0 = np.concatenate([np.full(m, sc.sigma_top_eff), [1.0]])
    old = np.array([(expm(aug * (t - tau[0])) @ y0)[:m] for t in tau])
    new = spectral.solve_nodes(sc, m)
    np.testing.assert_allclose(new, old, rtol=0, atol=1e-12 * np.max(np.abs(old)))


@pytest.mark.parametrize("case", ["silo3d", "cone3d"])
def test_block_powers_match_step_by_step(case):
    """The vectorised block-power march equals one exponential per step marched in turn (the
    general path, forced here by perturbing one arc), to 1e-12 of the largest stress."""
    sc = psarc.build_scene(case, n_cells=6)
    m = 10
    M, _, _ = spectral.semi_discrete_system(sc.family, sc.k_ratio, sc.gamma, m)
    tau = spectral.march_variable(sc.family, sc.r)
    u0 = np.linspace(1.0, 2.0, m)
    fast = spectral._homogeneous_march(M, tau, u0)
    slow = [u0]
    for d in np.diff(tau):
        slow.append(expm(M * d) @ slow[-1])
    np.testing.assert_allclose(fast, np.array(slow), rtol=0, atol=1e-12)
    # Non-uniform steps take the general path and still agree with the exact exponential.
    bent = tau.copy()
    bent[1] = tau[0] + 0.5 * (tau[1] - tau[0])
    out = spectral._homogeneous_march(M, bent, u0)
    np.testing.assert_allclose(out[1], expm(M * (bent[1] - bent[0])) @ u0, rtol=1e-12)
    np.testing.assert_allclose(out[-1], slow[-1], rtol=0, atol=1e-12)


def test_nearly_frictionless_wall_uses_augmented_path_without_cancellation():
    """phi_w = 1e-7 deg: the deep-silo state rho g b / tan(phi_w) ~ 6e12 Pa is never approached,
    so splitting it off would cancel ~8 digits (estimate was 5e-8 before the fall-back). The
    result is the hydrostatic column to 1e-9 (the wall support is O(phi_w) ~ 2e-9 relative) and
    the estimate is at round-off."""
    res = psarc.solve("silo3d", method="accurate", phi_w_deg=1e-7, state="active", n_cells=8)
    assert res.meta["error_estimate"] < 1e-12
    sc = res.scene
    sigma_R_base = res.wall["sigma_R_Pa"].iloc[-1]
    np.testing.assert_allclose(sigma_R_base, sc.gamma * sc.r[0], rtol=1e-8)


@pytest.mark.parametrize("case", ["silo2d", "silo3d"])
def test_deep_silo_limit_exact(case):
    """docs/theory.md 7.1: sigma_w -> rho g b / tan(phi_w) (2D), half that (3D).
    Passive state, H/b = 40: the decay length is below b, so the approach is complete to
    round-off (measured 2e-15 at H/b = 100, docs/numerics.md section 5); 1e-12."""
    res = psarc.solve(case, method="accurate", height_m=40.0, half_width_m=1.0, phi_deg=30.0,
                      phi_w_deg=20.0, rho_kg_m3=1000.0, n_cells=8)
    exact = 1000.0 * 9.81 / math.tan(math.radians(20.0)) / (2.0 if case == "silo3d" else 1.0)
    assert res.wall["sigma_w_Pa"].iloc[-1] == pytest.approx(exact, rel=1e-12)


@pytest.mark.parametrize("case", ["wedge2d", "cone3d"])
def test_apex_similarity_exact(case):
    """docs/theory.md 7.2: sigma_R(axis) -> rho g r f0 at the apex. At r/r_top =
    1e-6 the top condition is remembered like (r/r_top)^(lambda-1) < 1e-20, so the spectral
    value must equal f0 to round-off (measured 5e-15 to 8e-15); 1e-12."""
    p = dict(state="passive", alpha_deg=20.0, phi_deg=30.0, phi_w_deg=20.0, apex_cutoff=1e-6,
             n_cells=8)
    res = psarc.solve(case, method="accurate", **p)
    sc = res.scene
    lam = apex_exponent(sc.family.alpha, sc.beta, sc.J, sc.family.axisymmetric)
    assert 1e-6 ** (lam - 1.0) < 1e-20
    f0 = apex_f0(sc.family.alpha, sc.beta, sc.J, sc.family.axisymmetric)
    r = res.wall["r_m"].iloc[-1]
    assert res.wall["sigma_R_axis_Pa"].iloc[-1] / (sc.gamma * r) == pytest.approx(f0, rel=1e-12)


def test_given_top_values_at_nodes():
    """solve_nodes(sigma_top=...) with the uniform value reproduces the default exactly, and is
    linear in the top data (superposition of the top condition and the weight)."""
    sc = psarc.build_scene("cone3d", n_cells=6, surcharge_Pa=700.0)
    m = 10
    base = spectral.solve_nodes(sc, m)
    np.testing.assert_array_equal(spectral.solve_nodes(sc, m, np.full(m, 700.0)), base)
    bump = np.linspace(0.0, 300.0, m)
    lin = spectral.solve_nodes(sc, m, 700.0 + bump) - base
    zero_weight = spectral.solve_nodes(sc, m, bump) - spectral.solve_nodes(sc, m, np.zeros(m))
    np.testing.assert_allclose(lin, zero_weight, rtol=0, atol=1e-9 * np.max(np.abs(base)))


def test_n_modes_below_four_refused():
    sc = psarc.build_scene("silo2d", n_cells=4)
    with pytest.raises(ValueError, match="n_modes must be at least 4, got 3"):
        spectral.solve_accurate(sc, n_modes=3)


def svd_decision(shifted):
    cond = np.linalg.cond(shifted)
    return bool(np.isfinite(cond) and cond <= spectral._SPLIT_COND_MAX)


def test_split_test_is_the_condition_number_decision():
    """The split march's test (the condition number of ``g I - M`` at most 1e10, bounded by the
    Frobenius norms of the matrix and its inverse where that settles it) decides as the SVD's
    condition number on the collocation systems of both states at 8 to 60 modes (conditioned
    from 1e3 to beyond 1e19, where only the SVD decides), a singular system (a silo with a
    smooth wall), matrices of known condition numbers on both sides of the limit and one whose
    inverse overflows."""
    decisions = set()
    for case in CENTRED:
        for state in ("passive", "active"):
            for phi_w in (0.0, 20.0):
                sc = psarc.build_scene(case, state=state, phi_deg=50.0, phi_w_deg=phi_w,
                                       n_cells=8)
                for m in (8, 24, 36, 60):
                    M, _, g = spectral.semi_discrete_system(sc.family, sc.k_ratio, sc.gamma, m)
                    shifted = g * np.eye(m) - M
                    want = svd_decision(shifted)
                    assert spectral.split_is_conditioned(shifted) == want, (case, state, m)
                    decisions.add(want)
    assert decisions == {True, False}
    rng = np.random.default_rng(3)
    U, _ = np.linalg.qr(rng.standard_normal((12, 12)))
    V, _ = np.linalg.qr(rng.standard_normal((12, 12)))
    for cond in (1e3, 9e9, 1.1e10, 1e13):   # singular values from 1 down to 1/cond
        A = U @ np.diag(np.geomspace(1.0, 1.0 / cond, 12)) @ V.T
        assert spectral.split_is_conditioned(A) == svd_decision(A) == (cond < 1e10), cond
    with np.errstate(all="raise"):   # an inverse beyond double range is no error
        assert not spectral.split_is_conditioned(np.diag([1.0, 1e-300]))


def test_split_test_needs_no_svd_on_the_default_systems(monkeypatch):
    """On the default designs' systems (condition numbers 1e3 to 1e4) the norm bound settles
    the split test: the SVD is not computed."""
    def no_svd(*args, **kwargs):
        raise AssertionError("the SVD was computed")

    systems = []
    for case in CENTRED:
        sc = psarc.build_scene(case, n_cells=8)
        for m in (24, 36):
            M, _, g = spectral.semi_discrete_system(sc.family, sc.k_ratio, sc.gamma, m)
            systems.append(g * np.eye(m) - M)
    monkeypatch.setattr(np.linalg, "cond", no_svd)
    assert all(spectral.split_is_conditioned(s) for s in systems)


def test_barycentric_is_exact_for_polynomials_and_at_nodes():
    """The barycentric interpolant on 12 Lobatto points reproduces a degree-11 polynomial to
    round-off between the nodes, returns the node values exactly at the nodes (mixed with other
    points in one call), and several value rows at once equal the rows one by one to round-off."""
    x, w = chebyshev.second_kind(12, 0.5, 2.0)
    poly = np.polynomial.Polynomial(np.linspace(1.0, -1.0, 12))
    between = np.linspace(0.5, 2.0, 37)
    assert np.max(np.abs(chebyshev.barycentric(poly(x), x, w, between) - poly(between))) < 1e-12
    mixed = np.concatenate([between[1:4], x[[0, 5, 11]]])
    got = chebyshev.barycentric(poly(x), x, w, mixed)
    assert np.array_equal(got[3:], poly(x)[[0, 5, 11]])
    rows = np.vstack([poly(x), np.sin(x)])
    both = chebyshev.barycentric(rows, x, w, mixed)
    one = chebyshev.barycentric(np.sin(x), x, w, mixed)
    assert np.max(np.abs(both[1] - one)) < 1e-15
    assert np.array_equal(both[1, 3:], one[3:])


@pytest.mark.parametrize("case", CENTRED)
def test_the_estimate_takes_the_coarse_wall_from_the_projected_march(case):
    """solve_accurate's coarser wall comes from the march projected on the wall and the axis
    (spectral_wall_axis): it equals the coarser node values interpolated at the wall to
    round-off (3e-15 of the largest wall stress measured on cone3d; asserted 1e-14), so the
    error estimate moves by round-off alone (its difference from the estimate of the whole
    coarser state at most 1e-14, the estimate being relative to the same scale)."""
    sc = psarc.build_scene(case, n_cells=8)
    m1, m2 = 24, 36
    nodes_wall = chebyshev.interpolate_even(spectral.solve_nodes(sc, m1), m1, [1.0])[:, 0]
    projected = spectral.spectral_wall_axis(sc, m1, want_last=False)[0]
    scale = np.max(np.abs(nodes_wall))
    np.testing.assert_allclose(projected, nodes_wall, rtol=0, atol=1e-14 * scale)
    sol = spectral.solve_accurate(sc)
    whole = float(np.max(np.abs(sol["wall"] - nodes_wall)) / np.max(np.abs(sol["wall"])))
    assert sol["n_modes"] == m2 and abs(sol["error_estimate"] - whole) <= 1e-14


@pytest.mark.parametrize("case", ["silo3d", "cone3d", "wedge2d"])
def test_the_offset_correction_is_formed_on_the_offset_arcs_alone(case):
    """The first-order correction eps_i M u_i of the block-power march is formed where the
    arc's offset eps_i from the uniform position is not 0 (elsewhere it is 0): the march equals
    the correction formed on every arc, to round-off of the largest state (1e-15)."""
    sc = psarc.build_scene(case)
    m = 24
    M, _, _ = spectral.semi_discrete_system(sc.family, sc.k_ratio, sc.gamma, m)
    tau = spectral.march_variable(sc.family, sc.r)
    n = tau.size
    h = (tau[-1] - tau[0]) / (n - 1)
    eps = (tau - tau[0]) - h * np.arange(n)
    assert 0 < np.count_nonzero(eps) < n        # both kinds of arcs are present
    u0 = np.linspace(1.0, 2.0, m)
    u = spectral._powers_applied(expm(M * h), u0, n)
    every = u + eps[:, None] * (u @ M.T)
    out = spectral._homogeneous_march(M, tau, u0)
    np.testing.assert_allclose(out, every, rtol=0, atol=1e-15 * np.max(np.abs(every)))
