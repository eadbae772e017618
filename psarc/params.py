"""Parameters of the case studies: names with units, defaults, allowed ranges, validation.

Every case module declares its parameters as a tuple of :class:`Param`; :func:`validate`
checks a user's keyword arguments against it at the boundary, so that no NaN or nonsense
reaches the physics. The CLI (``psarc cases``) prints the same table.
"""
from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import Any

import numpy as np


@dataclass(frozen=True)
class Param:
    """One input of a case study.

    ``lo``/``hi`` are the allowed range; ``lo_open``/``hi_open`` say whether the end itself is
    excluded. ``kind`` is "float", "int" or "choice" (with ``choices``). ``default`` None
    means required, unless ``optional`` (then None is a valid value meaning "automatic").
    """

    name: str
    unit: str
    description: str
    default: Any = None
    lo: float | None = None
    hi: float | None = None
    lo_open: bool = False
    hi_open: bool = False
    kind: str = "float"
    choices: tuple = ()
    optional: bool = False
    #: A physical upper bound inside the range (an input above it is refused with
    #: ``bound_reason``): it keeps every product of the inputs far from float overflow.
    bound: float | None = None
    bound_reason: str = ""
    #: A physical lower bound inside the range (refused with ``bound_reason``); with
    #: ``zero_allowed`` the value 0 (meaning "none", e.g. no outlet) is accepted below it.
    bound_lo: float | None = None
    zero_allowed: bool = False

    def range_text(self) -> str:
        """The allowed range as text: ``[lo, hi)`` (open ends in parentheses) or the choices."""
        if self.kind == "choice":
            return " | ".join(self.choices)
        lo = "-inf" if self.lo is None else f"{self.lo:g}"
        hi = "inf" if self.hi is None else f"{self.hi:g}"
        left = "(" if self.lo_open or self.lo is None else "["
        right = ")" if self.hi_open or self.hi is None else "]"
        return f"{left}{lo}, {hi}{right}"

    def check(self, value):
        """Return the value converted to its kind, or raise ValueError naming the rule.

        Parameters
        ----------
        value : float, int, str or None
            The input, in the parameter's unit (:attr:`unit`).

        Returns
        -------
        float, int, str or None
            ``value`` as :attr:`kind` (None only if :attr:`optional`), in :attr:`unit`.

        Raises
        ------
        ValueError
            Missing, not a single value, of the wrong kind, or outside the range or bound.
        """
        if value is None:
            if self.optional:
                return None
            raise ValueError(f"{self.name} is required ({self.description}, {self.unit})")
        if np.ndim(value) != 0 or isinstance(value, (list, tuple, dict, set)):
            raise ValueError(f"{self.name} must be a single value, not an array or sequence; "
                             f"got {_short(value)}")
        if self.kind == "choice":
            if not isinstance(value, str) or value not in self.choices:
                raise ValueError(
                    f"{self.name} must be one of {', '.join(self.choices)}; got {value!r}"
                )
            return value
        if isinstance(value, bool):
            raise ValueError(f"{self.name} must be a number, got {value!r}")
        if self.kind == "int":
            if isinstance(value, (int, np.integer)):
                value = int(value)
            elif isinstance(value, float) and value.is_integer():
                value = int(value)
            else:
                raise ValueError(f"{self.name} must be a whole number, got {_short(value)}")
        else:
            try:
                value = float(value)
            except OverflowError:  # an integer beyond double range (e.g. 400 digits)
                raise ValueError(f"{self.name} must be finite [{self.unit}], got an integer of "
                                 f"{len(str(abs(int(value))))} digits") from None
            except (TypeError, ValueError):
                raise ValueError(
                    f"{self.name} must be a number [{self.unit}], got {value!r}"
                ) from None
            if not math.isfinite(value):
                raise ValueError(f"{self.name} must be finite [{self.unit}], got {value!r}")
        if self.lo is not None and (value < self.lo or (self.lo_open and value == self.lo)):
            raise ValueError(
                f"{self.name} must be in {self.range_text()} [{self.unit}], got {_short(value)}"
            )
        if self.hi is not None and (value > self.hi or (self.hi_open and value == self.hi)):
            raise ValueError(
                f"{self.name} must be in {self.range_text()} [{self.unit}], got {_short(value)}"
            )
        if self.bound is not None and value > self.bound:
            raise ValueError(f"{self.name} must be at most {self.bound:g} [{self.unit}] (physical "
                             f"bound: {self.bound_reason}), got {_short(value)}")
        if (self.bound_lo is not None and value < self.bound_lo
                and not (self.zero_allowed and value == 0.0)):
            least = "0 or at least" if self.zero_allowed else "at least"
            raise ValueError(f"{self.name} must be {least} {self.bound_lo:g} [{self.unit}] "
                             f"(physical bound: {self.bound_reason}), got {_short(value)}")
        return value


