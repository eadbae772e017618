"""The public entry point ``psarc.solve(case, **params) -> Result``, and the one dispatch.

How a scene is solved is decided here and nowhere else: :data:`SOLVERS` maps the kind of
scene (``Scene.kind``: ``"centred"``, ``"annular"``; ``VesselScene.kind``: ``"vessel"``) and
the method to the function that solves it and assembles the :class:`~psarc.result.Result`.
The tables of an inner surface (insert, rat hole) are added from
:func:`psarc.loads.surface_loads`. The case modules only declare parameters and build scenes.
"""
from __future__ import annotations

import numpy as np

from .azimuthal import (
    horizontal_residual_spectral,
    sigma_phi_finite_difference,
    sigma_phi_spectral,
)
from .cases import get_case
from .grid import check_cost, check_courant
from .loads import surface_loads
from .params import check_n_modes, resolutions, validate
from .result import (
    Lazy,
    Result,
    annular_field_table,
    annular_wall_table,
    field_table,
    slices_table,
    wall_table,
    with_admissibility,
)
from .scene import Scene, SceneLike, check_stresses, coefficients
from .similarity import apex_meta
from .solvers.characteristics import DEFAULT_NODES, solve_characteristics
from .solvers.march import (
    courant_numbers,
    explicit_march,
    explicit_march_inner,
    locally_implicit_march,
)
from .solvers.spectral import DEFAULT_MODES, solve_accurate
from .vessel import solve_vessel_accurate, solve_vessel_explicit

#: The solvers of the PSA equations: ``explicit``, the reference first-order march shared with
#: the QBasic programs and the spreadsheets (docs/theory.md section 5); ``accurate``, the
#: spectral method of lines (centred families, docs/theory.md section 6) or the method of
#: characteristics (annular families, docs/theory-insert.md I-11).
METHODS = ("explicit", "accurate")


def check_method(method: str) -> str:
    """``method`` if it is one of :data:`METHODS`; a ValueError listing them otherwise.

    Parameters
    ----------
    method : str
        The requested solver.

    Returns
    -------
    str
        ``method``, one of :data:`METHODS`.
    """
    if method not in METHODS:
        raise ValueError(f"method must be one of {', '.join(METHODS)}; got {method!r}")
    return method


#: Largest error estimate of an accepted high-accuracy result (relative; the worst documented
#: accepted case, arcs nearly folding back, measures 4e-6, docs/numerics.md 6.5): above it, or
#: not finite, the two resolutions disagree and the result is refused (docs/robustness.md).
MAX_ERROR_ESTIMATE = 1e-3


def check_estimate(scene: SceneLike, method: str, key: str, err) -> None:
    """A ValueError unless the error estimate ``err`` (None: not estimated) is finite and at
    most :data:`MAX_ERROR_ESTIMATE`.

    Parameters
    ----------
    scene : Scene or VesselScene
        The solved scene, named in the message.
    method : str
        The method, named in the message.
    key : str
        The estimate's name, named in the message.
    err : float or None
        The estimate. [-]
    """
    if err is not None and not err <= MAX_ERROR_ESTIMATE:
        raise ValueError(
            f"{scene.case} ({method}): {key} must be at most {MAX_ERROR_ESTIMATE:g} (the two "
            f"resolutions must agree); got {err:.3g}: the inputs are beyond what the solver "
            "resolves; use method='explicit', a larger apex_cutoff or outlet, or milder inputs")


def check_result(scene: SceneLike, method: str, result: Result) -> Result:
    """``result`` if its error estimates are finite and at most :data:`MAX_ERROR_ESTIMATE` and
    its wall and axis stresses finite and compressive (:func:`psarc.scene.check_stresses`);
    a ValueError otherwise. The one place where a result is accepted: :func:`solve_scene`
    passes every entry of :data:`SOLVERS` through it (the solvers check their fields).

    Parameters
    ----------
    scene : Scene or VesselScene
        The solved scene.
    method : str
        The method, named in the message.
    result : Result
        The solver's result.

    Returns
    -------
    Result
        ``result``, unchanged.
    """
    for key in ("error_estimate", "field_error_estimate"):
        check_estimate(scene, method, key, result.meta.get(key))
    wall = result.wall
    check_stresses(scene, method, [wall[c].to_numpy() + scene.T for c in
                                   ("sigma_R_Pa", "sigma_R_axis_Pa") if c in wall])
    return result


