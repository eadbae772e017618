"""File output of psarc: atomic writes, overwrite protection, CSV tables with provenance.

Conventions (``/work/shared/style/by-example.md``, "CLI and files", after astropy
``fitsdiff``):

- every file is written to a temporary file in the target directory and moved into place
  with :func:`os.replace`, so a reader never sees a half-written file;
- an existing file is never replaced unless ``force=True``; :func:`check_new_files` checks a
  whole set of outputs *before* the first one is written, so a refusal writes nothing;
- a CSV table starts with ``#`` provenance lines (program, version, case, method, every
  input with its unit, solver facts) and has units in its column headers (``x [m]``,
  ``sigma_w [Pa]``); no timestamps, so that regression files compare equal;
- floats are written with ``repr`` precision (17 significant digits), so that a table read
  back equals the library's numbers exactly.

I/O errors are raised, never caught and printed.
"""
from __future__ import annotations

import errno
import io
import math
import os
import re
import shutil
import signal
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import pandas as pd

from .._version import __version__

#: Column-name suffixes of the library's tables and the units they stand for.
_SUFFIX_UNITS = (
    ("_Pa_m", "Pa/m"),
    ("_kg_m3", "kg/m3"),
    ("_m_s2", "m/s2"),
    ("_Pa", "Pa"),
    ("_kPa", "kPa"),
    ("_N", "N"),
    ("_rad", "rad"),
    ("_deg", "deg"),
    ("_m", "m"),
)
#: Index columns: no unit.
_INDEX_COLUMNS = {"arc", "cell", "arc_top"}

_HEADER = re.compile(r"^\s*(?P<name>.*?)\s*\[(?P<unit>[^\]]*)\]\s*$")


def unit_column(name: str, force_unit: str = "N") -> str:
    """Column header with its unit in brackets: ``sigma_w_Pa`` -> ``sigma_w [Pa]``.

    ``force_unit`` is the unit of ``*_N`` columns: ``"N"`` for a whole 3D vessel, ``"N/m"``
    for a plane-strain (2D) vessel, whose forces are per metre of depth. Index columns
    (``arc``, ``cell``) keep their name; other names without a known suffix get ``[-]``.

    Examples
    --------
    >>> unit_column("sigma_w_Pa"), unit_column("vertical_force_N", "N/m"), unit_column("eta")
    ('sigma_w [Pa]', 'vertical_force [N/m]', 'eta [-]')
    """
    if name in _INDEX_COLUMNS:
        return name
    for suffix, unit in _SUFFIX_UNITS:
        if name.endswith(suffix) and len(name) > len(suffix):
            return f"{name[: -len(suffix)]} [{force_unit if unit == 'N' else unit}]"
    return f"{name} [-]"


def split_header(header: str) -> tuple[str, str | None]:
    """``"sigma_w [kPa]"`` -> ``("sigma_w", "kPa")``; without brackets: ``(header, None)``."""
    m = _HEADER.match(header)
    if m is None:
        return header.strip(), None
    return m.group("name"), m.group("unit").strip()


_UNIT_SUFFIX = {"N/m": "N", "kg/m3": "kg_m3", "m/s2": "m_s2", "Pa/m": "Pa_m"}


def library_column(header: str) -> str:
    """Inverse of :func:`unit_column`.

    Examples
    --------
    >>> [library_column(h) for h in ("sigma_w [Pa]", "vertical_force [N/m]", "eta [-]")]
    ['sigma_w_Pa', 'vertical_force_N', 'eta']
    """
    name, unit = split_header(header)
    if unit in (None, "-", ""):
        return name
    return f"{name}_{_UNIT_SUFFIX.get(unit, unit)}"


def format_value(value) -> str:
    """A parameter value for a provenance line (``repr`` precision for floats; None: ``auto``)."""
    if value is None:
        return "auto"
    if isinstance(value, float):
        return repr(value) if not value.is_integer() or not math.isfinite(value) else f"{value:g}"
    return str(value)