def _short(value) -> str:
    """``repr(value)`` cut to one short line (a 400-digit integer, an array)."""
    text = " ".join(repr(value).split())
    return text if len(text) <= 60 else f"{text[:40]}... ({len(text)} characters)"


#: Physical upper bounds (docs/robustness.md): far beyond any bulk solid, silo or test rig, and
#: low enough that no product of them (stresses ~ rho g H, surcharge, T) overflows a double.
#: Bulk density: the densest element (osmium) is 22,590 kg/m3; gravity: geotechnical
#: centrifuges reach about 1,000 g; surcharge and cohesion: 1 TPa, a hundred times the
#: strength of steel (the tensile parameter T = c / tan(phi) has the same bound, below).
MAX_DENSITY = 1e6      # [kg/m3]
MAX_GRAVITY = 1e5      # [m/s2]
MAX_STRESS = 1e12      # [Pa]
#: The material ratio J = (1 + sin phi) / (1 - sin phi) is 1e6 at phi = 89.9 deg; 1e12 is
#: beyond every solid and keeps k = J^(+-1) products representable.
MAX_J = 1e12
STRESS_REASON = "a hundred times the strength of steel; stresses must stay representable"
#: Physical bounds of every length (heights, half-widths, radii, the outlet, the insert, the rat
#: hole; docs/robustness.md): from a 1 mm laboratory model (a hopper outlet a few grains of a
#: fine sand wide) to a 1 km structure (the tallest silos are about 100 m high). Inside them
#: every cell area and volume of a grid within the size caps of psarc.grid is a normal double
#: (but towards an apex cut off at a tiny apex_cutoff: psarc.grid.check_normal_cells).
MIN_LENGTH = 1e-3      # [m]
MAX_LENGTH = 1e3       # [m]
LENGTH_REASON = "from a 1 mm laboratory model to a 1 km structure"
#: The bounds of a length, as Param fields.
LENGTH = dict(bound_lo=MIN_LENGTH, bound=MAX_LENGTH, bound_reason=LENGTH_REASON)


