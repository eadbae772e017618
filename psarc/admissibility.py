"""Admissibility of an axisymmetric stress field: the Mohr-Coulomb utilisation of the full
stress state (sigma_R, sigma_theta and the hoop stress sigma_phi) at every field point, and the
summary a result reports (docs/hoop-admissibility.md).
"""
from __future__ import annotations

import math

import numpy as np
import pandas as pd

#: Utilisations above ``1 + MC_TOLERANCE`` count as exceeding the strength: in the model's
#: in-plane pair the ratio is ``J`` exactly, so the utilisation there is 1 to rounding.
MC_TOLERANCE = 1e-9

#: Field points per block of the utilisation: it is element-wise, so it is computed by blocks
#: whose temporaries are a few hundred kB, not field-sized (the same values as in one pass;
#: larger blocks cost fewer calls, smaller ones stay in the cache: this size is the faster).
POINTS_PER_BLOCK = 32768

#: The ``meta`` entries :func:`admissibility` may report.
META_KEYS = ("mc_utilisation_warning", "mc_utilisation_max", "mc_utilisation_max_z_m",
             "mc_utilisation_max_x_m", "mc_utilisation_share_above_1",
             "mc_utilisation_above_1_min_x_m")


def _check_ratio(J: float) -> None:
    if not (J >= 1.0 and math.isfinite(J)):
        raise ValueError(f"J must be finite and at least 1 (sigma_1'/sigma_3' at yield), got {J!r}")


def mc_utilisation(sigma_R_eff, sigma_theta_eff, sigma_phi_eff, J: float):
    r"""Mohr-Coulomb utilisation of the full axisymmetric stress state. [-]

    .. math::
        u = \frac{\bar\sigma_1 - \bar\sigma_3}{(\bar\sigma_1 + \bar\sigma_3)\sin\phi_J},
        \qquad \bar\sigma_i = \max(\sigma_i', 0),\qquad
        \sin\phi_J = \frac{J - 1}{J + 1}

    with ``sigma_1' >= sigma_3'`` the largest and the smallest of the three principal
    effective stresses ``sigma_R'``, ``sigma_theta'`` (in-plane) and ``sigma_phi'`` (hoop,
    out of plane): the radius of the largest Mohr circle over the radius of the circle with
    the same centre that touches the Mohr-Coulomb envelope of the model's ratio ``J``
    (``u = 1`` on yield, ``sigma_1' = J sigma_3'``; ``u < 1`` below). An effective tension
    (``sigma_3' < 0``: the solid carries none beyond its cohesion, the apex of the envelope is
    its tension cut-off) is counted as zero, so ``u`` is finite and continuous and takes its
    largest compressive value ``(J + 1)/(J - 1)`` wherever the state reaches the apex. The
    model's in-plane pair is at yield by construction (``sigma_theta' = k sigma_R'``,
    ``J = max(k, 1/k)``), so ``u = 1`` wherever the hoop stress lies between them and
    ``u > 1`` where it does not (docs/theory-3d.md section 1.8; docs/hoop-admissibility.md).

    Parameters
    ----------
    sigma_R_eff, sigma_theta_eff, sigma_phi_eff : array_like
        Effective (``s' = s + T``) radial, arc and hoop stresses, broadcastable. [Pa]
    J : float
        The model's material ratio ``sigma_1'/sigma_3'`` at yield, ``J >= 1``
        (:func:`psarc.material.material_ratio_mohr_coulomb` unless given). [-]

    Returns
    -------
    ndarray
        The utilisation, ``0 <= u <= (J + 1)/(J - 1)``. [-] A stress-free point has ``u = 0``.
        ``J = 1`` (``phi = 0`` without cohesion: a solid without strength, no finite ratio)
        gives ``1 + sin(phi_m)``, ``sin(phi_m) = (s1 - s3)/(s1 + s3)`` the mobilised friction
        (0 where below ``1e-9``: isotropic is at yield), so that ``u > 1`` for any deviator and
        stays finite. NaN only where a stress is NaN.

    Notes
    -----
    Valid for any state whose principal axes are the arc normal, the arc tangent and the
    hoop direction, which is the case of every PSA field (no shear in the arc frame by the
    model's assumption). Cohesion enters through the effective stresses (``T = c/tan(phi)``).

    Examples
    --------
    >>> float(mc_utilisation(3.0, 1.0, 2.0, 3.0))
    1.0
    >>> round(float(mc_utilisation(3.0, 1.0, 6.0, 3.0)), 6)  # (6 - 1)/(6 + 1) * 2
    1.428571
    >>> float(mc_utilisation(3.0, 1.0, -0.5, 3.0))  # hoop tension: at the apex
    2.0
    """
    _check_ratio(J)
    a, b, c = np.broadcast_arrays(*(np.asarray(v, dtype=float)
                                    for v in (sigma_R_eff, sigma_theta_eff, sigma_phi_eff)))
    shape = a.shape
    # copies: the computation below works in its arguments' memory
    flat = (np.array(v, dtype=float).reshape(-1) for v in (a, b, c))
    return _utilisation(*flat, J).reshape(shape)