def provenance_lines(*, program: str, case: str | None = None, title: str | None = None,
                     method: str | None = None, inputs: dict | None = None,
                     units: dict | None = None, extra: dict | None = None) -> list[str]:
    """Provenance header lines (without the ``#``): program and version, case, method, inputs.

    Parameters
    ----------
    program : str
        E.g. ``"psarc run"``; the package version is appended.
    case, title, method : str, optional
        The case, its title and the solver.
    inputs : dict, optional
        Parameter name -> value.
    units : dict, optional
        Parameter name -> its unit (shown in brackets after the value).
    extra : dict, optional
        Further ``key: value`` lines (solver facts such as ``n_arcs``, the table's name).
    """

    lines = [f"program: psarc {__version__} ({program})"]
    if case is not None:
        lines.append(f"case: {case}" + (f" ({title})" if title else ""))
    if method is not None:
        lines.append(f"method: {method}")
    for name, value in (inputs or {}).items():
        unit = (units or {}).get(name)
        lines.append(f"input: {name} = {format_value(value)}" + (f" [{unit}]" if unit else ""))
    for key, value in (extra or {}).items():
        lines.append(f"{key}: {format_value(value)}")
    return lines


def csv_text(df: pd.DataFrame, header_lines=(), force_unit: str = "N") -> str:
    """CSV text: ``# `` provenance lines, then the table with unit-bearing headers (text
    columns, such as a section name, keep their name)."""
    out = io.StringIO()
    for line in header_lines:
        out.write(f"# {line}\n")
    text_columns = {c for c in df.columns if not pd.api.types.is_numeric_dtype(df[c])}
    table = df.rename(columns=lambda c: str(c) if c in text_columns else unit_column(str(c),
                                                                                     force_unit))
    table.to_csv(out, index=False, lineterminator="\n")  # floats: shortest repr, exact
    return out.getvalue()


def read_csv(path) -> tuple[list[str], pd.DataFrame]:
    """Read a CSV written by :func:`csv_text`: its provenance lines and its table.

    The table keeps the unit-bearing headers (``x [m]``); :func:`library_column` maps them
    back to the library's names.
    """
    path = Path(path)
    text = path.read_text(encoding="utf-8")
    header = [line[1:].strip() for line in text.splitlines() if line.startswith("#")]
    table = pd.read_csv(io.StringIO(text), comment="#", skipinitialspace=True)
    return header, table


def check_new_files(paths, force: bool = False) -> None:
    """Refuse, before anything is written, to replace an existing file unless ``force``.

    Raises
    ------
    FileExistsError
        Naming the first existing file.
    IsADirectoryError
        If a target is a directory.
    """
    for p in paths:
        p = Path(p)
        if p.is_dir():
            raise IsADirectoryError(f"output {p} is a directory")
        if p.exists() and not force:
            raise FileExistsError(f"output file {p} exists; pass force=True (on the command line: "
                                  "--force) to overwrite it")


def atomic_write_bytes(path, data: bytes, force: bool = False) -> Path:
    """Write ``data`` to ``path`` atomically (temporary file + :func:`os.replace`).

    The parent directory is created if needed. Without ``force`` an existing file raises
    :class:`FileExistsError` and is left untouched.
    """
    path = Path(path)
    check_new_files([path], force)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, "wb") as fh:
            fh.write(data)
            fh.flush()
            os.fsync(fh.fileno())
        os.chmod(tmp, 0o644)
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise
    return path


def _naming(exc: OSError, path: Path) -> OSError:
    """The same kind of error, its message naming the file and saying nothing was written."""
    why = exc.strerror or str(exc)
    return type(exc)(exc.errno, f"could not write {path} ({why}); no file of the set was "
                     "written") if exc.errno is not None else OSError(
        f"could not write {path} ({why}); no file of the set was written")


