"""Error against run time of the PSA solvers, and their stability on stiff and extreme inputs.

Writes ``docs/numerics.md`` (tables, convergence orders, targets, stability study) and
``docs/work_precision.png`` (log error against log time, one panel per case)::

    python tools/bench_accuracy.py            # full run (a few minutes on one core)
    python tools/bench_accuracy.py --quick    # smaller sweeps, fewer repeats
    python tools/bench_accuracy.py --out-dir /tmp/bench

For every case study (``psarc.CASES``, at the case's default inputs) it measures the error of the
wall normal stress ``sigma_w`` and of the centre-line stress ``sigma_R`` (axis), largest
difference over all arcs relative to the largest magnitude, of

(a) the line-for-line legacy port ``psarc.legacy.<case>`` where it exists,
(b) the vectorised explicit march (``psarc.solve(method="explicit")``) over ``n_cells`` with the
    automatic stable number of arcs,
(c) the spectral solver (``method="accurate"``) over ``n_modes``,

against the spectral solver on the same arcs converged to below 1e-10 (its own two-resolution
estimate), and against the exact deep-silo and apex limits where they exist; the wall-clock
time is the median of repeated calls of ``psarc.solve`` (inputs, grid, march and result
tables), with the BLAS limited to one thread.

Stability: the explicit march is run directly (:func:`psarc.solvers.march.explicit_march`, bypassing
the library's refusal) on uniform and geometric grids above and below the Courant limit, and
every solver is run through ``psarc.solve`` on the extreme inputs with warnings as
errors and ``np.errstate(all="raise")``.
"""
from __future__ import annotations

import os

for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import argparse  # noqa: E402
import importlib  # noqa: E402
import importlib.util  # noqa: E402
import math  # noqa: E402
import platform  # noqa: E402
import statistics  # noqa: E402
import sys  # noqa: E402
import time  # noqa: E402
import warnings  # noqa: E402
from pathlib import Path  # noqa: E402

import numpy as np  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

import psarc  # noqa: E402
from psarc.scene import coefficients  # noqa: E402
from psarc.similarity import apex_exponent, apex_f0  # noqa: E402
from psarc.solvers import spectral as accurate  # noqa: E402
from psarc.solvers.march import courant_numbers, explicit_march  # noqa: E402

#: Spectral reference: requested modes (the solver also runs m + m//2 and returns that one).
REF_MODES = 40
ANNULAR = ("insert3d", "rathole3d")   # solved by the method of characteristics
REF_TOL = 1e-10
#: Accuracy and cost targets (benchmarks, not timed tests).
TARGET_ERR, TARGET_ACCURATE_S, TARGET_EXPLICIT_S, TARGET_LEGACY_S = 1e-8, 0.050, 0.050, 2.0


# ---- measurement helpers ------------------------------------------------------------------
def timed(fn, repeats: int):
    """``(value, median wall-clock seconds)`` of up to ``repeats`` calls of ``fn`` (calls slower
    than 0.3 s are not repeated: their timing noise is small against their length)."""
    times, value = [], None
    for _ in range(repeats):
        t0 = time.perf_counter()
        value = fn()
        times.append(time.perf_counter() - t0)
        if times[-1] > 0.3:
            break
    return value, statistics.median(times)


def base_inputs(case: str) -> dict:
    """Values for a case's required parameters (no default): cohesion 1 kPa, else mid-range;
    a rat hole of half-angle 5 deg (one of its two optional sizes is needed)."""
    out = {}
    for p in psarc.CASES[case].PARAMS:
        if p.default is None and not p.optional:
            out[p.name] = 1000.0 if p.hi is None else 0.5 * ((p.lo or 0.0) + p.hi)
    if any(p.name == "rathole_half_angle_deg" for p in psarc.CASES[case].PARAMS):
        out["rathole_half_angle_deg"] = 5.0
    return out


def has_accurate(case: str) -> bool:
    try:
        psarc.solve(case, method="accurate", n_cells=4, **base_inputs(case))
    except ValueError as exc:
        if "not available" in str(exc):
            return False
    return True


def wall_axis(res):
    """Wall normal stress and centre-line radial stress of a Result, per arc. [Pa]"""
    return res.wall["sigma_w_Pa"].to_numpy(), res.wall["sigma_R_axis_Pa"].to_numpy()


def rel_err(value, ref) -> float:
    """Largest difference over the arcs relative to the largest magnitude of the reference."""
    return float(np.max(np.abs(np.asarray(value) - ref)) / max(np.max(np.abs(ref)), 1e-300))