def _utilisation(a, b, c, J: float):
    """:func:`mc_utilisation` of flat arrays ``a, b, c``, computed in their memory (they are
    overwritten; the result is ``c``): the same operations, in the same order, without a
    temporary array per step."""
    s1 = np.maximum(a, b)                      # NaN where a stress is NaN (and s3 too)
    np.maximum(s1, c, out=s1)
    np.minimum(a, b, out=a)
    s3 = np.minimum(a, c, out=a)
    at_apex = None
    if s3.size and np.min(s3) > 0.0:   # all compressive, no NaN: s3, s1 are their max(., 0)
        s3c, s1c = s3, s1
    else:
        apex = s1 <= 0.0         # no compression: tension (apex) or stress-free; never NaN
        at_apex = np.where(s3[apex] < 0.0, 1.0, 0.0) if apex.any() else None
        s3c = np.maximum(s3, 0.0, out=b)
        s1c = np.maximum(s1, 0.0, out=s1)
    # sin of the mobilised friction angle, 1 at the apex (all effective tension)
    mobilised = np.subtract(s1c, s3c, out=c)
    with np.errstate(invalid="ignore", divide="ignore"):
        np.divide(mobilised, np.add(s1c, s3c, out=s1c), out=mobilised)
    if at_apex is not None:
        mobilised[apex] = at_apex
    if J == 1.0:   # no strength: isotropic (to rounding) is at yield, any deviator beyond
        mobilised[mobilised <= 1e-9] = 0.0
        mobilised += 1.0
        return mobilised
    np.multiply(mobilised, J + 1.0, out=mobilised)
    return np.divide(mobilised, J - 1.0, out=mobilised)


def utilisation(sigma_R, sigma_theta, sigma_phi, T: float, J: float, out=None):
    """:func:`mc_utilisation` of real stresses (each shifted by ``T``), by blocks of
    :data:`POINTS_PER_BLOCK` points (no field-sized temporary; the same values as in one
    pass). [-]

    Parameters
    ----------
    sigma_R, sigma_theta, sigma_phi : ndarray
        Real radial, arc and hoop stresses, flat arrays of one size (a field table's
        columns). [Pa]
    T : float
        Tensile parameter, the shift to effective stresses. [Pa]
    J : float
        The model's material ratio. [-]
    out : ndarray, optional
        Flat array of that size to write the utilisation into. [-]

    Returns
    -------
    ndarray
        The utilisation (``out`` if given). [-]
    """
    _check_ratio(J)
    u = np.empty(sigma_R.size) if out is None else out
    for i in range(0, u.size, POINTS_PER_BLOCK):
        block = slice(i, i + POINTS_PER_BLOCK)
        _utilisation(sigma_R[block] + T, sigma_theta[block] + T,
                     np.add(sigma_phi[block], T, out=u[block]), J)   # the result is u[block]
    return u


def utilisation_summary(u, z, x) -> dict:
    """The summary of a utilisation column that ``meta`` reports (:func:`admissibility`).

    Parameters
    ----------
    u : ndarray
        :func:`mc_utilisation` per field point. [-]
    z, x : ndarray
        The points' distance from the axis and height. [m]

    Returns
    -------
    dict
        The entries :data:`META_KEYS` (:func:`admissibility`).
    """
    meta: dict = {"mc_utilisation_warning": ""}
    if u.size == 0:
        return meta
    i = int(np.argmax(u))             # the first NaN, if there is one; else the first largest
    n_nan = int(np.count_nonzero(np.isnan(u))) if np.isnan(u[i]) else 0
    if n_nan == u.size:
        return meta
    if n_nan:
        i = int(np.nanargmax(u))
    above = u > 1.0 + MC_TOLERANCE    # never where u is NaN
    n_above = int(np.count_nonzero(above))
    share = float(n_above / (u.size - n_nan))
    meta.update({"mc_utilisation_max": float(u[i]), "mc_utilisation_max_z_m": float(z[i]),
                 "mc_utilisation_max_x_m": float(x[i]),
                 "mc_utilisation_share_above_1": share})
    if n_above:
        low = float(np.min(x, where=above, initial=np.inf))
        meta["mc_utilisation_above_1_min_x_m"] = low
        meta["mc_utilisation_warning"] = (
            f"the hoop stress exceeds the Mohr-Coulomb strength (utilisation > 1) on "
            f"{100.0 * share:.3g}% of the field, down to x = {low:.4g} m; largest "
            f"{u[i]:.4g} at z = {z[i]:.4g} m, x = {x[i]:.4g} m (docs/hoop-admissibility.md)")
    return meta


def admissibility(field: pd.DataFrame, T: float, J: float) -> tuple[np.ndarray, dict]:
    """The utilisation column of a 3D field table and the summary ``meta`` reports.

    Parameters
    ----------
    field : pandas.DataFrame
        ``Result.field`` with ``sigma_R_Pa``, ``sigma_theta_Pa``, ``sigma_phi_Pa`` (real
        stresses) and ``z_m``, ``x_m``. [Pa], [m]
    T : float
        Tensile parameter, the shift to effective stresses. [Pa]
    J : float
        The model's material ratio. [-]

    Returns
    -------
    u : ndarray
        :func:`mc_utilisation` per row. [-]
    meta : dict
        ``mc_utilisation_max`` and its place (``mc_utilisation_max_z_m``,
        ``mc_utilisation_max_x_m``), ``mc_utilisation_share_above_1`` (share of the field points
        with ``u > 1 + MC_TOLERANCE``), their lowest height ``mc_utilisation_above_1_min_x_m``,
        and ``mc_utilisation_warning``: a one-line sentence, or an empty string where the
        whole field is within the strength.
    """
    u = utilisation(*(field[c].to_numpy() for c in ("sigma_R_Pa", "sigma_theta_Pa",
                                                     "sigma_phi_Pa")), T, J)
    return u, utilisation_summary(u, field["z_m"].to_numpy(), field["x_m"].to_numpy())