def build_scene(case: str, **params) -> SceneLike:
    """Validate ``params`` for ``case`` (:func:`psarc.params.validate`) and build its scene.

    Parameters
    ----------
    case : str
        One of :data:`psarc.CASES`.
    **params
        The case's parameters (``psarc cases CASE`` lists them with units).

    Returns
    -------
    Scene or VesselScene
        The grid, the arc family and the derived constants, ready for :func:`solve_scene`.
    """
    mod = get_case(case)
    return mod.build_scene(validate(case, mod.PARAMS, params))


# ---- centred families (silo, wedge, cone) ------------------------------------------------------
def march_scene(scene: Scene):
    """Run the reference explicit march on a scene; returns ``(sigma_eff, wall_flux, A, B, W,
    dr)``.

    Parameters
    ----------
    scene : psarc.scene.Scene
        A centred scene, marched without the stability check of :func:`solve_explicit`.

    Returns
    -------
    sigma_eff : ndarray, shape (n_arcs + 1, n_cells)
        Effective radial stress of every cell. [Pa]
    wall_flux : ndarray, shape (n_arcs,)
        Boundary flux of every step (minus the wall support; 2D [N/m], 3D [N/rad]).
    A, B, W, dr : ndarray
        The coefficients (:func:`psarc.scene.coefficients`).
    """
    A, B, W, dr = coefficients(scene)
    sigma, wall_flux = explicit_march(A, B, W, dr, np.full(scene.n_cells, scene.sigma_top_eff))
    return sigma, wall_flux, A, B, W, dr


def solve_explicit(scene: Scene) -> Result:
    """Result of the reference explicit march of a centred scene (docs/theory.md section 5).

    Parameters
    ----------
    scene : psarc.scene.Scene
        A centred scene; its grid must be stable (:func:`psarc.grid.check_courant`).

    Returns
    -------
    Result
        Wall, field and slice tables; ``meta['max_courant']``.
    """
    A, B, W, dr = coefficients(scene)
    nu = check_courant(scene, A, B, dr)
    sigma, wall_flux = explicit_march(A, B, W, dr, np.full(scene.n_cells, scene.sigma_top_eff))
    check_stresses(scene, "explicit", [sigma])
    force = np.sum(A * sigma, axis=1)
    meta = {"method": "explicit", "n_cells": scene.n_cells, "n_arcs": int(dr.size),
            "max_courant": nu, **apex_meta(scene)}

    def make_field():  # on first access of Result.field (psarc.result.Lazy)
        extra = ({"sigma_phi_Pa": sigma_phi_finite_difference(scene, scene.eta_centres, sigma)
                  - scene.T} if scene.family.axisymmetric else None)  # docs/theory-3d.md 1
        return field_table(scene, scene.eta_centres, sigma, extra)

    return Result(case=scene.case, wall=wall_table(scene, sigma[:, -1], sigma[:, 0], force),
                  field=Lazy(make_field), scene=scene, meta=meta,
                  slices=Lazy(lambda: slices_table(scene, force, W, dr, wall_flux)))


def solve_accurate_result(scene: Scene, n_modes: int | None = None) -> Result:
    """Result of the spectral solver of a centred scene (docs/theory.md section 6).

    Parameters
    ----------
    scene : psarc.scene.Scene
        A centred scene; the field is reported on its arcs and cell centres.
    n_modes : int, optional
        The coarser resolution (:func:`psarc.params.resolutions`). [-]

    Returns
    -------
    Result
        Wall and field tables; ``meta['error_estimate']``.
    """
    sol = solve_accurate(scene, n_modes=n_modes)
    check_stresses(scene, "accurate", [sol["sigma"], sol["wall"], sol["axis"]])
    A = scene.family.projected_area(scene.r, scene.eta_faces)
    force = np.sum(np.multiply(A, sol["sigma"], out=A), axis=1)  # midpoint rule: for reference
    meta = {
        "method": "accurate",
        "n_modes": sol["n_modes"],
        "error_estimate": sol["error_estimate"],
        **apex_meta(scene),
    }

    def sigma_phi(out):  # the real hoop stress, computed in the table's column
        sigma_phi_spectral(scene, scene.eta_centres, sol["n_modes"], nodes=sol["nodes"], out=out,
                           system=sol["system"])
        out -= scene.T

    def make_field():  # on first access of Result.field (psarc.result.Lazy)
        if scene.family.axisymmetric:  # hoop stress, horizontal balance (docs/theory-3d.md 1)
            extra = {"sigma_phi_Pa": sigma_phi}
        else:  # the plane-strain model's horizontal-balance residual (docs/theory-3d.md 1.7a)
            extra = {"horizontal_residual_Pa_m": lambda out: horizontal_residual_spectral(
                scene, scene.eta_centres, sol["n_modes"], nodes=sol["nodes"], out=out,
                system=sol["system"])}
        return field_table(scene, scene.eta_centres, sol["sigma"], extra)

    return Result(case=scene.case, wall=wall_table(scene, sol["wall"], sol["axis"], force),
                  field=Lazy(make_field), scene=scene, meta=meta)