#: Every parameter of the case studies, declared once. A case takes its parameters from here
#: (:func:`select`); where one case needs a different default, description or range, the
#: difference is written beside the case's selection, not as a second declaration.
PARAMETERS = {p.name: p for p in (
    # material and state (docs/theory.md section 2)
    Param("phi_deg", "deg", "effective angle of internal friction", 30.0, 0.0, 89.0),
    Param("phi_w_deg", "deg", "wall friction angle (at most phi_deg)", 20.0, 0.0, 89.0),
    Param("rho_kg_m3", "kg/m3", "bulk density", 1000.0, 0.0, None, lo_open=True,
          bound=MAX_DENSITY, bound_reason="the densest element, osmium, is 22,590 kg/m3"),
    Param("state", "-", "flow state: passive (discharge) or active (filling)", "passive",
          kind="choice", choices=("passive", "active")),
    Param("surcharge_Pa", "Pa", "overpressure on the first arc", 0.0, 0.0, None,
          bound=MAX_STRESS, bound_reason=STRESS_REASON),
    Param("cohesion_Pa", "Pa", "cohesion c; T = c / tan(phi)", 0.0, 0.0, None,
          bound=MAX_STRESS, bound_reason=STRESS_REASON),
    Param("J", "-", "material ratio override (default: Mohr-Coulomb)", None, 1.0, None,
          bound=MAX_J, bound_reason="J is 1e6 at phi = 89.9 deg",
          optional=True),
    Param("g", "m/s2", "gravitational acceleration", 9.81, 0.0, None, lo_open=True,
          bound=MAX_GRAVITY, bound_reason="geotechnical centrifuges reach about 1,000 g"),
    # geometry (docs/theory.md section 3, docs/theory-3d.md section 4, docs/theory-insert.md)
    Param("half_width_m", "m", "silo half-width (2D) or radius (3D) b", 1.0, 0.0, None,
          lo_open=True, **LENGTH),
    Param("height_m", "m", "height of the top of the wall above the apex", 3.0, 0.0, None,
          lo_open=True, **LENGTH),
    Param("silo_height_m", "m", "height of the silo wall above the transition", 5.0, 0.0, None,
          lo_open=True, **LENGTH),
    Param("alpha_deg", "deg", "hopper half-angle from the vertical", 20.0, 0.0, 90.0, True, True),
    Param("outlet_half_width_m", "m",
          "outlet half-width (2D) or radius (3D); 0: march towards the apex", 0.0, 0.0, None,
          zero_allowed=True, **LENGTH),
    Param("apex_cutoff", "-", "with no outlet: stop at this fraction of the top wall length",
          1e-3, 0.0, 1.0, True, True),
    Param("spacing", "-", "arc spacing: geometric (steps proportional to r) or uniform",
          "geometric", kind="choice", choices=("geometric", "uniform")),
    Param("transition", "-", "lens weight at the transition: columns (each vertical column's "
          "own) or scaled (in proportion to the vertical force)", "columns", kind="choice",
          choices=("columns", "scaled")),
    Param("phi_wi_deg", "deg", "insert wall friction angle (at most phi_deg)", 20.0, 0.0, 90.0,
          hi_open=True),
    Param("insert_half_angle_deg", "deg", "insert (apex-up cone) half-angle from the vertical",
          30.0, 0.0, 90.0, True, True),
    Param("insert_apex_height_m", "m", "height of the insert apex above the hopper apex", 1.5,
          0.0, None, lo_open=True, **LENGTH),
    Param("insert_base_radius_m", "m", "radius of the insert base", 0.3, 0.0, None,
          lo_open=True, **LENGTH),
    Param("rathole_half_angle_deg", "deg",
          "rat-hole half-angle from the vertical (or give the top diameter)", None, 0.0, 90.0,
          True, True, optional=True),
    Param("rathole_top_diameter_m", "m",
          "rat-hole diameter at the top of the wall (or give the half-angle)", None, 0.0, None,
          lo_open=True, optional=True, **LENGTH),
    # grid (docs/theory.md section 5.6)
    Param("n_cells", "-", "cells across each arc (crown to wall)", 40, 1, 5000, kind="int"),
    Param("n_arcs", "-", "march steps (default: chosen for Courant number 0.9)", None, 1, 10**6,
          kind="int", optional=True),
    Param("n_arcs_silo", "-", "silo march steps (default: Courant number 0.9)", None, 1, 10**6,
          kind="int", optional=True),
    Param("n_arcs_hopper", "-", "hopper march steps (default: Courant number 0.9)", None, 1,
          10**6, kind="int", optional=True),
)}


def select(*names: str, **changes: dict) -> tuple[Param, ...]:
    """The declared parameters ``names``, in that order, for one case.

    Parameters
    ----------
    *names : str
        Names of :data:`PARAMETERS`.
    **changes : dict
        Parameter name -> the fields that differ in this case (e.g. a default), applied with
        :func:`dataclasses.replace`.

    Returns
    -------
    tuple of Param
    """
    unknown = sorted((set(names) | set(changes)) - set(PARAMETERS))
    if unknown:
        raise KeyError(f"undeclared parameter(s): {', '.join(unknown)}")
    return tuple(dataclasses.replace(PARAMETERS[n], **changes.get(n, {})) for n in names)


MATERIAL_PARAMS = select("phi_deg", "phi_w_deg", "rho_kg_m3", "state", "surcharge_Pa",
                         "cohesion_Pa", "J", "g")
GRID_PARAMS = select("n_cells", "n_arcs")
#: The annular cases (insert, rat hole) need a few cells across the annulus (the hoop stress is a
#: finite difference across it) and, with no grid-size cap of their own, a bounded count.
ANNULAR_GRID_PARAMS = select("n_cells", "n_arcs", n_cells={
    "description": "cells across each arc (inner surface to wall)", "lo": 4, "hi": 1000})
SILO_PARAMS = select("half_width_m", "height_m", height_m={
    "description": "height of the wall above the base", "default": 10.0})
HOPPER_PARAMS = select("alpha_deg", "height_m", "outlet_half_width_m", "apex_cutoff", "spacing")