def accurate_with_estimate(case: str, params: dict, modes: int):
    """``(Result, error estimate)`` of the spectral solver with ``modes`` requested modes.

    Cases whose solver reports no estimate (composite vessels) are estimated here the same way
    (the solution with ``m + max(4, m//2)`` modes against ``m``), and the finer one is returned.
    """
    res = psarc.solve(case, method="accurate", n_modes=modes, **params)
    if "error_estimate" in res.meta:
        return res, res.meta["error_estimate"]
    fine = psarc.solve(case, method="accurate", n_modes=modes + max(4, modes // 2), **params)
    w, w_fine = res.wall["sigma_w_Pa"].to_numpy(), fine.wall["sigma_w_Pa"].to_numpy()
    return fine, rel_err(w, w_fine)


def reference(case: str, params: dict):
    """Spectral solution on the arcs of ``params``'s grid, converged below REF_TOL if it can be
    had in reasonable time (24 requested modes, then REF_MODES if the first took < 2 s); the
    estimate is returned with it and printed in the tables."""
    t0 = time.perf_counter()
    res, est = accurate_with_estimate(case, params, 24)
    if est > REF_TOL and time.perf_counter() - t0 < 2.0:
        res, est = accurate_with_estimate(case, params, REF_MODES)
    return wall_axis(res) + (est,)


def base_scene_r(case: str, params: dict):
    """Arc labels of the scene of ``params``. [m]"""
    return psarc.build_scene(case, **params).r


def explicit_reference(case: str, params: dict, w_ref):
    """The wall reference of the explicit march. On the rat hole's jump-following grid the wall
    stress is two-valued at the arc where the jump from the top corner reaches the wall
    (docs/theory-insert.md I-11): the march gives the value below the jump, which is compared
    with the characteristics just below the corner characteristic's own arrival."""
    if case != "rathole3d":
        return w_ref
    import dataclasses

    from psarc.cases.rathole3d import jump_arc
    from psarc.result import annular_wall_table
    from psarc.solvers.characteristics import solve_characteristics
    from psarc.solvers.tracing import Corner, Tracer

    sc = psarc.build_scene(case, **params)
    ja = jump_arc(sc)
    if ja is None:
        return w_ref
    t_arrival = float(Corner(Tracer(sc)).t_of_eta(np.array([1.0]))[0])
    below = dataclasses.replace(sc, r=np.array([t_arrival - 1e-9 * (t_arrival - sc.r[-1])]))
    sol = solve_characteristics(below, inner_sigma=sc.inner_sigma_eff, field=False)
    out = np.array(w_ref, dtype=float, copy=True)
    out[ja] = annular_wall_table(below, sol["wall"], sol["axis"], np.zeros(1))["sigma_w_Pa"][0]
    return out


def fit_order(h, err) -> float:
    """Least-squares slope of log(err) against log(h) (algebraic order)."""
    h, err = np.asarray(h, float), np.asarray(err, float)
    ok = err > 0
    return float(np.polyfit(np.log(h[ok]), np.log(err[ok]), 1)[0])


def fit_rate(m, err, floor=1e-13) -> float:
    """Decades of error gained per Chebyshev mode (spectral rate), above the round-off floor."""
    m, err = np.asarray(m, float), np.asarray(err, float)
    ok = err > floor
    if ok.sum() < 2:
        return float("nan")
    return float(-np.polyfit(m[ok], np.log10(err[ok]), 1)[0])


def legacy_runner(case: str):
    """``(**params) -> (sigma_w, sigma_R axis)`` per arc from the line-for-line port, or None.

    The port (``psarc.legacy.<case>.run(answers) -> (text, V)``) is run as a user runs the
    program: on an answers file (:func:`psarc.legacy.format_answers`), writing its output
    text; the wall and axis stresses are read from its variables (``V.SIG`` with QBasic index
    ranges, cells 1..NC) with the program's own wall formula.
    """
    name = f"psarc.legacy.{case}"
    try:
        if importlib.util.find_spec(name) is None:
            return None
    except ModuleNotFoundError:
        return None
    mod = importlib.import_module(name)
    if not callable(getattr(mod, "run", None)):
        return None
    from psarc.legacy import format_answers

    def run(**params):
        _text, V = mod.run(format_answers(case, **params))
        sig = np.array([row[1:V.NC + 1] for row in V.SIG[:V.NA + 1]], dtype=float)
        cb, sb = math.cos(V.BETA), math.sin(V.BETA)
        wall = V.KR * sig[:, -1] * cb * cb + sig[:, -1] * sb * sb - V.T
        return wall, sig[:, 0] - V.T
    return run


# ---- (1) error against run time ------------------------------------------------------------
def bench_explicit_only(case: str, cells, repeats: int) -> dict:
    """A case without a spectral solver: self-convergence of the explicit march, on the wall
    normal stress of the last arc and the largest wall normal stress, against 4 x the finest
    grid (Richardson-style; the arcs of different grids differ, so only these scalars)."""
    base = base_inputs(case)
    fine = psarc.solve(case, n_cells=4 * cells[-1], **base).wall["sigma_w_Pa"].to_numpy()
    rows = []
    for n in cells:
        res, t = timed(lambda: psarc.solve(case, n_cells=n, **base), repeats)
        w = res.wall["sigma_w_Pa"].to_numpy()
        rows.append(dict(solver="explicit", knob=f"n_cells={n}", h=1.0 / n, n_arcs=len(w) - 1,
                         time_s=t, err_wall=abs(w[-1] / fine[-1] - 1.0),
                         err_axis=abs(np.max(w) / np.max(fine) - 1.0)))
    order_w = fit_order([r["h"] for r in rows[-3:]], [r["err_wall"] for r in rows[-3:]])
    order_a = fit_order([r["h"] for r in rows[-3:]], [r["err_axis"] for r in rows[-3:]])
    return dict(case=case, rows=rows, order_wall=order_w, order_axis=order_a,
                spectral_rate=float("nan"), ref_estimate=float("nan"), first_to_target=None,
                explicit_default=next(r for r in rows if r["knob"] == "n_cells=40"),
                legacy_note=(f"no spectral solver for this case: errors are self-convergence "
                             f"against n_cells={4 * cells[-1]}, of the wall stress on the last "
                             f"arc ('error sigma_w') and of the largest wall stress ('error "
                             f"axis' column)"))


def bench_case(case: str, cells, modes, repeats: int) -> dict:
    if not has_accurate(case):
        return bench_explicit_only(case, cells, repeats)
    base = base_inputs(case)
    _, t_acc = timed(lambda: psarc.solve(case, method="accurate", **base), 1)
    if t_acc > 1.0:       # a slow spectral solver (annular families): a shorter sweep
        cells, modes = cells[:4], tuple(m for m in modes if m <= 12)
    if case in ANNULAR:   # the characteristics' default is 40 points per region
        modes = tuple(modes) + (32, 40)
    rows = []
    # (b) explicit march over n_cells, automatic stable n_arcs
    for n in cells:
        p = dict(base, n_cells=n)
        res, t = timed(lambda: psarc.solve(case, **p), repeats)
        w_ref, a_ref, _ = reference(case, p)
        w_ref = explicit_reference(case, p, w_ref)
        w, a = wall_axis(res)
        rows.append(
            dict(
                solver="explicit",
                knob=f"n_cells={n}",
                h=1.0 / n,
                n_arcs=len(res.wall) - 1,
                time_s=t,
                err_wall=rel_err(w, w_ref),
                err_axis=rel_err(a, a_ref),
            )
        )
    # (c) spectral solver over n_modes at the default grid
    w_ref, a_ref, ref_est = reference(case, base)
    for m in modes:
        try:
            res, t = timed(lambda: psarc.solve(case, method="accurate", n_modes=m, **base),
                           repeats)
        except ValueError as exc:   # the solver refuses a setting it cannot resolve: say so
            why = str(exc).split(";")[0].split(": ", 1)[-1]
            rows.append(dict(solver="accurate", knob=f"n_modes={m} (refused: {why})", m=m,
                             h=float("nan"), n_arcs=len(base_scene_r(case, base)) - 1,
                             time_s=float("nan"), err_wall=float("nan"),
                             err_axis=float("nan"), estimate=None))
            continue
        w, a = wall_axis(res)
        m_eff = res.meta["n_modes"]
        rows.append(
            dict(
                solver="accurate",
                knob=f"n_modes={m} ({m_eff})" if m_eff != m else f"n_modes={m}",
                m=m,
                h=m_eff,
                n_arcs=len(res.wall) - 1,
                time_s=t,
                err_wall=rel_err(w, w_ref),
                err_axis=rel_err(a, a_ref),
                estimate=res.meta.get("error_estimate"),
            )
        )
    # (a) legacy port at the default grid
    run = legacy_runner(case)
    legacy_note = "no psarc.legacy port of this case yet" if run is None else ""
    if run is not None:
        try:
            (w, a), t = timed(lambda: run(**base), max(1, min(repeats, 3)))
            rows.append(dict(solver="legacy", knob="default grid", h=float("nan"),
                             n_arcs=len(w) - 1, time_s=t,
                             err_wall=rel_err(w, explicit_reference(case, base, w_ref)),
                             err_axis=rel_err(a, a_ref)))
        except Exception as exc:  # report, do not hide: the port's interface may differ
            legacy_note = f"legacy port present but not run: {type(exc).__name__}: {exc}"
    expl = [r for r in rows if r["solver"] == "explicit"]
    acc = [r for r in rows if r["solver"] == "accurate"]
    order_w = fit_order([r["h"] for r in expl[-3:]], [r["err_wall"] for r in expl[-3:]])
    order_a = fit_order([r["h"] for r in expl[-3:]], [r["err_axis"] for r in expl[-3:]])
    rate = fit_rate([r["h"] for r in acc], [r["err_wall"] for r in acc])
    # the fastest setting that reaches the target (the adaptive annular solver is slower with
    # fewer points per region: it halves its regions more often)
    hit = sorted((r for r in acc if r["err_wall"] <= TARGET_ERR), key=lambda r: r["time_s"])
    wall_only = None
    if hit and case in ANNULAR:   # the wall and inner-end stresses alone (same values), no field
        from psarc.solvers.characteristics import solve_characteristics
        sc = psarc.build_scene(case, **base)
        inner = sc.T / sc.k_ratio if case == "rathole3d" else None
        times = []
        for r in hit:
            _, t = timed(
                lambda: solve_characteristics(sc, r["m"], inner_sigma=inner, field=False), repeats
            )
            times.append((t, r["knob"]))
        t, knob = min(times)
        wall_only = (knob, t)
    return dict(case=case, rows=rows, order_wall=order_w, order_axis=order_a, spectral_rate=rate,
                ref_estimate=ref_est, first_to_target=hit[0] if hit else None, wall_only=wall_only,
                explicit_default=next(r for r in expl if r["knob"] == "n_cells=40"),
                legacy_note=legacy_note)


def exact_limits(repeats: int) -> list[dict]:
    """Errors against the exact deep-silo and apex limits (psa-model.md section 6, checks 3, 4)."""
    out = []
    for case in [c for c in ("silo2d", "silo3d") if c in psarc.CASES]:
        for state in ("passive", "active"):
            p = dict(state=state, height_m=100.0, half_width_m=1.0, phi_deg=30.0, phi_w_deg=20.0)
            exact = (
                1000.0
                * 9.81
                * 1.0
                / math.tan(math.radians(20.0))
                / (2.0 if case == "silo3d" else 1.0)
            )
            for method in ("explicit", "accurate"):
                res, t = timed(lambda: psarc.solve(case, method=method, **p), repeats)
                out.append(dict(case=case, check=f"deep silo H/b=100, {state}", method=method,
                                value=res.wall["sigma_w_Pa"].iloc[-1], exact=exact, time_s=t))
    for case in [c for c in ("wedge2d", "cone3d") if c in psarc.CASES]:
        p = dict(state="passive", apex_cutoff=1e-6, alpha_deg=20.0, phi_deg=30.0, phi_w_deg=20.0)
        sc = psarc.build_scene(case, **p)
        f0 = apex_f0(sc.family.alpha, sc.beta, sc.J, sc.family.axisymmetric)
        lam = apex_exponent(sc.family.alpha, sc.beta, sc.J, sc.family.axisymmetric)
        for method in ("explicit", "accurate"):
            res, t = timed(lambda: psarc.solve(case, method=method, **p), repeats)
            r = res.wall["r_m"].iloc[-1]
            value = res.wall["sigma_R_axis_Pa"].iloc[-1] / (1000.0 * 9.81 * r)
            out.append(
                dict(
                    case=case,
                    check=f"apex f0, r/r_top=1e-6 (top memory ~{1e-6 ** (lam - 1):.0e})",
                    method=method,
                    value=value,
                    exact=f0,
                    time_s=t,
                )
            )
    return out


# ---- (2) stability ------------------------------------------------------------------------
def march_raw(scene, sigma_top=None, weight=True):
    """Explicit march of a scene without the library's Courant refusal; ``(sigma, nu_max,
    nu_row0)``."""
    A, B, W, dr = coefficients(scene)
    nu = np.array([courant_numbers(A[i], B[i], dr[i]) for i in range(dr.size)])
    top = np.full(scene.n_cells, scene.sigma_top_eff) if sigma_top is None else sigma_top
    with np.errstate(all="ignore"):
        sigma, _ = explicit_march(A, B, W if weight else 0.0 * W, dr, top)
    return sigma, nu


def courant_sweep(case: str, targets, spacing="geometric") -> list[dict]:
    """Run the explicit march at uniform (silo) or geometric (hopper) steps for given Courant
    numbers."""
    kw = {} if case.startswith("silo") else dict(spacing=spacing)
    n0 = len(psarc.build_scene(case, **kw).r) - 1   # automatic grid: largest Courant number 0.9
    out = []
    for target in targets:
        n = max(1, round(n0 * 0.9 / target))
        sc = psarc.build_scene(case, n_arcs=n, **kw)
        sigma, nu = march_raw(sc)
        ref = accurate.solve_accurate(sc, n_modes=16)["sigma"]
        wall = sigma[:, -1]
        finite = bool(np.all(np.isfinite(sigma)))
        with np.errstate(all="ignore"):
            err = rel_err(sigma, ref) if finite else float("inf")
            extrema = int(np.sum(np.diff(np.sign(np.diff(wall))) != 0)) if finite else -1
        # Maximum principle: a unit stress in the wall cell of the first arc (the cell with the
        # largest Courant number), no weight: it must stay non-negative.
        spike = np.zeros(sc.n_cells)
        spike[-1] = 1.0
        s_spike, _ = march_raw(sc, sigma_top=spike, weight=False)
        with np.errstate(all="ignore"):
            spike_min = float(np.nanmin(s_spike)) if np.all(np.isfinite(s_spike)) else -float("inf")
        out.append(
            dict(
                case=case,
                n_arcs=n,
                nu=float(nu.max()),
                cells_above_1=int((nu[0] > 1).sum()),
                n_cells=sc.n_cells,
                finite=finite,
                err=err,
                min_sigma=float(np.nanmin(sigma)) if finite else -float("inf"),
                wall_extrema=extrema,
                spike_min=spike_min,
            )
        )
    return out


def apex_uniform_study() -> list[dict]:
    """Uniform steps towards a hopper apex: steps needed, and a fixed uniform grid marched on."""
    out = []
    for case in [c for c in ("wedge2d", "cone3d") if c in psarc.CASES]:
        for cutoff in (1e-1, 1e-2, 1e-3):
            row = dict(case=case, cutoff=cutoff)
            for spacing in ("geometric", "uniform"):
                try:
                    row[spacing] = (
                        len(psarc.build_scene(case, apex_cutoff=cutoff, spacing=spacing).r) - 1
                    )
                except ValueError as exc:
                    row[spacing] = f"ValueError ({str(exc)[:60]}...)"
            # the geometric step count as uniform steps: unstable near the apex
            n = row["geometric"] if isinstance(row["geometric"], int) else 1000
            sc = psarc.build_scene(case, apex_cutoff=cutoff, spacing="uniform", n_arcs=n)
            sigma, nu = march_raw(sc)
            first_bad = int(np.argmax(nu.max(axis=1) > 1.0)) if np.any(nu > 1.0) else -1
            row.update(
                fixed_n=n,
                fixed_nu_max=float(nu.max()),
                r_first_unstable=(float(sc.r[first_bad] / sc.r[0]) if first_bad >= 0 else None),
                fixed_finite=bool(np.all(np.isfinite(sigma))),
                fixed_max=float(np.nanmax(np.abs(np.where(np.isfinite(sigma), sigma, np.nan)))),
            )
            out.append(row)
    return out


def extreme_inputs() -> list[tuple[str, str, dict]]:
    """(case, label, params) of the extreme inputs, for every case that has them."""
    out = []
    for case, mod in psarc.CASES.items():
        names = {p.name for p in mod.PARAMS}
        hopper = "alpha_deg" in names
        silo = "half_width_m" in names
        items = [
            ("phi_w = 0 (flat arcs)", dict(phi_w_deg=0.0)),
            ("phi_w = 1e-6 deg", dict(phi_w_deg=1e-6)),
            ("phi_w = phi = 30", dict(phi_deg=30.0, phi_w_deg=30.0)),
            ("phi_w = phi - 1e-9", dict(phi_deg=30.0, phi_w_deg=30.0 - 1e-9)),
            ("phi = 0 (J = 1)", dict(phi_deg=0.0, phi_w_deg=0.0)),
            ("phi = 1e-6, phi_w = phi/2", dict(phi_deg=1e-6, phi_w_deg=5e-7)),
            ("J = 1 (phi = 30)", dict(J=1.0)),
            ("J = 1e4", dict(J=1e4)),
            ("surcharge 1e9 Pa", dict(surcharge_Pa=1e9)),
            ("cohesion 1e7 Pa", dict(cohesion_Pa=1e7)),
            (
                "cohesion 1e3 Pa, phi = 1e-3 (T = 5.7e7)",
                dict(cohesion_Pa=1e3, phi_deg=1e-3, phi_w_deg=5e-4),
            ),
            ("rho = 1e-6 kg/m3", dict(rho_kg_m3=1e-6)),
            ("n_cells = 1", dict(n_cells=1)),
            ("n_cells = 5000", dict(n_cells=5000)),
            ("n_arcs = 1 (given)", dict(n_arcs=1)),
        ]
        if silo:
            items += [("H/b = 100", dict(height_m=100.0)),
                      ("H/b = 1e4 (H = 1 km, b = 0.1 m)", dict(height_m=1e3, half_width_m=0.1)),
                      ("b = 1 mm, H = 1 cm (smallest lengths)",
                       dict(half_width_m=1e-3, height_m=1e-2)),
                      ("b = 1e-6 m (below the length bound)", dict(half_width_m=1e-6))]
        if "insert_base_radius_m" in names:
            # base edge of the default insert (apex 1.5 m, half-angle 30 deg) against the wall
            # of the default 20 deg hopper: it touches at 1.5 tan20 / (1 + tan20 / tan30)
            t20, t30 = math.tan(math.radians(20.0)), math.tan(math.radians(30.0))
            touch = 1.5 * t20 / (1.0 + t20 / t30)
            items += [
                (f"insert base at {f:g} of touching the wall", dict(insert_base_radius_m=f * touch))
                for f in (0.9, 0.99, 0.999, 0.9999)
            ]
        if hopper:
            items += [
                ("alpha = 1e-3 deg (very steep)", dict(alpha_deg=1e-3)),
                ("alpha = 58 deg", dict(alpha_deg=58.0)),
                ("alpha = 60 deg (alpha + beta_p > 90)", dict(alpha_deg=60.0)),
                ("alpha = 89 deg", dict(alpha_deg=89.0)),
                ("outlet 1 mm (smallest length)", dict(outlet_half_width_m=1e-3)),
                ("outlet 1e-9 m (below the length bound)", dict(outlet_half_width_m=1e-9)),
                ("apex_cutoff = 1e-12", dict(apex_cutoff=1e-12)),
                ("uniform steps, apex_cutoff 1e-3", dict(spacing="uniform")),
                ("uniform steps, outlet 0.3 m", dict(spacing="uniform", outlet_half_width_m=0.3)),
            ]
        if case in ANNULAR:   # slower accurate solver: the essential items
            keep = ("phi_w = 0", "phi_w = phi = 30", "phi = 0", "surcharge", "cohesion 1e7",
                    "n_cells = 1", "n_cells = 5000", "insert base", "alpha = 58", "outlet")
            items = [it for it in items if it[0].startswith(keep)]
        rename = {"height_m": "silo_height_m", "n_arcs": "n_arcs_silo"}
        for label, p in items:
            p = {(k if k in names else rename.get(k, k)): v for k, v in p.items()}
            if not set(p) <= names:
                continue
            for state in ("passive", "active"):
                out.append((case, label, dict(base_inputs(case), **p, state=state)))
    return out


def run_guarded(case: str, method: str, params: dict) -> dict:
    """One solve with warnings as errors and floating-point traps; what happened."""
    t0 = time.perf_counter()
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            with np.errstate(all="raise", under="ignore"):
                res = psarc.solve(case, method=method, **params)
    except ValueError as exc:
        return dict(outcome="ValueError", detail=str(exc), time_s=time.perf_counter() - t0)
    except MemoryError:       # the address-space limit of main() turned an OOM into this
        return dict(outcome="MemoryError", detail="more than the 6 GB address-space limit",
                    time_s=time.perf_counter() - t0)
    except Exception as exc:  # a bug: NaN, overflow, crash
        return dict(outcome=type(exc).__name__, detail=str(exc), time_s=time.perf_counter() - t0)
    w, a = wall_axis(res)
    finite = bool(np.all(np.isfinite(res.field["sigma_R_Pa"])) and np.all(np.isfinite(w)))
    return dict(outcome="ok" if finite else "NON-FINITE", time_s=time.perf_counter() - t0, wall=w,
                n_arcs=len(w) - 1, nu=res.meta.get("max_courant"),
                estimate=res.meta.get("error_estimate"))


def extreme_study() -> list[dict]:
    out = []
    for case, label, p in extreme_inputs():
        e = run_guarded(case, "explicit", p)
        a = run_guarded(case, "accurate", p)
        row = dict(case=case, label=label, state=p["state"], explicit=e, accurate=a)
        if e["outcome"] == "ok" and a["outcome"] == "ok":
            row["diff"] = rel_err(e["wall"], explicit_reference(case, p, a["wall"]))
        out.append(row)
    return out


# ---- report -------------------------------------------------------------------------------
def fmt(x, spec=".2g"):
    if x is None:
        return "-"
    if isinstance(x, str):
        return x
    if isinstance(x, float) and not math.isfinite(x):
        return str(x)
    return format(x, spec)


def plot(results: list[dict], path: Path) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import matplotlib.ticker

    n = len(results)
    cols = min(n, 4)
    rows = -(-n // cols)
    fig, axes = plt.subplots(rows, cols, figsize=(4.2 * cols, 3.8 * rows), squeeze=False)
    style = {"explicit": ("o-", "C0"), "accurate": ("s-", "C1"), "legacy": ("^", "C2")}
    for ax, res in zip(axes.ravel(), results, strict=False):  # spare panels: empty
        for solver, (marker, colour) in style.items():
            pts = [r for r in res["rows"] if r["solver"] == solver]
            if not pts:
                continue
            t = [1e3 * r["time_s"] for r in pts]
            e = [max(r["err_wall"], 1e-16) for r in pts]
            ax.loglog(t, e, marker, color=colour, label=f"{solver} (wall)")
            ax.loglog(t, [max(r["err_axis"], 1e-16) for r in pts], marker, color=colour, alpha=0.35,
                      label=f"{solver} (axis)")
            for r, ti, ei in zip(pts, t, e, strict=True):
                label = r["knob"].split("=")[-1].split(" ")[0] if solver != "legacy" else "legacy"
                ax.annotate(label, (ti, ei), textcoords="offset points", xytext=(3, 3), fontsize=6,
                            color=colour)
        ax.axhline(TARGET_ERR, color="grey", lw=0.8, ls="--")
        ax.axvline(1e3 * TARGET_ACCURATE_S, color="grey", lw=0.8, ls=":")
        ax.set_title(res["case"] + "  (labels: n_cells, n_modes)", fontsize=9)
        ax.xaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
        ax.set_xlabel("wall-clock time per solve [ms]")
        ax.set_ylabel("max relative error")
        ax.grid(True, which="both", alpha=0.3)
    for ax in axes.ravel()[n:]:
        ax.set_visible(False)
    axes[0, 0].legend(fontsize=7)
    fig.suptitle(
        "PSA solvers: error of the wall normal stress (and centre line, light) against time"
    )
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def load_note() -> str:
    """The machine's load when the run started (other work inflates the timings)."""
    try:
        load = os.getloadavg()[0]
    except (AttributeError, OSError):
        return ""
    return (f" (load average {load:.1f} on {os.cpu_count()} cores when this run started: above "
            "the core count, other work slowed the timings down by about that ratio)")



def write_report(
    path: Path, png: Path, bench, limits, sweeps, apex, extremes, args, elapsed
) -> None:
    L = []
    add = L.append
    add("# Numerics: error against run time, and stability\n")
    add("Generated by `python tools/bench_accuracy.py" + (" --quick" if args.quick else "") +
        "` (do not edit by hand: edit the tool). "
        f"psarc {psarc.__version__}, Python {platform.python_version()}, numpy {np.__version__}, "
        f"BLAS threads limited to 1, {args.repeats} repeats (median), run time {elapsed:.0f} s. "
        "Timings are of `psarc.solve` as a user calls it (validation, grid, solver, result tables) "
        "on a shared machine: read them as +-30 %" + args.load_note + ".\n")
    add("## 1. Method of measurement\n")
    add("- Inputs: each case's default parameters (`psarc.CASES[case].PARAMS`; silos `phi=30`, "
        "`phi_w=20` deg, `b=1` m, `H=10` m; hoppers `alpha=20` deg, `H=3` m, to `r/r_top = 1e-3`; "
        "passive state; rathole3d: active, its only state, cohesion 1 kPa, hole half-angle 5 deg).")
    add(
        "- Error: `max over arcs |s - s_ref| / max |s_ref|` for the wall normal stress `sigma_w` "
        "and the centre-line radial stress `sigma_R(axis)`, where `s_ref` is the spectral solver "
        f"on the same arcs with {REF_MODES} requested modes (it returns the "
        f"{REF_MODES + REF_MODES // 2}-mode "
        "solution and its estimate from the difference; every reference estimate is below "
        f"{REF_TOL:g}). "
        "The explicit march reports the wall and axis values of its first and last cells (the cell "
        "centres half a cell from the wall and from the axis): that offset is part of its "
        "first-order "
        "error, as a user sees it. The rat hole's wall stress is two-valued at the arc where the "
        "jump from its top corner arrives: there the march's value (below the jump) is compared "
        "with the characteristics just below the corner characteristic's arrival "
        "(docs/theory-insert.md I-11)."
    )
    add("- The explicit march runs on its automatic stable grid (largest Courant number 0.9; the "
        "rat hole: its jump-following grid, Courant number 1 in the cells the jump crosses), so "
        "halving the cell width also halves the steps: the error is first order in one parameter "
        "`h = 1/n_cells`.")
    add(
        "- The accurate solver's `n_modes=m` means that it computes `m` and `m + max(4, m//2)` "
        "modes "
        "and returns the finer solution (in brackets in the tables) with the difference as its "
        "error estimate.\n"
    )
    add("## 2. Work-precision\n")
    add(f"![work-precision]({png.name})\n")
    for res in bench:
        add(f"### {res['case']}\n")
        add("| solver | setting | arcs | time [ms] | error sigma_w | error axis | estimate |")
        add("|---|---|---:|---:|---:|---:|---:|")
        for r in res["rows"]:
            add(f"| {r['solver']} | {r['knob']} | {r['n_arcs']} | {1e3 * r['time_s']:.1f} | "
                f"{r['err_wall']:.2e} | {r['err_axis']:.2e} | {fmt(r.get('estimate'), '.1e')} |")
        if res["legacy_note"]:
            add(f"\n(a) legacy: {res['legacy_note']}.")
        add("")
    add("## 3. Observed convergence orders\n")
    add("| case | explicit order, sigma_w (last 3 grids) | explicit order, axis | spectral rate "
        "[decades of error per mode] | reference estimate |")
    add("|---|---:|---:|---:|---:|")
    for res in bench:
        add(f"| {res['case']} | {res['order_wall']:.2f} | {res['order_axis']:.2f} | "
            f"{res['spectral_rate']:.2f} | {res['ref_estimate']:.1e} |")
    add("\nThe explicit march converges at first order, as designed (upwind fluxes, one-sided "
        "update). The spectral solver converges exponentially, about one decade per mode "
        "until round-off (~1e-14): the solution is analytic across the arc (the even extension "
        "about the axis is smooth, the top condition is uniform, and both ends of an arc are "
        "outflow or characteristic boundaries, so no boundary layer forms).\n")
    add(
        "The annular cases (insert3d, rathole3d) are solved by the method of characteristics "
        "(`psarc.solvers.characteristics`), whose setting is the number of Chebyshev points per "
        "smooth "
        "region, with regions halved until two resolutions agree to 1e-8: its 'spectral rate' "
        "is not a rate (the error is at the target for every setting; fewer points only cost "
        "more halvings, hence time). Its reference is the same solver at 40/60 points and "
        "shares its integrator tolerance (`rtol = 1e-9`), so errors in section 2 below ~2e-9 "
        "are not resolved; the estimate has that floor (2 rtol, above the error against the "
        "same solver at `rtol = 1e-12`: tests/test_characteristics_dop853.py). Independent "
        "checks (tests/test_characteristics.py): "
        "above the insert apex it equals cone3d's spectral solution to 1e-8, and the explicit "
        "march converges to it (mean wall error halving per doubling). The rat hole's wall "
        "stress jumps where the characteristic from the corner of the top arc and the free "
        "surface arrives; its grid keeps that jump on a cell face (faces of equal crossing time, "
        "the cell the jump crosses at Courant number 1 in each step, docs/theory-insert.md "
        "I-11), so the largest wall error converges at first order too"
        + "".join(f" ({r['order_wall']:.2f} above)" for r in bench if r["case"] == "rathole3d")
        + "; at the arc where the jump reaches the wall the march's value is the one below the "
        "jump, compared with the characteristics just below the corner characteristic's own "
        "arrival (uniform cells smear the jump, and their largest error hardly converges).\n"
    )
    add("**Why the estimate used to stall near 1e-8.** Before this study the spectral solver "
        "applied one matrix exponential of the forced (augmented) system from the top to every "
        "arc; its estimate was ~1e-8 at 24/36 modes and did not fall with more modes. The cause "
        "was round-off, not truncation: the collocation matrix `M` is strongly non-normal "
        "(eigenvector condition numbers 1e14 to 1e16 at 20 to 24 modes), and the forced part of "
        "the exponential, whose column is `|q|/|M| ~ 1e3` times larger than `M`, is computed by "
        "`scipy.linalg.expm` with a relative error of ~1e-14, which the march amplifies to ~1e-9 "
        "to 3e-8, erratically with `m` (checked against a 40-digit `mpmath` march of the same "
        "24-mode system: the old march was off by 3.3e-9, the new one by 2e-14). The uniform "
        "top condition against the wall at the top corner is not the cause: the top arc meets "
        "the wall where characteristics leave the domain, and the converged solutions show no "
        "corner layer. The solver now splits off the particular solution "
        "(`(g I - M) v = q`: the deep-silo state or the apex similarity field) and marches only "
        "the decaying homogeneous part with one exponential per distinct step, applied by blocks "
        "of powers; it falls back to the (scaled) augmented exponential where the split would "
        "cancel digits (nearly frictionless walls) or `g I - M` is ill conditioned.\n")
    add("## 4. Accuracy and cost targets\n")
    add("| case | accurate: fastest n_modes to 1e-8 | its time [ms] | target 50 ms | explicit at "
        "default grid [ms] | target 50 ms | legacy [ms] | target 2 s |")
    add("|---|---|---:|---|---:|---|---:|---|")
    for res in bench:
        hit = res["first_to_target"]
        ex = res["explicit_default"]
        leg = [r for r in res["rows"] if r["solver"] == "legacy"]
        spectral = math.isfinite(res["ref_estimate"])
        reached = hit["knob"] if hit else ("not reached" if spectral else "no spectral solver")
        verdict = (
            ("met" if hit and hit["time_s"] < TARGET_ACCURATE_S else "MISSED") if spectral else "-"
        )
        add(
            f"| {res['case']} | {reached} | "
            f"{fmt(1e3 * hit['time_s'], '.1f') if hit else '-'} | {verdict} | "
            f"{1e3 * ex['time_s']:.1f} ({ex['n_arcs']} arcs) | "
            f"{'met' if ex['time_s'] < TARGET_EXPLICIT_S else 'MISSED'} | "
            f"{fmt(1e3 * leg[0]['time_s'], '.0f') if leg else '-'} | "
            f"{('met' if leg[0]['time_s'] < TARGET_LEGACY_S else 'MISSED') if leg else 'no port'} |"
        )
    add("")
    slow_spectral = [
        r["case"] for r in bench if math.isfinite(r["ref_estimate"]) and r["ref_estimate"] > 1e-8
    ]
    if slow_spectral:
        estimates = ", ".join(
            f"{r['ref_estimate']:.1e}" for r in bench if r["case"] in slow_spectral
        )
        add(f"The reference of {', '.join(slow_spectral)} has an estimate of {estimates}: "
            "its errors in section 2 below that estimate are not meaningful.\n")
    for r in bench:
        if r.get("wall_only"):
            knob, t = r["wall_only"]
            add(
                f"- {r['case']} (method of characteristics, `psarc.solvers.characteristics`): the "
                "wall "
                f"and inner-end stresses alone (`solve_characteristics(scene, n, field=False)`, "
                f"the same values, scene built beforehand), fastest at {knob}: {1e3 * t:.0f} ms "
                f"({'met' if t < TARGET_ACCURATE_S else 'MISSED'}). The rest of `psarc.solve`'s "
                "time is the field, traced on a tensor grid of Chebyshev points per region and "
                "interpolated to the cells (for the hoop stress and the field table), and the "
                "scene's grid."
            )
    add("")
    add(
        "The explicit march's time is set by the number of steps, and the hoppers need many: "
        "the wall cells carry a large side-flux coefficient (Courant number per unit `dr/r` of "
        "~270 at `n_cells=40`, growing "
        "linearly with `n_cells`), so the stable geometric grid needs ~2100 steps to "
        "`r/r_top = 1e-3` at `phi = 30` deg (~3100 at 40 deg; twice that to 1e-6), and the time "
        "goes into per-step Python overhead, not "
        "arithmetic (plain hoppers sit at 15 to 30 ms depending on the machine's load; the silo + "
        "hopper vessels add a second section, the annular cases the arcs of their pieces, in "
        "closed form). "
        "Two fixes are in: the Courant check of `psarc.grid.check_courant` is one whole-array "
        "operation, and `psarc.solvers.march.explicit_march` chooses the upwind cells outside the "
        "row "
        "loop; together they halved the hopper times. A further option is a default of 20 cells "
        "for hoppers (half the steps, a quarter of the work, twice the first-order error). The "
        "march itself cannot be "
        "vectorised across rows (each row needs the previous one).\n"
    )
    add("## 5. Exact limits\n")
    add("| case | check | method | computed | exact | relative difference | time [ms] |")
    add("|---|---|---|---:|---:|---:|---:|")
    for r in limits:
        add(
            f"| {r['case']} | {r['check']} | {r['method']} | {r['value']:.10g} | {r['exact']:.10g} "
            "| "
            f"{abs(r['value'] / r['exact'] - 1):.1e} | {1e3 * r['time_s']:.1f} |"
        )
    add(
        "\nDeep silo: `sigma_w -> rho g b / tan(phi_w)` (2D) and `rho g b / (2 tan(phi_w))` (3D) "
        "at "
        "the base of a silo 100 half-widths tall. Apex: `sigma_R(axis) / (rho g r) -> f0` "
        "(`psarc.similarity.apex_f0`) on the last arc, where the memory of the top condition "
        "has decayed like `(r/r_top)^(lambda-1)` (`apex_exponent`). The explicit march's "
        "differences are its first-order error (and the half-cell offset of its axis and wall "
        "cells); the spectral solver's are at round-off or at the stated top memory.\n"
    )
    add(STABILITY_THEORY)
    add("### 6.2 Measured: steps above and below the limit\n")
    add(
        "The march run directly (`psarc.solvers.march.explicit_march`, no refusal) on the default "
        "inputs "
        "with `n_arcs` set for a target largest Courant number (uniform steps for silos, "
        "geometric for hoppers). `err`: largest difference from the spectral solution on the same "
        "arcs relative to its largest value; `wall extrema`: number of local extrema of the wall "
        "stress along the march (0 or 1 for a smooth solution; ~1 per step when it alternates); "
        "`spike min`: the smallest stress when the first arc carries a unit stress in its wall "
        "cell and nothing else (negative: the maximum principle is lost).\n"
    )
    add(
        "| case | n_arcs | largest nu | cells with nu > 1 | finite | err | min sigma' [Pa] | wall "
        "extrema | spike min |"
    )
    add("|---|---:|---:|---:|---|---:|---:|---:|---:|")
    for r in sweeps:
        add(
            f"| {r['case']} | {r['n_arcs']} | {r['nu']:.3f} | {r['cells_above_1']}/{r['n_cells']} "
            "| "
            f"{r['finite']} | {fmt(r['err'], '.2e')} | {fmt(r['min_sigma'], '.3g')} | "
            f"{r['wall_extrema']} | "
            f"{fmt(r['spike_min'], '.2e')} |"
        )
    add(STABILITY_MEASURED)
    add("### 6.4 Hopper apex with uniform steps\n")
    add("Steps needed for a largest Courant number of 0.9, geometric against uniform spacing, and "
        "the geometric step count used as uniform steps (`n_arcs` given, marched without the "
        "refusal): where the Courant number first exceeds 1 (as `r/r_top`) and what happens.\n")
    add(
        "| case | apex_cutoff | geometric steps | uniform steps (automatic) | uniform with the "
        "geometric count: largest nu | unstable below r/r_top | finite | max abs sigma' [Pa] |"
    )
    add("|---|---:|---:|---|---:|---:|---|---:|")
    for r in apex:
        add(
            f"| {r['case']} | {r['cutoff']:g} | {r['geometric']} | {r['uniform']} | "
            f"{r['fixed_nu_max']:.3g} | "
            f"{fmt(r['r_first_unstable'], '.3g')} | {r['fixed_finite']} | "
            f"{fmt(r['fixed_max'], '.3g')} |"
        )
    add(APEX_TEXT)
    add("### 6.5 Extreme and stiff inputs, every solver\n")
    add(
        "Every case, both states, through `psarc.solve` with warnings as errors and "
        "`np.errstate(all='raise', under='ignore')` (so any NaN, overflow, division by zero or "
        "invalid operation would show as an exception; underflow of a decayed transient to zero "
        "is exact enough and allowed). `ok` = finite result; `diff` = largest difference of the "
        "explicit from the "
        "accurate wall normal stress relative to its largest value (the explicit march's "
        "first-order error at its default grid); `est` = the accurate solver's own error "
        "estimate; `nu` = the explicit march's largest Courant number.\n"
    )
    add(
        "| case | input | state | explicit | arcs | nu | accurate | est | diff | explicit ms | "
        "accurate ms |"
    )
    add("|---|---|---|---|---:|---:|---|---:|---:|---:|---:|")
    for r in extremes:
        e, a = r["explicit"], r["accurate"]

        def outcome(x):
            if x["outcome"] == "ok":
                return "ok"
            return f"{x['outcome']}: {x['detail'][:110]}".replace("|", "/")

        add(
            f"| {r['case']} | {r['label']} | {r['state']} | {outcome(e)} | {fmt(e.get('n_arcs'))} "
            "| "
            f"{fmt(e.get('nu'), '.3f')} | {outcome(a)} | {fmt(a.get('estimate'), '.1e')} | "
            f"{fmt(r.get('diff'), '.1e')} | {1e3 * e['time_s']:.0f} | {1e3 * a['time_s']:.0f} |"
        )
    bad = [(r, k) for r in extremes for k in ("explicit", "accurate")
           if r[k]["outcome"] not in ("ok", "ValueError")]
    add(f"\nRuns that ended in anything but a finite result or a ValueError: {len(bad)}"
        + (":" if bad else "."))
    for r, k in bad:
        add(f"- {r['case']}, {r['label']}, {r['state']}, {k}: {r[k]['outcome']}: "
            f"{r[k]['detail'][:120]}")
    add("")
    add(EXTREME_TEXT)
    add("## 7. Defects found by this study, and their fixes\n")
    ins = [r for r in extremes if "insert base" in r["label"] and r["explicit"]["outcome"] == "ok"]
    if ins:
        vals = ", ".join(
            f"{r['explicit']['nu']:.3g} ({r['label'].split()[3]}, {r['state']})" for r in ins
        )
        add("- **insert3d grid near the wall** (fixed): the automatic annular grid equidistributes "
            "a Courant integral sampled at 120 points, which missed the peak where the gap "
            "narrows (largest Courant number 1.32 at 0.999 of touching, 1.55 at 0.9999, before the "
            "fix). `psarc.grid.family_grid` now measures every step and splits those above 0.9. "
            f"Measured now: {vals} (tests/test_numerics_extremes.py).")
    add("- **Annular accurate solver** (replaced): the Chebyshev method of lines across the arcs "
        "(`psarc.accurate_annular`, removed) reached 2e-5 in 10 s on insert3d and did not cover "
        "the rat hole: the insert's apex zone has a source and a sink of characteristics inside "
        "each arc, and a rat hole's corner sends a jump along one characteristic. The method of "
        "characteristics (`psarc.solvers.characteristics`, docs/theory-insert.md I-11) traces each "
        "wall, inner-end and field point back to where its stress is known, with adaptive "
        "halving of the smooth regions; both cases now reach 1e-8 (tables above).")
    add("- **Suggested `n_arcs`** (fixed): the refusal suggested `ceil(n nu_max)`, right for "
        "uniform steps only (wedge2d with `n_arcs=1` was told 271 where 1848 are needed). "
        "`psarc.grid.minimum_stable_n_arcs` now inverts each grid rule exactly (uniform silo "
        "`(r_top - r_end) c`, geometric hopper `ln(r_end/r_top)/ln(1 - 1/c)`, uniform hopper "
        "`(r_top - r_end)(c - 1)/r_end`), and the test asserts that the suggestion is accepted "
        "and one step fewer is refused. The Courant check is now one whole-array operation.")
    add("- **Validation gaps found by the property tests** (fixed in commit d0001bb; kept as "
        "regression tests in tests/test_property_cases.py): a subnormal `phi_deg > 0` divided by "
        "`sin(radians(phi)) = 0` (ZeroDivisionError); `phi_deg` within ~1e-7 of 90 divided by "
        "`1 - sin(phi) = 0` (now `phi_deg <= 89`); `cohesion_Pa > 0` with `phi_deg ~ 1e-308` made "
        "`T = c / tan(phi)` infinite (now refused above 1e12 Pa). Fixed in `psarc.grid.arc_grid`: "
        "a hopper angle so small that `1 - 0.9/c` rounds to 1 divided by zero (now `log1p`), and "
        "lengths or apex cutoffs whose cell areas underflow gave NaN (now a ValueError).")
    add(
        "- **Annular cases with 1 or 5000 cells** (fixed): rathole3d with `n_cells = 1` raised an "
        "IndexError and `n_cells = 5000` asked for more than 3 GB; insert3d and rathole3d now "
        "accept 4 to 1000 cells (a clear ValueError otherwise; the QBasic programs check the same)."
    )
    add("- **Remaining**: the automatic grid enforces stability, not accuracy: with very few cells "
        "(`n_cells = 1`, the arc-averaged model) it takes few, long steps and the march error is "
        "O(1); pass `n_arcs` for accuracy. A minimum step count would change the grids that the "
        "QBasic programs and the spreadsheets mirror, so it is left for a coordinated change.\n")
    add("## 8. Reproduce\n")
    add("    python tools/bench_accuracy.py          # this file and work_precision.png")
    add("    python -m pytest tests/test_numerics_*.py tests/test_property_*.py   # ~10 s\n")
    # tools/bench_sweep.py writes its own section at the end, between its markers: keep it
    old = path.read_text() if path.exists() else ""
    marker = "<!-- bench_sweep:begin -->"
    kept = old[old.find(marker):] if marker in old else ""
    path.write_text("\n".join(L) + "\n" + ("\n" + kept if kept else ""))


STABILITY_THEORY = r"""## 6. Stability of the explicit march

### 6.1 Derived

One step of the march (`psarc.solvers.march`, docs/theory.md section 5) updates the force of cell
`j`
from row `i` to row `i+1`:

    A[i+1,j] s[i+1,j] = A[i,j] s[i,j] + dr (flux[j+1] - flux[j]) + W[i,j],   flux[f] = B[f]
    s[upwind(f)].

A face with `B <= 0` takes the cell on its crown side, a face with `B > 0` the cell on its wall
side. Collecting the terms in `s[i,j]`, the cell keeps

    A[i,j] s[i,j] (1 - nu_j),   nu_j = dr (max(0, -B[j+1]) + max(0, B[j])) / A[i,j],

(`psarc.solvers.march.courant_numbers`: the fraction of the cell's force that leaves through its
outflow
faces in one step), and receives `dr |B| s` from its upwind neighbours, with non-negative weights.
Hence:

- **Monotonicity / positivity, `nu <= 1`.** For `nu_j <= 1` every new force is a non-negative
  combination of old forces and weights: stresses stay non-negative, a new maximum cannot appear
  (discrete maximum principle, no spurious oscillation for any top data), and the total force
  obeys the slice balance exactly. This is the limit the library enforces (`nu <= 1`, automatic
  grids at 0.9): it is the condition under which the scheme is *guaranteed* to behave, whatever
  the data.
- **Boundedness, `nu < 2`.** Because every face takes its flux from one side only, the step
  matrix is triangular up to an ordering of the cells (information runs from the crown to the
  wall and leaves through the wall), so its eigenvalues are its diagonal entries
  `(1 - nu_j) A[i,j]/A[i+1,j]`. The sawtooth mode that makes a periodic upwind scheme blow up for
  `nu > 1` (amplification `1 - 2 nu`) cannot persist on an arc: it is carried out through the
  wall. On a fixed grid the march therefore stays bounded up to `nu = 2`, with transient growth
  of at most `~(2 nu - 1)^k` over the `k` cells where `nu > 1`, and diverges like
  `|1 - nu|^n` above 2.
- **Where `nu` is largest.** `B` grows with `sin(theta)` from zero on the axis, so the largest
  Courant number is in the wall cell. Per unit step (silo) or per unit relative step `dr/r`
  (hopper) it is proportional to `n_cells`; for a hopper it is the same on every arc (similar
  arcs), so a geometric grid with `dr/r` constant keeps it constant, while uniform steps make it
  grow like `1/r` towards the apex.
"""

STABILITY_MEASURED = r"""
### 6.3 What the measurements show

- Up to `nu = 1` the march is monotone and its error is the first-order error of the grid.
- Between 1 and 2 it is still bounded on these grids and the error grows only mildly (the
  extra error is the first-order time error, which changes sign at `nu = 1`), but the maximum
  principle is lost: a unit stress in one cell of the first arc produces negative stresses
  (`spike min < 0`). A spreadsheet that copies the rows would show them. The library keeps the
  guaranteed limit 1.
- At `nu = 2` the wall cell's stress alternates from row to row (extrema on almost every step);
  above 2 the march diverges: relative errors of 1e3 at `nu = 2.1` after ~200 steps, and
  overflow at larger `nu` or longer marches.
- The library never runs this regime: an automatic grid is built for `nu = 0.9`
  (`psarc.grid.arc_grid`), and a given `n_arcs` with `nu > 1` is refused by
  `psarc.solve` with a ValueError that names the largest Courant number and a stable `n_arcs`.
  The accurate solver has no step restriction (exact exponential in the march variable).
"""

APEX_TEXT = r"""
With uniform steps the Courant number grows like `dr/r`: the last steps near the apex set the
step for the whole hopper, so the automatic uniform grid needs `~(c/0.9) (r_top/r_end)` steps
(`c` the Courant number per unit `dr/r`): 3e5 steps to `r/r_top = 1e-3` at the default 40 cells.
The library refuses an automatic or given grid above `psarc.grid.MAX_ARCS = 1e6` steps or
`MAX_GRID_CELLS = 1e7` cells with a ValueError (before allocating anything) that suggests geometric
spacing, fewer cells or a larger outlet, and refuses uniform steps to the apex itself
(`r_end = 0`). The default is geometric spacing, `dr/r` constant, for which the Courant number is
the same on every step (`~ln(r_top/r_end) c / 0.9` steps). Marched on regardless (the geometric
step count spent as uniform steps), a uniform grid leaves the monotone limit where
`c dr / r > 1` and blows up once it passes 2 near the apex: the largest stresses above are
1e9 to 1e77 Pa against ~1e4 Pa for the stable solution. The library refuses such a grid.
"""

EXTREME_TEXT = r"""What the library does on each kind of input (the table above is the evidence):

- **`phi_w -> 0`** (flat arcs): the arc geometry uses bounded ratios (no radius is formed), the
  side-flux coefficients vanish with `phi_w`, so the Courant number does too and the automatic
  grid of a silo has one step. That step is exact: without side fluxes the march only adds the
  exact cell weights (the result is the hydrostatic column `rho g H`, times the material ratio
  for the wall stress). The spectral solver detects that splitting off the particular solution
  would cancel digits (`rho g b / tan(phi_w)` is never approached) and marches the scaled
  augmented exponential instead (estimate 1e-16 instead of 5e-8 before the fall-back).
- **`phi_w -> phi`** (`Delta -> 90 deg`): nothing special; the contact angle is continuous and
  both solvers are finite. In a passive hopper it raises `beta` to `(phi + 90)/2`, so with
  `alpha + beta >= 90 deg` the input is refused (below).
- **`alpha + beta >= 90 deg`** (passive): refused with a ValueError (the centred arcs would fold
  back past the horizontal and the family does not exist): kept. Approaching it (`alpha = 58`,
  `alpha + beta = 89.6 deg`) the explicit march is fine but needs ~2e4 steps (the wall cell's
  Courant number grows), and the spectral solver converges more slowly because the arc meets
  the wall almost vertically (`dz/deta -> 0` at the wall): estimate 4e-6 at 24/36 modes,
  1.2e-7 at 32/48, stalling near 1e-7 at 89.6 deg; at `alpha + beta = 82 deg` 24 modes still give
  1e-12. The estimate reports this honestly; use more modes there.
- **`phi -> 0`, `J -> 1`**: hydrostatic limit, finite; `phi = 0` needs `phi_w = 0` and no
  cohesion (ValueErrors otherwise). A user `J` of 1e4 (passive) makes the side fluxes, hence the
  stable step count, grow like `J`: refused by the grid-size cap (~2e6 steps).
- **Very steep hoppers** (`alpha -> 0`): a hopper of half-angle `alpha` is, for the march, a silo
  of `H/b ~ 1/alpha`: 1 deg is fine, `1e-3` deg needs 1.7e7 geometric steps and is refused by the
  grid-size cap; `alpha` so small that the step ratio `1 - 0.9/c` rounds to 1 is handled with
  `log1p` (it divided by zero before) and refused the same way.
- **Tall silos**: the step count grows linearly with `H/b` (at `H/b = 100` both solvers reach
  the deep-silo limit, section 5). `H/b = 1e4` (the tallest silo the length bounds allow on the
  narrowest practical bin): passive refused by the grid-size cap, active runs (the table's step
  counts).
- **Lengths outside 1 mm to 1 km** (from a laboratory model to the largest structure): refused at
  the boundary by the physical bound of `psarc.params` (a ValueError naming the input, the bound
  and the value). Inside them nothing underflows; an apex cutoff so small that the cell volumes of
  the last arcs would underflow is refused by `psarc.grid.check_normal_cells` before anything is
  allocated.
- **Large surcharge, high cohesion**: linear in the top value and in `T`; finite. The explicit
  error is proportional to the *effective* stress, so with `T >> rho g H` (e.g. `c = 1e3 Pa`,
  `phi = 1e-3 deg`: `T = 5.7e7 Pa`) it is amplified in the real stress `sigma = sigma' - T` by
  `T / (rho g H)`: 4e2 relative in a 3D cone at 40 cells (still first order relative to `T`:
  0.53, 0.30, 0.16 of `T` at 8, 16, 32 cells). The spectral solver is unaffected; use it there.
- **Active state towards a tiny outlet**: the stresses grow like a power of `r` without bound
  (no similarity field); the explicit first-order error of the exponent grows like
  `ln(r_top / r_end)` (differences of 10 to 20 % at 40 cells to `1e-12`).
- **Tiny outlets**: geometric steps cost `log(r_top / r_end)`, so the smallest outlet (1 mm)
  costs only a few times the default step count; uniform steps to a small outlet are refused by the
  grid-size cap.
- **Grid inputs**: `n_cells = 1` is finite but its error is O(1) (one cell, and in an active
  hopper a single step of `r/r_top = 1e-3`): not a usable grid. `n_cells = 5000` is refused by
  the cap (~2.6e5 steps x 5000 cells). A given `n_arcs` above the Courant limit is refused by the
  explicit solver (`psarc.grid.check_courant`), and accepted by the spectral solver, which only
  reports on those arcs; the refusal suggests the smallest stable `n_arcs` of the grid rule
  (section 7).
- **Inserts nearly touching the wall** (insert3d): finite, and the automatic annular grid splits
  the steps whose Courant number exceeds 0.9, so it stays inside the limit (section 7).
"""


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="smaller sweeps and 3 repeats")
    ap.add_argument(
        "--repeats", type=int, default=None, help="timing repeats (median); default 5, quick 3"
    )
    ap.add_argument("--out-dir", type=Path, default=ROOT / "docs")
    ap.add_argument("--cases", nargs="*", default=None, help="subset of psarc.CASES")
    args = ap.parse_args(argv)
    args.repeats = args.repeats or (3 if args.quick else 5)
    # The machine is shared: an input that asks for more memory than this raises MemoryError
    # (reported in the extreme-input table) instead of waking the OOM killer.
    try:
        import resource
        soft, hard = resource.getrlimit(resource.RLIMIT_AS)
        limit = 6 << 30
        if soft == resource.RLIM_INFINITY or soft > limit:
            resource.setrlimit(resource.RLIMIT_AS, (limit, hard))
    except (ImportError, ValueError, OSError):
        pass
    cases = args.cases or list(psarc.CASES)
    unknown = sorted(set(cases) - set(psarc.CASES))
    if unknown:
        print(
            f"unknown case(s): {', '.join(unknown)}; valid: {', '.join(psarc.CASES)}",
            file=sys.stderr,
        )
        return 2
    cells = (5, 10, 20, 40) if args.quick else (5, 10, 20, 40, 80)
    modes = (4, 5, 6, 8, 12, 24) if args.quick else (4, 5, 6, 7, 8, 10, 12, 16, 24)
    args.load_note = load_note()
    t0 = time.perf_counter()
    bench = []
    for case in cases:
        print(f"bench {case} ... ({time.perf_counter() - t0:.0f} s)", file=sys.stderr)
        bench.append(bench_case(case, cells, modes, args.repeats))
    print("exact limits ...", file=sys.stderr)
    limits = exact_limits(max(1, args.repeats // 2))
    print(f"Courant sweeps ... ({time.perf_counter() - t0:.0f} s)", file=sys.stderr)
    targets = (0.5, 0.9, 1.0, 1.05, 1.5, 1.9, 2.0, 2.1, 2.5)
    sweeps = [r for c in ("silo2d", "silo3d", "wedge2d", "cone3d") if c in psarc.CASES
              for r in courant_sweep(c, targets)]
    print("apex with uniform steps ...", file=sys.stderr)
    apex = apex_uniform_study()
    print(f"extreme inputs ... ({time.perf_counter() - t0:.0f} s)", file=sys.stderr)
    extremes = extreme_study()
    args.out_dir.mkdir(parents=True, exist_ok=True)
    png = args.out_dir / "work_precision.png"
    plot(bench, png)
    md = args.out_dir / "numerics.md"
    write_report(md, png, bench, limits, sweeps, apex, extremes, args, time.perf_counter() - t0)
    print(f"wrote {md} and {png}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