# ---- annular families (insert, rat hole) -------------------------------------------------------
def march_annular(scene: Scene, inner_sigma_eff=None):
    """Explicit march of an annular scene (:func:`psarc.solvers.march.explicit_march_inner`);
    with a prescribed inner stress (a rat hole) the locally implicit upwind march
    (:func:`psarc.solvers.march.locally_implicit_march`: the same update where the Courant
    number is at most 1, docs/theory-insert.md I-11).

    Returns ``sigma, wall_flux, inner_flux, A, B, W, dr``; the fluxes ``dr B sigma`` through
    the wall face and the inner face of each step [N/rad].

    Parameters
    ----------
    scene : psarc.scene.Scene
        An annular scene (insert, rat hole).
    inner_sigma_eff : float, optional
        Prescribed effective radial stress on the inner boundary (a rat hole's ``T / k``). [Pa]
    """
    A, B, W, dr = coefficients(scene)
    march = explicit_march_inner if inner_sigma_eff is None else locally_implicit_march
    sigma, wall_flux, inner_flux = march(
        A, B, W, dr, np.full(scene.n_cells, scene.sigma_top_eff), inner_sigma_eff)
    return sigma, wall_flux, inner_flux, A, B, W, dr


def _pieces(scene: Scene) -> list:
    return [(p.name, p.t_lo, p.t_hi) for p in scene.family.pieces]


def solve_annular_explicit(scene: Scene) -> Result:
    """Explicit march of an annular scene; the slice table splits the support into the hopper
    wall's and the inner surface's (``insert_support_N`` or ``free_surface_support_N``).

    Parameters
    ----------
    scene : psarc.scene.Scene
        An annular scene.

    Returns
    -------
    Result
        Wall, field and slice tables and the surface tables (:func:`psarc.loads.surface_loads`).
    """
    sigma, wall_flux, inner_flux, A, B, W, dr = march_annular(scene, scene.inner_sigma_eff)
    check_stresses(scene, "explicit", [sigma])
    force = np.sum(A * sigma, axis=1)
    slices = slices_table(scene, force, W, dr, wall_flux)
    inner_name = "free_surface" if scene.inner_sigma_eff is not None else scene.inner
    slices[f"{inner_name}_support_N"] = scene.vessel_factor * inner_flux
    nu = float(np.max(courant_numbers(A[:-1], B, dr[:, None])))
    meta = {"method": "explicit", "n_cells": scene.n_cells, "n_arcs": int(dr.size),
            "max_courant": nu, "pieces": _pieces(scene)}
    tables, extra = surface_loads(scene, sigma, slices)
    return Result(case=scene.case, wall=annular_wall_table(scene, sigma[:, -1], sigma[:, 0], force),
                  field=Lazy(lambda: annular_field_table(scene, sigma)), scene=scene,
                  meta={**meta, **extra},
                  slices=slices, tables=tables)


def solve_annular_accurate(scene: Scene, n_modes: int | None = None) -> Result:
    """Method-of-characteristics solution of an annular scene on its arcs
    (docs/theory-insert.md I-11); the surface stresses are those at the surface itself
    (``eta = 0``). The vertical force column is the midpoint rule on the field: for reference
    only.

    Parameters
    ----------
    scene : psarc.scene.Scene
        An annular scene.
    n_modes : int, optional
        Chebyshev points per smooth region of the coarser resolution (default 40). [-]

    Returns
    -------
    Result
        Wall and field tables, the surface tables; ``meta['error_estimate']``.
    """
    sol = solve_characteristics(scene, n_modes=n_modes, inner_sigma=scene.inner_sigma_eff)
    check_stresses(scene, "accurate", [sol["sigma"], sol["wall"], sol["axis"]])
    # local: each end stress against itself, where the field spans decades
    check_estimate(scene, "accurate", "local error estimate", sol["local_error_estimate"])
    A = scene.family.projected_area(scene.r, scene.eta_faces)
    force = np.sum(np.multiply(A, sol["sigma"], out=A), axis=1)
    meta = {"method": "accurate", "solver": "characteristics", "n_modes": sol["n_modes"],
            "error_estimate": sol["error_estimate"],
            "field_error_estimate": sol["field_error_estimate"], "pieces": _pieces(scene)}
    tables, extra = surface_loads(scene, sol["sigma"], None, inner_eff=sol["axis"],
                                  inner_regions=sol["inner_regions"])
    return Result(case=scene.case, wall=annular_wall_table(scene, sol["wall"], sol["axis"], force),
                  field=Lazy(lambda: annular_field_table(scene, sol["sigma"])), scene=scene,
                  meta={**meta, **extra}, tables=tables)