def write_set(files, force: bool = False) -> list[Path]:
    """Write a set of outputs whole or not at all.

    ``files`` is ``[(path, make), ...]``: ``make()`` returns ``str`` or ``bytes``, or ``make``
    is ``("writer", fn)`` with ``fn(path, force)`` writing the file itself. Every target is
    checked first (:func:`check_new_files`); the files are made and written into a hidden
    temporary folder (beside a new target folder, inside an existing one), then moved into
    place: a new folder by one :func:`os.rename`, into an existing one file by file with
    :func:`os.replace` (undone if interrupted). Any failure or interruption (a full disk, a
    failing writer, Ctrl-C, SIGTERM) removes the temporary folder and leaves no file of the
    set; the error names the file.

    Parameters
    ----------
    files : list of (path, make)
        The outputs; all in one folder.
    force : bool
        Replace existing files.

    Returns
    -------
    list of Path
        The files written, in order.
    """
    paths = [Path(p) for p, _ in files]
    if not paths:
        return []
    folders = {p.parent for p in paths}
    if len(folders) != 1:
        raise ValueError(f"an output set must be in one folder; got {len(folders)}")
    folder = folders.pop()
    if len(set(paths)) != len(paths):
        raise ValueError("an output set names one file twice")
    check_new_files(paths, force)
    if folder.exists() and not folder.is_dir():
        raise NotADirectoryError(f"output folder {folder} is a file")
    # beside a new folder (then one rename); inside an existing one (same file system, and
    # writable wherever the outputs are)
    parent = folder if folder.is_dir() else folder.absolute().parent
    parent.mkdir(parents=True, exist_ok=True)
    staging = Path(tempfile.mkdtemp(prefix=f".{folder.absolute().name or 'out'}.",
                                    suffix=".partial", dir=parent))
    moved: list[Path] = []
    try:
        for path, (_, make) in zip(paths, files, strict=True):
            tmp = staging / path.name
            try:
                if isinstance(make, tuple):  # ("writer", fn(path, force))
                    make[1](tmp, True)
                else:
                    data = make()
                    with open(tmp, "wb") as fh:
                        fh.write(data.encode("utf-8") if isinstance(data, str) else data)
                        fh.flush()
                        os.fsync(fh.fileno())
                os.chmod(tmp, 0o644)
            except OSError as exc:
                raise _naming(exc, path) from exc
        if not folder.exists():
            try:
                os.rename(staging, folder)
            except OSError:
                folder.mkdir(parents=True, exist_ok=True)  # appeared meanwhile: file by file
            else:
                os.chmod(folder, 0o755)
                return paths
        check_new_files(paths, force)  # nothing appeared meanwhile
        for path in paths:
            existed = path.exists()
            os.replace(staging / path.name, path)
            if not existed:
                moved.append(path)
        return paths
    except BaseException:
        for path in moved:  # an interrupted move: the set is undone (new files only)
            path.unlink(missing_ok=True)
        raise
    finally:
        if staging.exists():
            shutil.rmtree(staging, ignore_errors=True)


def atomic_write_text(path, text: str, force: bool = False) -> Path:
    """:func:`atomic_write_bytes` of UTF-8 text with ``\\n`` line ends."""
    return atomic_write_bytes(path, text.encode("utf-8"), force)


def write_csv(path, df: pd.DataFrame, header_lines=(), force: bool = False,
              force_unit: str = "N") -> Path:
    """Write a table as CSV with provenance lines, atomically and without overwriting."""
    return atomic_write_text(path, csv_text(df, header_lines, force_unit), force)


# ---- measured wall stresses ------------------------------------------------------------------
_LENGTH = {"m": 1.0, "cm": 1e-2, "mm": 1e-3}
_STRESS = {"Pa": 1.0, "kPa": 1e3, "MPa": 1e6, "N/m2": 1.0, "kN/m2": 1e3}
_HEIGHT_NAMES = ("x", "height", "h")
_NORMAL_NAMES = ("sigma_w", "normal", "sigma_n", "p_h", "normal_stress")
_SHEAR_NAMES = ("tau_w", "shear", "tau", "p_w", "shear_stress")


