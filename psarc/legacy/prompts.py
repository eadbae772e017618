"""The INPUT prompts of the legacy QB64 programs, in the order each program asks them.

Every program in ``legacy_qb64/`` reads its inputs with ``INPUT`` statements, one answer per
line. ``PROMPTS[case]`` is the fixed order: ``((param_name, prompt_text), ...)`` where
``param_name`` is the keyword of :func:`psarc.solve` and the prompt text carries the unit, as
on the "user input" pages of the thesis appendix (O'Neill 2012, appendix four, 11.x.1).

Coded answers (the programs read these into numeric or string variables):

- ``J``: ``0`` means the Mohr-Coulomb value ``(1 + sin phi)/(1 - sin phi)``.
- ``state``: ``1`` or ``PASSIVE``; ``2`` or ``ACTIVE`` (any case).
- ``spacing`` (hoppers): ``1`` or ``GEOMETRIC``; ``2`` or ``UNIFORM``.
- ``n_arcs``: ``0`` means automatic (largest Courant number 0.9, as
  :func:`psarc.scene.arc_grid`; rathole3d: the jump-following grid of
  :func:`psarc.cases.rathole3d.jump_grid`, a given number being the total).
- ``rathole_half_angle_deg`` / ``rathole_top_diameter_m`` (rathole3d): give one, 0 for the other.
- insert3d: a given ``n_arcs`` is shared among the arc pieces (psarc.annular.family_grid).
- An empty numeric answer is 0, as QBasic's ``INPUT`` makes it.

:func:`parse_answers` turns an answers file into :func:`psarc.solve` keyword arguments;
:func:`format_answers` writes one from them.
"""
from __future__ import annotations

import math
import os

_MATERIAL = (
    ("phi_deg", "ANGLE OF INTERNAL FRICTION PHI (DEG)"),
    ("phi_w_deg", "WALL FRICTION ANGLE PHIW (DEG)"),
    ("rho_kg_m3", "BULK DENSITY RHO (KG/M3)"),
    ("cohesion_Pa", "COHESION C (PA)"),
    ("J", "MATERIAL RATIO J (-, 0 = MOHR-COULOMB)"),
    ("g", "GRAVITY G (M/S2)"),
)
_LOAD_STATE_GRID = (
    ("surcharge_Pa", "SURCHARGE OP ON THE FIRST ARC (PA)"),
    ("state", "STATE (1 = PASSIVE, 2 = ACTIVE)"),
    ("n_cells", "CELLS ACROSS EACH ARC N (-)"),
    ("n_arcs", "NUMBER OF MARCH STEPS M (-, 0 = AUTOMATIC)"),
)


def _silo(width_word):
    return _MATERIAL + (
        ("half_width_m", f"SILO {width_word} B (M)"),
        ("height_m", "WALL HEIGHT ABOVE THE BASE H (M)"),
    ) + _LOAD_STATE_GRID


def _hopper(outlet_word):
    return _MATERIAL + (
        ("alpha_deg", "HOPPER HALF-ANGLE FROM THE VERTICAL ALPHA (DEG)"),
        ("height_m", "HEIGHT OF THE WALL TOP ABOVE THE APEX H (M)"),
        ("outlet_half_width_m", f"OUTLET {outlet_word} (M, 0 = NONE)"),
        ("apex_cutoff", "APEX CUT-OFF, FRACTION OF THE TOP WALL LENGTH (-, USED IF NO OUTLET)"),
        ("spacing", "ARC SPACING (1 = GEOMETRIC, 2 = UNIFORM)"),
    ) + _LOAD_STATE_GRID


_RATHOLE = (
    ("phi_deg", "ANGLE OF INTERNAL FRICTION PHI (DEG)"),
    ("phi_w_deg", "WALL FRICTION ANGLE PHIW (DEG)"),
    ("rho_kg_m3", "BULK DENSITY RHO (KG/M3)"),
    ("cohesion_Pa", "COHESION C (PA, ABOVE 0)"),
    ("J", "MATERIAL RATIO J (-, 0 = MOHR-COULOMB)"),
    ("g", "GRAVITY G (M/S2)"),
    ("alpha_deg", "HOPPER HALF-ANGLE FROM THE VERTICAL ALPHA (DEG)"),
    ("height_m", "HEIGHT OF THE WALL TOP ABOVE THE APEX H (M)"),
    ("outlet_half_width_m", "OUTLET RADIUS (M)"),
    ("rathole_half_angle_deg", "RAT-HOLE HALF-ANGLE FROM THE VERTICAL (DEG, 0 = FROM THE TOP DIAMETER)"),
    ("rathole_top_diameter_m", "RAT-HOLE DIAMETER AT THE TOP OF THE WALL (M, USED IF THE HALF-ANGLE IS 0)"),
    ("apex_cutoff", "END CUT-OFF, FRACTION OF THE WALL LENGTH ABOVE THE OUTLET EDGE (-)"),
) + _LOAD_STATE_GRID

_INSERT = _MATERIAL + (
    ("phi_wi_deg", "INSERT WALL FRICTION ANGLE PHIWI (DEG)"),
    ("alpha_deg", "HOPPER HALF-ANGLE FROM THE VERTICAL ALPHA (DEG)"),
    ("height_m", "HEIGHT OF THE WALL TOP ABOVE THE APEX H (M)"),
    ("insert_half_angle_deg", "INSERT HALF-ANGLE FROM THE VERTICAL (DEG)"),
    ("insert_apex_height_m", "HEIGHT OF THE INSERT APEX ABOVE THE HOPPER APEX (M)"),
    ("insert_base_radius_m", "INSERT BASE RADIUS (M)"),
) + _LOAD_STATE_GRID