#: The one dispatch: (kind of scene, method) -> the function that solves it. Every function
#: takes the scene and ``n_modes`` (Chebyshev points of the high-accuracy solvers, see
#: :func:`solve`) and returns a :class:`~psarc.result.Result`.
SOLVERS = {
    ("centred", "explicit"): lambda scene, n_modes: solve_explicit(scene),
    ("centred", "accurate"): solve_accurate_result,
    ("vessel", "explicit"): lambda scene, n_modes: solve_vessel_explicit(scene),
    ("vessel", "accurate"): solve_vessel_accurate,
    ("annular", "explicit"): lambda scene, n_modes: solve_annular_explicit(scene),
    ("annular", "accurate"): solve_annular_accurate,
}


def solve_scene(scene: SceneLike, method: str = "explicit", n_modes: int | None = None) -> Result:
    """Solve a built scene (:func:`build_scene`) by ``method``: the :data:`SOLVERS` entry of
    its kind.

    Parameters
    ----------
    scene : Scene or VesselScene
        From :func:`build_scene` or a case module's ``build_scene``.
    method : {"explicit", "accurate"}
        See :func:`solve`.
    n_modes : int, optional
        See :func:`solve`.

    Returns
    -------
    Result
    """
    if n_modes is not None:
        check_n_modes(n_modes)
    if method == "accurate":
        sections = [scene.silo, scene.hopper] if scene.kind == "vessel" else [scene]
        n_arcs = sum(s.r.size for s in sections)
        default = DEFAULT_NODES if scene.kind == "annular" else DEFAULT_MODES
        check_cost(n_arcs - len(sections), sections[0].n_cells,
                   n_arcs * resolutions(n_modes, default)[1],
                   what=f"{scene.case} (accurate) needs")
    result = SOLVERS[(scene.kind, check_method(method))](scene, n_modes)
    # every 3D field carries its Mohr-Coulomb utilisation (psarc.result.with_admissibility)
    return with_admissibility(check_result(scene, method, result))


def solve(case: str, method: str = "explicit", *, n_modes: int | None = None, **params) -> Result:
    """Solve a case study with the principal stress arc method.

    Parameters
    ----------
    case : str
        One of ``psarc.cases.CASES``: ``"silo2d"``, ``"wedge2d"``, ``"silo3d"``, ``"cone3d"``,
        ``"silo_wedge2d"``, ``"silo_cone3d"`` (silo above a hopper), ``"insert3d"`` (cone hopper
        with a conical insert), ``"rathole3d"`` (cone hopper with a conical rat hole).
    method : {"explicit", "accurate"}
        ``"explicit"``: the reference first-order march shared with the QBasic programs and the
        spreadsheets. ``"accurate"``: a high-accuracy solver of the same continuous equations
        (spectral for the centred families, :mod:`psarc.solvers.spectral`; the method of
        characteristics for insert3d and rathole3d, :mod:`psarc.solvers.characteristics`),
        with an error estimate in ``Result.meta["error_estimate"]``.
    n_modes : int, optional
        Chebyshev points of the high-accuracy solver's coarser resolution; the finer has
        ``n + max(4, n // 2)`` and their difference is the error estimate
        (:func:`psarc.params.resolutions`): the spectral solver's modes across the arc
        (default 24), the method of characteristics' points along the march per smooth region
        (default 40). At least 4. Ignored by the explicit march.
    **params
        The case's parameters, SI units in the names (``phi_deg``, ``phi_w_deg``,
        ``rho_kg_m3``, ``state``, ``surcharge_Pa``, ``cohesion_Pa``, ``J``, ``g``,
        ``n_cells``, ``n_arcs``; silo: ``half_width_m``, ``height_m``; hopper: ``alpha_deg``,
        ``height_m``, ``outlet_half_width_m``, ``apex_cutoff``, ``spacing``).

    Returns
    -------
    Result
        ``wall`` and ``field`` tables (stresses in Pa, lengths in m).

    Raises
    ------
    ValueError
        For an unknown case, method or parameter, or a value outside its range.

    Examples
    --------
    >>> res = solve("silo2d", phi_deg=30, phi_w_deg=20, rho_kg_m3=1000, half_width_m=1,
    ...             height_m=5)
    >>> bool((res.wall["tau_w_Pa"] >= 0).all())
    True
    """
    check_method(method)
    return solve_scene(build_scene(case, **params), method, n_modes)
