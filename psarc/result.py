"""Result tables of a PSA solution, with unit-bearing column names."""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import pandas as pd

from .admissibility import META_KEYS, admissibility, utilisation, utilisation_summary
from .azimuthal import hoop_stress_equilibrium
from .material import wall_stresses
from .scene import Scene

try:  # pandas >= 3: a table made of given blocks, as they are (no copy, no consolidation)
    from pandas.api.internals import create_dataframe_from_blocks
except ImportError:  # older pandas: the table is made of the blocks' rows
    create_dataframe_from_blocks = None


class Lazy:
    """A table of a :class:`Result` computed on first access: ``Lazy(make)``, ``make()`` -> table.

    A solver passes ``field=Lazy(lambda: ...)`` (or ``slices=``) instead of the table; the
    Result calls ``make`` once, when the attribute is first read, and keeps the table. The
    closure holds only arrays the solver no longer changes, so the table is the same, bit for
    bit, whenever it is made.
    """

    __slots__ = ("make",)

    def __init__(self, make):
        self.make = make


class LazyMeta(dict):
    """A ``meta`` dict some of whose entries are computed on first read: the entries named in
    ``keys`` come from ``make()`` (a dict) when one of them is read, or when the whole dict
    is (iteration, ``len``, ``repr``, copies, pickling). Reading any other entry costs nothing,
    so a design study that reads ``meta["error_estimate"]`` does not pay for a summary of the
    field (:func:`psarc.azimuthal.with_admissibility`).

    Parameters
    ----------
    data : dict
        The entries known now.
    keys : iterable of str
        The names ``make`` may add.
    make : callable
        ``make() -> dict``, called at most once.
    """

    def __init__(self, data, keys, make):
        super().__init__(data)
        self._keys = frozenset(keys)
        self._make = make

    def _resolve(self):
        if self._make is not None:
            make, self._make = self._make, None
            super().update(make())

    def __missing__(self, key):
        if key in self._keys and self._make is not None:
            self._resolve()
            return self[key]
        raise KeyError(key)

    def get(self, key, default=None):
        if key in self._keys:
            self._resolve()
        return super().get(key, default)

    def __contains__(self, key):
        if key in self._keys:
            self._resolve()
        return super().__contains__(key)

    def _whole(name):  # noqa: N805 - a factory of methods that first resolve the pending entries
        def method(self, *args, **kwargs):
            self._resolve()
            return getattr(dict, name)(self, *args, **kwargs)
        method.__name__ = name
        return method

    for _m in ("__iter__", "__len__", "__repr__", "__eq__", "keys", "items", "values", "copy",
               "pop", "popitem", "setdefault", "__or__", "__ror__"):
        locals()[_m] = _whole(_m)
    del _m, _whole
    __hash__ = None

    def __reduce__(self):  # pickles as the plain dict of every entry
        self._resolve()
        return (dict, (dict(self),))


#: Result attributes that a solver may pass as :class:`Lazy`.
LAZY_TABLES = ("field", "slices")