def validate(case: str, spec: tuple[Param, ...], params: dict) -> dict:
    """Check ``params`` against ``spec``; fill defaults; reject unknown names.

    Parameters
    ----------
    case : str
        The case, named in the messages.
    spec : tuple of Param
        The case's parameters (``PARAMS``).
    params : dict
        The user's keyword arguments.

    Returns
    -------
    dict
        Every parameter of ``spec``, converted to its kind, defaults filled in.

    Raises
    ------
    ValueError
        Naming the parameter, the rule and the value received.
    """
    known = {p.name: p for p in spec}
    unknown = sorted(set(params) - set(known))
    if unknown:
        raise ValueError(f"unknown parameter(s) for case {case!r}: {', '.join(unknown)}; "
                         f"valid: {', '.join(known)}")
    out = {}
    for p in spec:
        out[p.name] = p.check(params.get(p.name, p.default))
    # Cross-parameter rules (each applies to the cases that have its parameters).
    if "phi_w_deg" in out and out["phi_w_deg"] > out["phi_deg"]:
        raise ValueError(
            f"phi_w_deg must not exceed phi_deg ({out['phi_deg']}); got "
            f"{out['phi_w_deg']} (a wall rougher than the solid: no arc meets the wall)"
        )
    if "phi_wi_deg" in out and out["phi_wi_deg"] > out["phi_deg"]:
        raise ValueError(f"phi_wi_deg must not exceed phi_deg ({out['phi_deg']}); got "
                         f"{out['phi_wi_deg']} (an insert rougher than the solid: no arc meets "
                         "the insert)")
    if "insert_apex_height_m" in out and out["insert_apex_height_m"] >= out["height_m"]:
        raise ValueError(f"insert_apex_height_m must be below height_m ({out['height_m']}); "
                         f"got {out['insert_apex_height_m']}")
    if "rathole_half_angle_deg" in out:
        a, dia = out["rathole_half_angle_deg"], out["rathole_top_diameter_m"]
        if a is None and dia is None:
            raise ValueError("the rat hole's size has no default: give exactly one of "
                             "rathole_half_angle_deg and rathole_top_diameter_m")
        if a is not None and dia is not None:
            raise ValueError("give exactly one of rathole_half_angle_deg and "
                             f"rathole_top_diameter_m; got both ({a!r} deg and {dia!r} m)")
    if "silo_height_m" in out and out["outlet_half_width_m"] >= out["half_width_m"]:
        raise ValueError(f"outlet_half_width_m must be below half_width_m "
                         f"({out['half_width_m']} m, the hopper top); got "
                         f"{out['outlet_half_width_m']}")
    if out.get("cohesion_Pa", 0.0) > 0.0:
        if out["phi_deg"] == 0.0:
            raise ValueError(
                "cohesion_Pa > 0 needs phi_deg > 0 (T = c / tan(phi)); got phi_deg = 0"
            )
        T = out["cohesion_Pa"] / max(math.tan(math.radians(out["phi_deg"])), 1e-300)
        if not T <= MAX_STRESS:
            raise ValueError(f"cohesion_Pa / tan(phi_deg) = T must be at most 1e12 Pa; got "
                             f"T = {T:.3g} Pa from cohesion_Pa={out['cohesion_Pa']!r}, "
                             f"phi_deg={out['phi_deg']!r}")
    return out


def resolutions(n_modes, default: int) -> tuple[int, int]:
    """The two resolutions of a high-accuracy solver: ``(n, n + max(4, n // 2))``.

    ``n_modes`` has one meaning for both solvers: the number of Chebyshev points of the
    coarser of two resolutions, whose difference is the error estimate; the points lie across
    the arc for the spectral solver (the modes of an even function, docs/theory.md section 6)
    and along the march in each smooth region for the method of characteristics
    (docs/theory-insert.md I-11).

    Parameters
    ----------
    n_modes : int or None
        The coarser resolution, at least 4; None for ``default``. [-]
    default : int
        The solver's default. [-]

    Returns
    -------
    coarse, fine : int

    Raises
    ------
    ValueError
        Not a whole number in [4, :data:`MAX_MODES`] (fewer are too few for the two-resolution
        error estimate).
    """
    n = default if n_modes is None else check_n_modes(n_modes)
    return n, n + max(4, n // 2)


#: Most Chebyshev points of a high-accuracy solver's coarser resolution. The spectral solver's
#: error estimate stops falling (round-off, about 1e-13) well below 64 points, and its cost
#: grows like n^3 per arc: 256 points take seconds, 3000 minutes (docs/robustness.md).
MAX_MODES = 256


def check_n_modes(n_modes) -> int:
    """``n_modes`` as an int if it is a whole number in [4, :data:`MAX_MODES`]; else ValueError.

    Parameters
    ----------
    n_modes : int
        Chebyshev points of the coarser resolution. [-]

    Returns
    -------
    int
    """
    n = Param("n_modes", "-", "Chebyshev points of the coarser resolution", kind="int",
              bound=MAX_MODES, bound_reason="more points add cost, not accuracy").check(n_modes)
    if n < 4:
        raise ValueError(f"n_modes must be at least 4, got {n} (too few for the two-resolution "
                         "error estimate)")
    return n
