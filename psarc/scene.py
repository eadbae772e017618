"""A scene: one vessel section, one material, one state, one grid, ready to march.

A case module turns validated user parameters into a :class:`Scene`; the solvers
(:mod:`psarc.solvers.march`, :mod:`psarc.solvers.spectral`) take a scene and return stresses.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Protocol

import numpy as np

from . import material as mat
from .annular import ANNULAR
from .geometry import HOPPER, SILO, CentredFamily, centred_family
from .grid import arc_grid


class SceneLike(Protocol):
    """What every scene offers the dispatch and the result tables: :class:`Scene` (one
    marched section) and :class:`psarc.vessel.VesselScene` (a silo above a hopper)."""

    case: str
    inputs: dict

    @property
    def kind(self) -> str: ...          # "centred", "annular" or "vessel"

    @property
    def T(self) -> float: ...           # tensile parameter c / tan(phi) [Pa]

    @property
    def k_ratio(self) -> float: ...     # sigma_theta' / sigma_R' [-]

    @property
    def gamma(self) -> float: ...       # unit weight rho g [N/m3]

    @property
    def state(self) -> str: ...         # "passive" or "active"

    @property
    def vessel_factor(self) -> float: ...   # half-section or radian to the whole vessel [-]


@dataclass(frozen=True, eq=False)
class Scene:
    """Everything a solver needs for one marched section.

    Attributes
    ----------
    case : str
    family : CentredFamily
    r : ndarray
        Arc labels from the top down (silo: wall-contact height; hopper: distance of the wall
        contact from the apex along the wall). [m]
    eta_faces : ndarray
        Cell faces in the normalised arc co-ordinate, 0 (crown) to 1 (wall). [-]
    J : float
        Material ratio of effective stresses. [-]
    k_ratio : float
        ``sigma_theta' / sigma_R'`` (J passive, 1/J active). [-]
    beta : float
        Wall contact angle of the state. [rad]
    T : float
        Tensile parameter ``c / tan(phi)``. [Pa]
    gamma : float
        Unit weight ``rho g``. [N/m3]
    sigma_top_eff : float
        Effective radial stress on the first arc: surcharge + T. [Pa]
    state : str
    inputs : dict
        The validated user inputs.
    inner : {"axis", "insert", "rathole"}
        What bounds the arcs on the inside: the axis of symmetry (centred families), an
        insert or a rat hole (annular families, :mod:`psarc.annular`); it chooses the surface
        tables of the result (:func:`psarc.loads.surface_loads`).
    inner_sigma_eff : float or None
        A prescribed effective radial stress on the inner boundary (the free surface of a rat
        hole, ``T / k``, docs/theory-insert.md I-6); None where the boundary carries none. [Pa]
    """

    case: str
    family: CentredFamily
    r: np.ndarray
    eta_faces: np.ndarray
    J: float
    k_ratio: float
    beta: float
    T: float
    gamma: float
    sigma_top_eff: float
    state: str
    inputs: dict = field(default_factory=dict)
    inner: str = "axis"
    inner_sigma_eff: float | None = None

    @property
    def kind(self) -> str:
        """The kind of scene, which chooses the solver (:data:`psarc.solve.SOLVERS`):
        ``"centred"`` (arcs centred on the axis) or ``"annular"`` (an inner surface)."""
        return "annular" if self.family.kind == ANNULAR else "centred"

    @property
    def n_cells(self) -> int:
        return self.eta_faces.size - 1

    @property
    def eta_centres(self) -> np.ndarray:
        return 0.5 * (self.eta_faces[1:] + self.eta_faces[:-1])

    @property
    def vessel_factor(self) -> float:
        """Factor from one half-section (2D, per m depth) or one radian (3D) to the whole vessel."""
        return 2.0 * math.pi if self.family.axisymmetric else 2.0


#: Tolerance of the sign check: an effective stress below ``-SIGN_TOL`` times the scene's
#: stress scale (:func:`stress_scale`) is tension, not rounding.
SIGN_TOL = 1e-9


def stress_scale(scene) -> float:
    """The scene's own stress scale: ``|T|`` + surcharge + the weight of a column as high as
    the top arc's label (of every section of a vessel). [Pa]

    Parameters
    ----------
    scene : Scene or VesselScene
        A built scene.

    Returns
    -------
    float
    """
    parts = [scene.silo, scene.hopper] if scene.kind == "vessel" else [scene]
    return abs(scene.T) + abs(parts[0].sigma_top_eff - parts[0].T) + sum(
        abs(p.gamma * float(p.r[0])) for p in parts)


def check_stresses(scene, method: str, sigma_eff) -> None:
    """A ValueError unless every effective radial stress is finite and compressive.

    ``sigma_R' = sigma_R + T >= 0`` is the model's premise (a cohesive solid carries tension
    down to ``-T``, docs/theory.md section 2); below ``-SIGN_TOL`` times :func:`stress_scale`
    the solver has not resolved the inputs. Called on the raw arrays before a result is built.

    Parameters
    ----------
    scene : Scene or VesselScene
        The solved scene, named in the message.
    method : str
        The method, named in the message.
    sigma_eff : sequence of array_like
        Effective radial stresses (field, wall, axis). [Pa]
    """
    what = f"{scene.case} ({method})"
    tol = SIGN_TOL * stress_scale(scene)
    for arr in sigma_eff:
        arr = np.asarray(arr, dtype=float)
        low, high = (float(np.min(arr)), float(np.max(arr))) if arr.size else (0.0, 0.0)
        if not (math.isfinite(low) and math.isfinite(high)):   # a NaN reaches both
            raise ValueError(f"{what}: the stresses must be finite; got "
                             f"{int(np.sum(~np.isfinite(arr)))} non-finite values (the inputs "
                             "are beyond double precision or what the solver resolves): use "
                             "milder inputs")
        if low < -tol:
            raise ValueError(f"{what}: the effective stresses must be compressive (sigma_R + T "
                             f">= 0); got {low:.3g} Pa: the solver did not resolve these inputs; "
                             "use method='explicit' or milder inputs")


class Differences:
    """Second-order differences at the sampled points ``x`` (increasing or decreasing, at least
    three): the formulas and operations of ``numpy.gradient(f, x, edge_order=2)`` (the same
    values, bit for bit, also for uniform spacing), with the coefficients computed once, and
    along the first axis on any block of rows.

    Parameters
    ----------
    x : array_like
        The points. [any unit]
    """

    def __init__(self, x):
        d = np.diff(np.asarray(x, dtype=float))
        if d.size < 2:
            raise ValueError(f"x must have at least 3 points for second-order differences, got "
                             f"{d.size + 1}")
        self.n, self.uniform = d.size + 1, bool(np.all(d == d[0]))
        if self.uniform:
            h = d[0]
            self.twice = 2. * h
            self.first, self.last = (-1.5 / h, 2. / h, -0.5 / h), (0.5 / h, -2. / h, 1.5 / h)
            return
        dx1, dx2 = d[0:-1], d[1:]
        self.abc = (-(dx2) / (dx1 * (dx1 + dx2)), (dx2 - dx1) / (dx1 * dx2),
                    dx1 / (dx2 * (dx1 + dx2)))
        dx1, dx2 = d[0], d[1]
        self.first = (-(2. * dx1 + dx2) / (dx1 * (dx1 + dx2)), (dx1 + dx2) / (dx1 * dx2),
                      - dx1 / (dx2 * (dx1 + dx2)))
        dx1, dx2 = d[-2], d[-1]
        self.last = ((dx2) / (dx1 * (dx1 + dx2)), - (dx2 + dx1) / (dx1 * dx2),
                     (2. * dx2 + dx1) / (dx2 * (dx1 + dx2)))

    def blocks(self, rows: int):
        """The blocks of the points for :meth:`rows`.

        Parameters
        ----------
        rows : int
            Points per block (the last may have fewer). [-]

        Yields
        ------
        tuple of int
            ``(i0, i1, lo, hi)``: the block ``i0:i1`` and the points ``lo:hi`` its
            differences read.
        """
        for i0 in range(0, self.n, rows):
            i1 = min(i0 + rows, self.n)
            yield i0, i1, max(min(i0 - 1, self.n - 3), 0), min(max(i1 + 1, 3), self.n)

    def rows(self, g, lo: int, i0: int, i1: int):
        """Differences along the first axis at the points ``i0:i1`` of one block.

        Parameters
        ----------
        g : ndarray
            Values at the points ``lo:lo + len(g)`` along the first axis. [any unit]
        lo, i0, i1 : int
            The first point of ``g`` and the block (:meth:`blocks`). [-]

        Returns
        -------
        ndarray
            ``dg/dx`` at the points ``i0:i1``, shape ``(i1 - i0,) + g.shape[1:]``.
        """
        out = np.empty((i1 - i0,) + g.shape[1:])
        j0, j1 = max(i0, 1), min(i1, self.n - 1)      # the inner points of the block
        if j1 > j0:
            f0, f1, f2 = (g[j0 + k - lo:j1 + k - lo] for k in (-1, 0, 1))
            if self.uniform:
                out[j0 - i0:j1 - i0] = (f2 - f0) / self.twice
            else:
                a, b, c = (v[j0 - 1:j1 - 1].reshape((-1,) + (1,) * (g.ndim - 1))
                           for v in self.abc)
                out[j0 - i0:j1 - i0] = a * f0 + b * f1 + c * f2
        for end, (a, b, c), at in ((0, self.first, (0, 1, 2)),
                                   (self.n - 1, self.last, (-3, -2, -1))):
            if i0 <= end < i1:
                f0, f1, f2 = (g[k % self.n - lo] for k in at)
                out[end - i0] = a * f0 + b * f1 + c * f2
        return out

    def columns(self, g):
        """Differences along the last axis.

        Parameters
        ----------
        g : ndarray
            Values at all the points along the last axis. [any unit]

        Returns
        -------
        ndarray
            ``dg/dx``, of the shape of ``g``.
        """
        out = np.empty(g.shape)
        if self.uniform:
            out[..., 1:-1] = (g[..., 2:] - g[..., :-2]) / self.twice
        else:
            a, b, c = self.abc
            out[..., 1:-1] = a * g[..., :-2] + b * g[..., 1:-1] + c * g[..., 2:]
        for end, (a, b, c), at in ((0, self.first, (0, 1, 2)), (-1, self.last, (-3, -2, -1))):
            out[..., end] = a * g[..., at[0]] + b * g[..., at[1]] + c * g[..., at[2]]
        return out


def coefficients(scene: Scene):
    """Coefficient arrays ``A, B, W, dr`` of the explicit march for a scene (docs/theory.md 5.2).

    ``A[i, j]``: projected area of cell j on arc i; ``B[i, f]``: side-flux coefficient of face f
    on the upper arc of step i; ``W[i, j]``: exact weight of cell j between arcs i and i+1;
    ``dr[i] = r[i] - r[i+1]``.

    Parameters
    ----------
    scene : Scene
        A centred or annular scene.

    Returns
    -------
    A : ndarray, shape (n_arcs + 1, n_cells)
        Projected cell areas (2D [m], 3D [m2/rad]).
    B : ndarray, shape (n_arcs, n_cells + 1)
        Side-flux coefficients (2D [-], 3D [m]).
    W : ndarray, shape (n_arcs, n_cells)
        Cell weights (2D [N/m], 3D [N/rad]).
    dr : ndarray, shape (n_arcs,)
        Step lengths. [m]
    """
    fam, r, ef = scene.family, scene.r, scene.eta_faces
    A = fam.projected_area(r, ef)
    B = fam.flux_coefficient(r[:-1], ef, scene.k_ratio)
    W = scene.gamma * fam.cell_volume(r[1:], r[:-1], ef)
    return A, B, W, r[:-1] - r[1:]


def build_centred_scene(case: str, p: dict, kind: str, axisymmetric: bool) -> Scene:
    """Scene of a parallel-sided silo or a wedge/cone hopper from validated parameters ``p``.

    Parameters
    ----------
    case : str
        The case's name, kept in the scene.
    p : dict
        Parameters validated by :func:`psarc.params.validate` (SI, units in the names).
    kind : {"silo", "hopper"}
        The arc family (docs/theory.md section 3).
    axisymmetric : bool
        3D (True) or plane strain (False).

    Returns
    -------
    Scene
        The grid (:func:`psarc.grid.arc_grid`), the family and the material constants.
    """
    state = p["state"]
    J = p["J"] if p["J"] is not None else mat.material_ratio_mohr_coulomb(p["phi_deg"])
    k = mat.ratio_theta_to_R(J, state)
    beta = mat.contact_angle(p["phi_deg"], p["phi_w_deg"], state)
    T = mat.tensile_parameter(p["cohesion_Pa"], p["phi_deg"])
    eta_faces = np.linspace(0.0, 1.0, p["n_cells"] + 1)
    if kind == SILO:
        fam = centred_family(SILO, alpha_rad=0.0, beta_rad=beta, state=state,
                             half_width_m=p["half_width_m"], axisymmetric=axisymmetric)
        r_top, r_end, spacing = p["height_m"], 0.0, "uniform"
    else:
        alpha = math.radians(p["alpha_deg"])
        fam = centred_family(HOPPER, alpha_rad=alpha, beta_rad=beta, state=state,
                             axisymmetric=axisymmetric)
        if fam.theta_w >= 0.5 * math.pi:
            raise ValueError(
                "alpha_deg + beta must be below 90 deg (arcs would fold back past the "
                "horizontal); "
                f"got alpha_deg={p['alpha_deg']} and beta={math.degrees(beta):.4g} deg "
                f"({state} state): use a steeper hopper or a smoother wall"
            )
        r_top = p["height_m"] / math.cos(alpha)
        r_top_half = r_top * math.sin(alpha)
        if p["outlet_half_width_m"] >= r_top_half:
            raise ValueError(
                f"outlet_half_width_m must be below the top half-width "
                f"height_m*tan(alpha) = {r_top_half:.6g} m; got {p['outlet_half_width_m']}"
            )
        r_end = (p["outlet_half_width_m"] / math.sin(alpha) if p["outlet_half_width_m"] > 0
                 else p["apex_cutoff"] * r_top)
        if not r_end >= 1e-100 * r_top:  # the apex stresses ~ r^(lambda - 1) leave double range
            raise ValueError(
                f"the last arc's wall length underflows the supported range (apex_cutoff="
                f"{p['apex_cutoff']!r}, outlet_half_width_m={p['outlet_half_width_m']!r}): its "
                f"cells and apex stresses would underflow to 0 or overflow in double precision; "
                f"use apex_cutoff >= 1e-100 (of the top wall length; an outlet likewise)"
            )
        spacing = p["spacing"]
    r = arc_grid(fam, r_top, r_end, p["n_arcs"], spacing, eta_faces, k)
    return Scene(case=case, family=fam, r=r, eta_faces=eta_faces, J=J, k_ratio=k, beta=beta, T=T,
                 gamma=p["rho_kg_m3"] * p["g"], sigma_top_eff=p["surcharge_Pa"] + T, state=state,
                 inputs=dict(p))