@dataclass(frozen=True, eq=False)
class Result:
    """A solved case.

    ``field`` and ``slices`` may be computed on first access (:class:`Lazy`): a caller that
    reads only ``wall`` and ``meta`` (a design study, :func:`psarc.sweep`) does not pay for
    the field and its hoop stress; the values do not depend on the order of access.

    Attributes
    ----------
    case : str
    wall : pandas.DataFrame
        One row per arc, top first: ``arc``, ``r_m`` (arc label), ``x_m`` (height of the wall
        contact above the apex or base), ``z_m`` (its distance from the axis), ``sigma_R_Pa``
        and ``sigma_theta_Pa`` at the wall, ``sigma_w_Pa``, ``tau_w_Pa``, ``sigma_R_axis_Pa``
        (centre line) and ``vertical_force_N`` (whole vessel; per metre of depth in 2D).
    field : pandas.DataFrame
        One row per (arc, cell): ``arc``, ``cell``, ``r_m``, ``eta``, ``theta_rad``, ``z_m``,
        ``x_m``, ``sigma_R_Pa``, ``sigma_theta_Pa`` (and ``sigma_phi_Pa`` in 3D: the hoop stress
        from the horizontal balance, :mod:`psarc.azimuthal`, docs/theory-3d.md section 1).
        A silo above a hopper (:mod:`psarc.vessel`) adds a ``section`` column ("silo",
        "hopper"; slices also "transition") to wall, field and slices, numbers the arcs through
        both sections, measures ``x_m`` from the hopper apex, and its ``scene`` is a
        :class:`psarc.vessel.VesselScene`.
    slices : pandas.DataFrame or None
        Explicit march only: per step, the vertical force on the upper and lower arcs, the
        weight of the slice and the wall support (whole vessel) [N or N/m].
    scene : Scene
        The inputs, grid and derived constants.
    meta : dict
        Method, grid, Courant number, error estimate, notes.
    tables : dict of str -> pandas.DataFrame
        Further case-specific tables (e.g. the insert surface, the rat-hole surface).
    """

    case: str
    wall: pd.DataFrame
    field: pd.DataFrame
    scene: Scene
    meta: dict = field(default_factory=dict)
    slices: pd.DataFrame | None = None
    tables: dict = field(default_factory=dict)

    def __post_init__(self):
        pending = {}
        for name in LAZY_TABLES:
            value = self.__dict__.get(name)
            if isinstance(value, Lazy):
                pending[name] = value
                object.__delattr__(self, name)  # __getattr__ makes it on first access
        object.__setattr__(self, "_pending", pending)

    def __getattr__(self, name):  # called only for attributes not (yet) in __dict__
        pending = self.__dict__.get("_pending")
        if pending and name in pending:
            value = pending[name].make()
            object.__setattr__(self, name, value)
            del pending[name]
            return value
        raise AttributeError(f"{type(self).__name__!r} object has no attribute {name!r}")

    def __getstate__(self):  # pickling makes the pending tables (closures do not pickle)
        for name in list(self.__dict__.get("_pending", ())):
            getattr(self, name)
        return self.__dict__

    def __setstate__(self, state):
        self.__dict__.update(state)

    @property
    def inputs(self) -> dict:
        return dict(self.scene.inputs)


# A field default is also a class attribute, which would hide a pending table from __getattr__;
# the default stays in __init__ and dataclasses.fields(Result).
for _name in LAZY_TABLES:
    if _name in Result.__dict__:
        delattr(Result, _name)
del _name


def wall_table(scene: Scene, sigma_wall_eff, sigma_axis_eff, force_half) -> pd.DataFrame:
    """Wall table from effective radial stresses at the wall and on the axis, per arc.

    Parameters
    ----------
    scene : psarc.scene.Scene
        A centred scene (or one section of a vessel).
    sigma_wall_eff, sigma_axis_eff : array_like
        Effective radial stress at the wall and on the axis, per arc. [Pa]
    force_half : array_like
        Vertical force per arc, half-section (2D, N/m) or per radian (3D, N).

    Returns
    -------
    pandas.DataFrame
        One row per arc (:class:`Result`).
    """
    fam = scene.family
    r = scene.r
    sw = np.asarray(sigma_wall_eff)
    sig_w, tau_w = wall_stresses(sw, scene.k_ratio * sw, scene.beta, scene.T)
    return table({"arc": np.arange(r.size)}, {
        "r_m": r,
        "x_m": fam.wall_height(r),
        "z_m": fam.scale(r),
        "sigma_R_Pa": sw - scene.T,
        "sigma_theta_Pa": scene.k_ratio * sw - scene.T,
        "sigma_w_Pa": sig_w,
        "tau_w_Pa": tau_w,
        "sigma_R_axis_Pa": np.asarray(sigma_axis_eff) - scene.T,
        "vertical_force_N": scene.vessel_factor * np.asarray(force_half),
    })


def _frame(blocks, n_rows: int) -> pd.DataFrame:
    """The table of ``blocks``, pairs ``(names, values)`` of column names and a C-contiguous
    array of shape ``(len(names), n_rows)`` whose rows are the columns: the arrays themselves
    (the table owns them; no copy)."""
    names = [name for names, _ in blocks for name in names]
    if create_dataframe_from_blocks is None:
        return pd.DataFrame({name: row for names, values in blocks
                             for name, row in zip(names, values, strict=True)}, copy=False)
    placed, start = [], 0
    for names_, values in blocks:
        placed.append((values, np.arange(start, start + len(names_))))
        start += len(names_)
    return create_dataframe_from_blocks(placed, index=pd.RangeIndex(n_rows),
                                        columns=pd.Index(names))