def read_measurements(path) -> pd.DataFrame:
    """Measured wall stresses from a CSV with units in its headers, in SI.

    Parameters
    ----------
    path : path-like
        CSV file (``#`` lines are comments) with a height column (``x [m]``, ``height [mm]``,
        ...), a wall normal stress column (``sigma_w [kPa]``, ``normal [Pa]``, ...) and
        optionally a wall shear stress column (``tau_w [kPa]``).

    Returns
    -------
    pandas.DataFrame
        ``x_m`` [m], ``sigma_w_Pa`` [Pa] and, if given, ``tau_w_Pa`` [Pa].

    Raises
    ------
    ValueError
        A column without a unit, with an unknown unit or with a non-number; no height or no
        normal-stress column.
    """
    _, raw = read_csv(path)
    cols = {}
    for header in raw.columns:
        name, unit = split_header(str(header))
        if unit is None:
            for suffix, u in (("_kPa", "kPa"), ("_MPa", "MPa"), ("_Pa", "Pa"), ("_mm", "mm"),
                              ("_m", "m")):
                if name.endswith(suffix):
                    name, unit = name[: -len(suffix)], u
                    break
        cols[name.lower()] = (header, unit)

    def pick(names, units, what, required=True):
        for n in names:
            if n in cols:
                header, unit = cols[n]
                if unit is None:
                    raise ValueError(f"{path}: column {header!r} has no unit; write it as "
                                     f"'{header} [{next(iter(units))}]'")
                if unit not in units:
                    raise ValueError(f"{path}: column {header!r}: unit {unit!r} not one of "
                                     f"{', '.join(units)}")
                values = pd.to_numeric(raw[header], errors="coerce").to_numpy(dtype=float)
                if not np.all(np.isfinite(values)):
                    bad = int(np.flatnonzero(~np.isfinite(values))[0])
                    raise ValueError(f"{path}: column {header!r}, row {bad + 1}: not a number "
                                     f"({raw[header].iloc[bad]!r})")
                return values * units[unit]
        if required:
            raise ValueError(f"{path}: no {what} column (one of {', '.join(names)}, with a unit "
                             f"in brackets); columns: {', '.join(map(str, raw.columns))}")
        return None

    out = pd.DataFrame({"x_m": pick(_HEIGHT_NAMES, _LENGTH, "height"),
                        "sigma_w_Pa": pick(_NORMAL_NAMES, _STRESS, "wall normal stress")})
    tau = pick(_SHEAR_NAMES, _STRESS, "wall shear stress", required=False)
    if tau is not None:
        out["tau_w_Pa"] = tau
    return out


def emit(text: str) -> None:
    """Write ``text`` to standard output, all of it, or raise OSError naming standard output.

    A file descriptor is written with ``os.write`` in a loop, so a short write (a full disk)
    is an error, not a truncated result with exit status 0.
    """
    stream = sys.stdout
    try:
        fd = stream.fileno()
    except (AttributeError, OSError, ValueError):   # io.StringIO and the like
        stream.write(text)
        stream.flush()
        return
    try:
        stream.flush()
        data = memoryview(text.encode(getattr(stream, "encoding", None) or "utf-8"))
        while data:
            n = os.write(fd, data)
            if n <= 0:
                raise OSError(errno.ENOSPC, "short write")
            data = data[n:]
    except BrokenPipeError:
        raise
    except OSError as exc:
        raise OSError(exc.errno, exc.strerror or str(exc), "standard output") from None


def say(*lines: str) -> None:
    """:func:`emit` the lines, each ending with a newline (``print`` to stdout, checked)."""
    emit("".join(f"{line}\n" for line in lines))