PROMPTS = {
    "silo2d": _silo("HALF-WIDTH"),
    "wedge2d": _hopper("HALF-WIDTH"),
    "silo3d": _silo("RADIUS"),
    "cone3d": _hopper("RADIUS"),
    "insert3d": _INSERT,
    "rathole3d": _RATHOLE,
}

#: Coded answers of the choice parameters: answer (upper case) -> value.
CODES = {
    "state": {"1": "passive", "2": "active", "PASSIVE": "passive", "ACTIVE": "active"},
    "spacing": {"1": "geometric", "2": "uniform", "GEOMETRIC": "geometric", "UNIFORM": "uniform"},
}
#: Numeric answers where 0 means "automatic / not given" (passed to solve() as None).
ZERO_MEANS_NONE = ("J", "n_arcs", "rathole_half_angle_deg", "rathole_top_diameter_m")
INT_PARAMS = ("n_cells", "n_arcs")


def _prompts(case):
    try:
        return PROMPTS[case]
    except (KeyError, TypeError):
        raise ValueError(f"unknown legacy case {case!r}; valid: {', '.join(PROMPTS)}") from None


def parse_number(text: str) -> float:
    """A numeric answer as QBasic ``INPUT`` reads it: D or E exponent, leading '.', empty = 0."""
    t = text.strip()
    if t == "":
        return 0.0
    try:
        value = float(t.replace("D", "E").replace("d", "e"))
    except ValueError:
        raise ValueError(f"answer must be a number, got {text!r}") from None
    if not math.isfinite(value):
        raise ValueError(f"answer must be finite, got {text!r}")
    return value


def qb64_lines(data) -> list:
    """The entries ``LINE INPUT #`` reads from a file, in order, up to EOF (QB64 4.6, checked).

    A line ends at LF, CR, CRLF or LFCR (the second character of a pair is skipped, a lone one
    ends an empty line); the terminator is dropped; the last line needs no terminator; a file
    ending with a terminator has no empty entry after it, and an empty file has no entry.
    """
    if isinstance(data, (bytes, bytearray)):
        data = data.decode("latin-1")
    out, i, n = [], 0, len(data)
    while i < n:
        j = i
        while j < n and data[j] not in "\r\n":
            j += 1
        out.append(data[i:j])
        if j < n:
            t = data[j]
            j += 1
            if j < n and data[j] in "\r\n" and data[j] != t:
                j += 1
        i = j
    return out


def read_answer_lines(source) -> list[str]:
    """The answers of an answers file, as the programs read them (:func:`qb64_lines`): a path,
    the text itself (a str with a newline, or bytes), or the list of answers."""
    if isinstance(source, (list, tuple)):
        return [str(s) for s in source]
    if isinstance(source, (bytes, bytearray)) or (isinstance(source, str) and is_answers_text(source)):
        return qb64_lines(source)
    with open(source, "rb") as fh:
        return qb64_lines(fh.read())


def is_answers_text(source: str) -> bool:
    """A str is the answers themselves (not a file name) when it has a line end, is empty (an
    empty answers file), or names no file (a one-line file without its line end)."""
    return "\n" in source or "\r" in source or source == "" or not os.path.isfile(source)


def parse_answers(case: str, source) -> dict:
    """Keyword arguments of :func:`psarc.solve` from an answers file of a legacy program.

    Parameters
    ----------
    case : str
        One of ``PROMPTS``.
    source : str, path or list of str
        The answers file (one answer per line, in ``PROMPTS[case]`` order), its text, or the
        lines themselves. Lines after the last prompt are ignored.

    Returns
    -------
    dict
        ``{param_name: value}``; ``J = 0`` and ``n_arcs = 0`` become None, coded states and
        spacings their words.

    Raises
    ------
    ValueError
        Too few answers, a non-numeric number, a non-whole count or an unknown code.
    """
    prompts = _prompts(case)
    lines = read_answer_lines(source)
    if len(lines) < len(prompts):
        # the program's words (BADANSWERS), with the count
        raise ValueError(f"{case}: the answers file ends before answer {len(lines) + 1} "
                         f"({prompts[len(lines)][1]}?): it has {len(lines)} answers, the program "
                         f"asks {len(prompts)}")
    out = {}
    for (name, prompt), line in zip(prompts, lines):
        if name in CODES:
            key = line.strip().upper()
            if key not in CODES[name]:
                raise ValueError(f"{name}: answer to {prompt!r} must be one of "
                                 f"{', '.join(CODES[name])}; got {line!r}")
            out[name] = CODES[name][key]
            continue
        value = parse_number(line)
        if name in INT_PARAMS:
            if not value.is_integer():
                raise ValueError(f"{name} must be a whole number, got {line!r}")
            value = int(value)
        if name in ZERO_MEANS_NONE and value == 0:
            value = None
        out[name] = value
    return out


def format_answers(case: str, **params) -> str:
    """The answers file (LF line ends) for ``params``; missing ones take the case defaults."""
    from ..cases import get_case

    prompts = _prompts(case)
    defaults = {p.name: p.default for p in get_case(case).PARAMS}
    unknown = sorted(set(params) - set(defaults))
    if unknown:
        raise ValueError(f"unknown parameter(s) for case {case!r}: {', '.join(unknown)}")
    lines = []
    for name, _ in prompts:
        value = params.get(name, defaults[name])
        if name in CODES:
            lines.append(str(value).upper())
        elif value is None:
            lines.append("0")
        elif name in INT_PARAMS:
            lines.append(str(int(value)))
        else:
            lines.append(repr(float(value)).upper())
    return "\n".join(lines) + "\n"