def table(ints: dict, floats: dict) -> pd.DataFrame:
    """A table of the integer columns ``ints`` then the float columns ``floats`` (1-D arrays of
    one length, copied into one block of each kind).

    Parameters
    ----------
    ints, floats : dict of str -> array_like
        The columns, in order.

    Returns
    -------
    pandas.DataFrame
    """
    blocks = [(list(ints), np.array(list(ints.values()), dtype=np.int64)),
              (list(floats), np.array(list(floats.values()), dtype=float))]
    return _frame([b for b in blocks if b[0]], blocks[1][1].shape[-1])


class _Block:
    """The float columns of a table of ``n_rows * n`` rows as the rows of one new block, filled
    in place (``cols[name]`` is the column seen as ``(n_rows, n)``): one allocation and no
    copy of the whole table; :meth:`frame` makes the table of its rows (owned by the table
    alone)."""

    def __init__(self, names, n_rows: int, n: int):
        self.names, self.shape = list(names), (n_rows, n)
        self.block = np.empty((len(self.names), n_rows * n))
        self.views = {k: row.reshape(n_rows, n)
                      for k, row in zip(self.names, self.block, strict=True)}

    def __getitem__(self, name):
        return self.views[name]

    def frame(self, ints: dict) -> pd.DataFrame:
        """The table: the integer columns ``ints`` (each broadcast to ``(n_rows, n)``) first,
        then the float columns in the order of ``names``."""
        values = [np.asarray(v) for v in ints.values()]
        block = np.empty((len(values), self.shape[0] * self.shape[1]),
                         dtype=np.result_type(*values))
        for row, value in zip(block, values, strict=True):
            row.reshape(self.shape)[...] = value
        return _frame([(list(ints), block), (self.names, self.block)], block.shape[1])

    def fill_utilisation(self, scene) -> None:
        """Write the ``mc_utilisation`` column from the stress columns
        (:func:`psarc.admissibility.utilisation`, the ratio and shift of
        :func:`utilisation_constants`)."""
        stresses = (self.block[self.names.index(c)]
                    for c in ("sigma_R_Pa", "sigma_theta_Pa", "sigma_phi_Pa"))
        utilisation(*stresses, *utilisation_constants(scene),
                    out=self.block[self.names.index("mc_utilisation")])


def utilisation_constants(scene) -> tuple[float, float]:
    """``(T, J)`` of the utilisation of a scene's field: its shift ``T`` and the ratio
    ``J = max(k, 1/k)`` of its ``k`` (:func:`with_admissibility`).

    Parameters
    ----------
    scene : Scene or VesselScene
        A solved scene.

    Returns
    -------
    tuple of float
        ``T`` [Pa] and ``J`` [-].
    """
    k = float(scene.k_ratio)
    return float(scene.T), max(k, 1.0 / k)