# ---- streamed tables: progress, signals held around a write, a CSV file growing in chunks ------
class ProgressBar:
    """``[#####.....] 1200/10000 designs  850/s  10 s left`` on ``stream`` (default stderr),
    redrawn at most every 0.2 s; drawn only on a terminal unless ``enabled=True``.

    Parameters
    ----------
    total : int
        Designs of the study (at least 1 is assumed).
    stream : file-like, optional
        Where to draw; default ``sys.stderr``.
    enabled : bool, optional
        Draw or not; default: if ``stream`` is a terminal.
    width : int
        Characters of the bar.
    """

    def __init__(self, total: int, stream=None, enabled: bool | None = None, width: int = 30):
        self.total = max(int(total), 1)
        self.stream = sys.stderr if stream is None else stream
        self.enabled = (getattr(self.stream, "isatty", lambda: False)() if enabled is None
                        else bool(enabled))
        self.width = width
        self.start = time.perf_counter()
        self._last = -math.inf

    def update(self, done: int, force: bool = False) -> None:
        """Redraw with ``done`` designs finished, the rate [1/s] and the time left [s].

        Parameters
        ----------
        done : int
            Designs finished so far.
        force : bool
            Redraw even within 0.2 s of the last redraw.
        """
        now = time.perf_counter()
        if not self.enabled or (not force and now - self._last < 0.2):
            return
        self._last = now
        elapsed = now - self.start
        rate = done / elapsed if elapsed > 0 else 0.0
        left = (self.total - done) / rate if rate > 0 else math.inf
        n = int(self.width * min(done, self.total) / self.total)
        eta = f"{left:.0f} s left" if math.isfinite(left) else "-- s left"
        self.stream.write(f"\r[{'#' * n}{'.' * (self.width - n)}] {done}/{self.total} designs "
                          f"{rate:.0f}/s {eta}\x1b[K")
        self.stream.flush()

    def close(self, done: int) -> None:
        """Draw the final state and end the line (nothing if disabled).

        Parameters
        ----------
        done : int
            Designs finished.
        """
        if self.enabled:
            self.update(done, force=True)
            self.stream.write("\n")
            self.stream.flush()


def _header_names(columns, text_columns, force_unit):
    return [c if c in text_columns else unit_column(c, force_unit) for c in columns]


class signals_held:
    """Hold SIGINT and SIGTERM (delivered on exit) around a write, where the platform allows."""

    _held = {signal.SIGINT, signal.SIGTERM}

    def __enter__(self):
        self.ok = hasattr(signal, "pthread_sigmask")
        if self.ok:
            self.old = signal.pthread_sigmask(signal.SIG_BLOCK, self._held)

    def __exit__(self, *exc):
        if self.ok:
            signal.pthread_sigmask(signal.SIG_SETMASK, self.old)


class CsvStream:
    """A CSV table written in chunks: rows appended to a temporary file beside ``path``,
    :meth:`finish` writes the status line and moves it into place (memory stays flat).

    Parameters
    ----------
    path : str or path
        The table's file; an existing one is refused unless ``force``.
    header_lines : sequence of str
        Provenance lines, written with ``# `` (:func:`provenance_lines`).
    columns : sequence of str
        Library column names, in the order of the values of a row.
    text_columns : set of str
        Columns without a unit (choices, reasons).
    force_unit : str
        Unit of ``*_N`` columns (:func:`unit_column`).
    force : bool
        Overwrite an existing ``path``.
    """

    def __init__(self, path, header_lines, columns, text_columns, force_unit, force):
        self.path = Path(path)
        check_new_files([self.path], force)
        self.path.parent.mkdir(parents=True, exist_ok=True)
        fd, self.tmp = tempfile.mkstemp(prefix=f".{self.path.name}.", suffix=".partial",
                                        dir=self.path.parent)
        self.fh = os.fdopen(fd, "w", encoding="utf-8", newline="")
        self.columns = list(columns)
        for line in header_lines:
            self.fh.write(f"# {line}\n")
        pd.DataFrame(columns=_header_names(columns, text_columns, force_unit)).to_csv(
            self.fh, index=False, lineterminator="\n")

    def write(self, rows) -> None:
        """Append ``rows`` (tuples in the order of the columns), whole or not at all."""
        text = pd.DataFrame.from_records(rows, columns=self.columns).to_csv(
            index=False, header=False, lineterminator="\n")
        with signals_held():   # whole rows only: a signal waits until the chunk is written
            self.fh.write(text)
            self.fh.flush()

    def finish(self, status: str) -> Path:
        """End with ``# status: <status>``, sync, and move the file into place; its path."""
        self.fh.write(f"# status: {status}\n")
        self.fh.flush()
        os.fsync(self.fh.fileno())
        self.fh.close()
        os.chmod(self.tmp, 0o644)
        os.replace(self.tmp, self.path)
        return self.path
