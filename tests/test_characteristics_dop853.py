"""The stepper of the method of characteristics (psarc.solvers.dop853.dop853,
docs/theory-insert.md I-11): scipy's DOP853 applied to every characteristic on its own, with a
predictive step factor, and the integration error of the traced stresses against a far tighter
tolerance."""
import numpy as np
import pytest
from scipy.integrate import solve_ivp

import psarc
from psarc.solvers import characteristics as C
from psarc.solvers import tracing
from psarc.solvers.dop853 import dop853

A = np.array([0.5, 2.0, 1.0])
Y0 = np.array([[1.0, 0.3, -0.2], [0.5, 1.0, 2.0], [0.0, 1.0, -1.0]])
ATOL = np.array([1e-9, 1e-9, 1e-6])


def _rhs(tau, y, a):
    return np.stack([a * np.cos(3.0 * tau) * y[1], -a * y[0] * y[2], np.sin(y[0]) + a])


def _make(a, calls):
    def make(idx):
        ai = a[idx]

        def fun(tau, y):
            calls.append(tau.size)
            return _rhs(tau, y, ai)
        return fun
    return make


def _tight(rhs, y0, atol):
    return solve_ivp(rhs, (0.0, 1.0), y0, method="DOP853", rtol=1e-13, atol=atol * 1e-4).y[:, -1]


@pytest.mark.parametrize("i", range(A.size))
def test_one_system_agrees_with_scipys_dop853(i):
    # scipy's tableau, initial step and error norm: on a smooth system the end value meets the
    # tolerance as scipy's does, with no more evaluations
    calls = []
    one = dop853(_make(A[i:i + 1], calls), Y0[:, i:i + 1], 1e-9, ATOL)[:, 0]

    def rhs(t, y):
        return _rhs(t, y[:, None], A[i])[:, 0]
    ref = solve_ivp(rhs, (0.0, 1.0), Y0[:, i], method="DOP853", rtol=1e-9, atol=ATOL)
    tight = _tight(rhs, Y0[:, i], ATOL)
    tol = ATOL + 1e-9 * np.abs(tight)
    assert np.all(np.abs(one - tight) < tol) and np.all(np.abs(ref.y[:, -1] - tight) < tol)
    assert len(calls) <= ref.nfev


@pytest.mark.parametrize("c", [1.1, 1.01, 1.001])
def test_a_step_that_must_shrink_step_by_step_is_predicted(c):
    # towards a singularity at tau = c the error at a fixed step grows from step to step:
    # scipy's controller then fails every other step, the predictive factor (Gustafsson's, as
    # in Hairer's RADAU5) shrinks the step first: at least 30 % fewer evaluations (measured
    # 35-46 %), the same tolerance met
    def rhs_n(tau, y):
        return np.stack([1.0 / (c - tau) + 0.0 * y[0], -y[1] / (c - tau), np.cos(y[0]) * y[1]])

    y0, atol, calls = np.array([0.0, 1.0, 0.5]), np.full(3, 1e-9), []

    def make(idx):
        def fun(tau, y):
            calls.append(tau.size)
            return rhs_n(tau, y)
        return fun
    one = dop853(make, y0[:, None], 1e-9, atol)[:, 0]

    def rhs(t, y):
        return rhs_n(t, y[:, None])[:, 0]
    ref = solve_ivp(rhs, (0.0, 1.0), y0, method="DOP853", rtol=1e-9, atol=atol)
    tight = _tight(rhs, y0, atol)
    assert np.all(np.abs(one - tight) < atol + 1e-9 * np.abs(tight))
    assert len(calls) < 0.7 * ref.nfev


def test_systems_keep_their_own_steps():
    # together, each system ends where it ends alone (its own steps, its own error norm); a
    # finished system is no longer evaluated
    calls = []
    both = dop853(_make(A, calls), Y0, 1e-9, ATOL)
    alone = [dop853(_make(A[i:i + 1], []), Y0[:, i:i + 1], 1e-9, ATOL)[:, 0]
             for i in range(A.size)]
    np.testing.assert_allclose(both, np.stack(alone, axis=1), rtol=1e-12, atol=0)
    assert calls[0] == A.size and calls[-1] < A.size


def test_a_blow_up_is_refused_as_by_scipy():
    msg = solve_ivp(lambda t, y: y * y, (0.0, 1.0), [2.0], method="DOP853", rtol=1e-9,
                    atol=1e-9).message
    with pytest.raises(ValueError, match=f"the characteristic solver failed: {msg}"):
        dop853(lambda idx: (lambda tau, y: y * y), np.array([[2.0]]), 1e-9, np.array([1e-9]))


INSERT = dict(phi_deg=40.0, phi_w_deg=20.0, phi_wi_deg=15.0, alpha_deg=20.0, height_m=3.0)
RATHOLE = dict(phi_deg=40.0, phi_w_deg=20.0, alpha_deg=20.0, height_m=3.0, cohesion_Pa=2000.0,
               outlet_half_width_m=0.2, rathole_half_angle_deg=5.0)


@pytest.mark.parametrize("case,params", [("insert3d", {}), ("insert3d", INSERT),
                                         ("rathole3d", RATHOLE)])
def test_integration_error_is_within_the_estimate_floor(case, params, monkeypatch):
    # the two resolutions share the integrator's tolerance, so the estimates have the floor
    # ODE_ERROR_FACTOR rtol: the wall and inner-end stresses against the same solution traced at
    # rtol 1e-12 (the same nodes: only the integration differs) stay below it, the field below
    # its own estimate (at the floor on the rat hole)
    sc = psarc.build_scene(case, **params)
    inner = sc.T / sc.k_ratio if case == "rathole3d" else None
    s = C.solve_characteristics(sc, inner_sigma=inner)
    monkeypatch.setattr(tracing, "RTOL", 1e-12)
    fine = C.solve_characteristics(sc, inner_sigma=inner)
    scale = np.max(np.abs(fine["wall"]))
    floor = C.ODE_ERROR_FACTOR * C.RTOL
    for key, bound in (("wall", floor), ("axis", floor), ("sigma", s["field_error_estimate"])):
        err = np.max(np.abs(s[key] - fine[key])) / scale
        assert err < bound, (key, err)
    assert s["error_estimate"] >= floor and s["field_error_estimate"] >= floor