def field_table(scene: Scene, eta, sigma_eff, extra=None) -> pd.DataFrame:
    """Field table on the points ``eta`` (one per column of ``sigma_eff``) of every arc.

    Parameters
    ----------
    scene : psarc.scene.Scene
        A centred scene.
    eta : array_like
        The points across each arc, one per column of ``sigma_eff``. [-]
    sigma_eff : ndarray, shape (n_arcs + 1, len(eta))
        Effective radial stress. [Pa]
    extra : dict of str -> ndarray or callable, optional
        Further columns (e.g. ``sigma_phi_Pa``) added after the others: each an array of the
        shape of ``sigma_eff``, or a function ``fill(out)`` that writes the column into
        ``out`` (an array of that shape), so that it is computed in the table's memory.
        With a hoop stress ``sigma_phi_Pa`` the Mohr-Coulomb utilisation ``mc_utilisation``
        follows (:meth:`_Block.fill_utilisation`, :func:`with_admissibility`).

    Returns
    -------
    pandas.DataFrame
        One row per (arc, point) (:class:`Result`).
    """
    fam = scene.family
    r = scene.r
    n_rows, n = sigma_eff.shape
    eta = np.asarray(eta, dtype=float)
    extra = extra or {}
    hoop = "sigma_phi_Pa" in extra and fam.axisymmetric
    cols = _Block(["r_m", "eta", "theta_rad", "z_m", "x_m", "sigma_R_Pa", "sigma_theta_Pa",
                   *extra, *(["mc_utilisation"] if hoop else [])], n_rows, n)
    cols["r_m"][...] = r[:, None]
    cols["eta"][...] = eta
    cols["theta_rad"][...] = fam.theta(eta)
    fam.points(r, eta, out=(cols["z_m"], cols["x_m"]))
    np.subtract(sigma_eff, scene.T, out=cols["sigma_R_Pa"])
    np.subtract(np.multiply(sigma_eff, scene.k_ratio, out=cols["sigma_theta_Pa"]), scene.T,
                out=cols["sigma_theta_Pa"])
    for name, value in extra.items():
        if callable(value):
            value(cols[name])
        else:
            cols[name][...] = value
    if hoop:
        cols.fill_utilisation(scene)
    return cols.frame({"arc": np.arange(n_rows)[:, None], "cell": np.arange(n)})


def slices_table(scene: Scene, force_half, W, dr, wall_flux, arc0: int = 0) -> pd.DataFrame:
    """Force balance of every slice of an explicit march (whole vessel; N/m in 2D, N in 3D).

    ``force_top_N``/``force_bottom_N``: vertical force carried across the upper and lower arc;
    ``weight_N``: exact weight of the slice; ``wall_support_N``: vertical force taken by the
    wall over the step. ``force_bottom - force_top = weight - wall_support`` to round-off
    (docs/theory.md 5.4).

    Parameters
    ----------
    scene : psarc.scene.Scene
        The marched scene.
    force_half : array_like
        Vertical force per arc (half-section or per radian).
    W : ndarray
        Cell weights of each step.
    dr : ndarray
        Step lengths. [m]
    wall_flux : ndarray
        Boundary flux of each step.
    arc0 : int
        Number of the first arc (a vessel's hopper section continues the silo's).

    Returns
    -------
    pandas.DataFrame
        One row per step; forces of the whole vessel [N or N/m].
    """
    k = scene.vessel_factor
    force_half = np.asarray(force_half)
    return table({"arc_top": arc0 + np.arange(dr.size)}, {
        "dr_m": dr,
        "force_top_N": k * force_half[:-1],
        "force_bottom_N": k * force_half[1:],
        "weight_N": k * W.sum(axis=1),
        "wall_support_N": -k * np.asarray(wall_flux),
    })


def annular_wall_table(scene: Scene, sigma_wall_eff, sigma_inner_eff, force_half) -> pd.DataFrame:
    """The wall table of :func:`psarc.result.wall_table`, with ``r_m`` the wall label (distance
    of the wall contact from the apex) and ``t_m`` the march label; ``sigma_R_axis_Pa`` holds
    the radial stress of the innermost cell (axis, insert or rat-hole side).

    Parameters
    ----------
    scene : psarc.scene.Scene
        An annular scene.
    sigma_wall_eff, sigma_inner_eff : array_like
        Effective radial stress at the wall and at the inner end, per arc. [Pa]
    force_half : array_like
        Vertical force per arc, per radian. [N]

    Returns
    -------
    pandas.DataFrame
        One row per arc.
    """
    fam = scene.family
    sw = np.asarray(sigma_wall_eff)
    sig_w, tau_w = wall_stresses(sw, scene.k_ratio * sw, scene.beta, scene.T)
    return table({"arc": np.arange(scene.r.size)}, {
        "r_m": fam.wall_label(scene.r),
        "t_m": scene.r,
        "x_m": fam.wall_height(scene.r),
        "z_m": fam.scale(scene.r),
        "sigma_R_Pa": sw - scene.T,
        "sigma_theta_Pa": scene.k_ratio * sw - scene.T,
        "sigma_w_Pa": sig_w,
        "tau_w_Pa": tau_w,
        "sigma_R_axis_Pa": np.asarray(sigma_inner_eff) - scene.T,
        "vertical_force_N": scene.vessel_factor * np.asarray(force_half),
    })


def annular_field_table(scene: Scene, sigma_eff) -> pd.DataFrame:
    """Field table (columns of :func:`psarc.result.field_table`) at the cell centres;
    ``sigma_phi_Pa`` from the horizontal balance
    (:func:`psarc.azimuthal.hoop_stress_equilibrium`) and its ``mc_utilisation``.

    Parameters
    ----------
    scene : psarc.scene.Scene
        An annular scene.
    sigma_eff : ndarray, shape (n_arcs + 1, n_cells)
        Effective radial stress at the cell centres. [Pa]

    Returns
    -------
    pandas.DataFrame
        One row per (arc, cell).
    """
    fam, t, eta = scene.family, scene.r, scene.eta_centres
    n_rows, n = sigma_eff.shape
    cols = _Block(["r_m", "t_m", "eta", "theta_rad", "z_m", "x_m", "sigma_R_Pa",
                   "sigma_theta_Pa", "sigma_phi_Pa",
                   *(["mc_utilisation"] if fam.axisymmetric else [])], n_rows, n)
    cols["r_m"][...] = fam.wall_label(t)[:, None]
    cols["t_m"][...] = t[:, None]
    cols["eta"][...] = eta
    geometry = (cols["theta_rad"], cols["z_m"], cols["x_m"])
    geometry[0][...] = fam.theta(eta, t)
    geometry[1][...], geometry[2][...] = fam.points(t, eta)
    np.subtract(sigma_eff, scene.T, out=cols["sigma_R_Pa"])
    np.subtract(np.multiply(sigma_eff, scene.k_ratio, out=cols["sigma_theta_Pa"]), scene.T,
                out=cols["sigma_theta_Pa"])
    if n_rows >= 3 and n >= 3:
        hoop_stress_equilibrium(scene, sigma_eff, geometry, out=cols["sigma_phi_Pa"])
    else:
        cols["sigma_phi_Pa"][...] = np.nan
    if fam.axisymmetric:
        cols.fill_utilisation(scene)
    return cols.frame({"arc": np.arange(n_rows)[:, None], "cell": np.arange(n)})


def with_admissibility(result):
    """``result`` with the ``mc_utilisation`` field column and its ``meta`` summary.

    Results without a hoop stress (2D) are returned unchanged. The ratio is the scene's
    ``J = max(k, 1/k)``; the shift its ``T`` (:func:`utilisation_constants`). Both are
    computed on first use: the column when the field is first read (a table of
    :func:`field_table` or :func:`annular_field_table` with a hoop stress has it already),
    the ``meta`` entries when one of them (or the whole ``meta``) is first read
    (:class:`psarc.result.LazyMeta`), so a caller that reads only the wall table and the
    error estimate does not pay for the field.

    Parameters
    ----------
    result : psarc.result.Result
        A solved case.

    Returns
    -------
    psarc.result.Result
        A new result (the field with the column added; ``meta`` extended).
    """
    scene = result.scene
    family = scene.family if hasattr(scene, "family") else scene.silo.family
    if not family.axisymmetric:
        return result
    T, J = utilisation_constants(scene)
    pending = result.__dict__.get("_pending", {})
    base = pending.get("field")
    once = {}

    def made():  # the base field and its utilisation, computed once
        if not once:
            fld = base.make() if base is not None else result.field
            if "mc_utilisation" in fld:   # filled with the table (field_table)
                once["meta"] = utilisation_summary(
                    *(fld[c].to_numpy() for c in ("mc_utilisation", "z_m", "x_m")))
                once["field"] = fld
            else:
                u, once["meta"] = admissibility(fld, T, J)
                once["field"] = fld.assign(mc_utilisation=u)
        return once

    slices = pending.get("slices") or result.__dict__.get("slices")
    return Result(case=result.case, wall=result.wall, field=Lazy(lambda: made()["field"]),
                  scene=scene, meta=LazyMeta(result.meta, META_KEYS, lambda: made()["meta"]),
                  slices=slices, tables=result.tables)
