"""The ``psarc`` command line: a thin layer over the library (no physics here).

Subcommands: ``cases``, ``run``, ``example``, ``compare``, ``compare-data``, ``sweep``,
``diff-legacy`` (``psarc COMMAND --help`` for each). Conventions follow astropy
``fitsdiff``: exit status 0 on success, 1 when differences are found or a check fails, 2 for
a usage or input error (one line on stderr naming the problem, no traceback, nothing
written); results go to files (``--out DIR``, ``-o FILE``) or stdout, diagnostics and
prompts to stderr. Files are written atomically and an existing file is never replaced
without ``--force``.

Inputs of a run, lowest precedence first: the library defaults; ``--material NAME`` (EN
1991-4 Table E.1); ``--input FILE.toml`` or ``--answers FILE`` (a QBasic answers file) or,
for ``run`` with neither, the QBasic program's prompts answered on stdin; then the
parameter options (``--phi-deg 35``).
"""
from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path

import numpy as np
import pandas as pd

from ._version import __version__
from .cases import CASES
from .classical.materials import WALL_TYPES, material_names, psa_inputs
from .compare import compare_with_measurements
from .inputs import (
    InputError,
    case_module,
    convert,
    out_path,
    param_spec,
    prompt_inputs,
    read_answers,
    read_toml,
    significance,
    tolerance,
    whole,
)
from .output import files as pio
from .output.files import emit, read_measurements, say
from .output.results import (
    compare_csv,
    force_unit,
    provenance,
    result_files,
    write_files,
)
from .solve import METHODS, solve

PROG = "psarc"


#: The built-in example of ``psarc example`` (README): a 2D silo and a wedge hopper, passive.
EXAMPLE = (("silo2d", {"phi_deg": 30.0, "phi_w_deg": 20.0, "rho_kg_m3": 1000.0, "state": "passive",
           "half_width_m": 1.0, "height_m": 10.0}),
           ("wedge2d", {"phi_deg": 30.0, "phi_w_deg": 20.0, "rho_kg_m3": 1000.0, "state": "passive",
           "alpha_deg": 20.0, "height_m": 3.0, "outlet_half_width_m": 0.1}))


class UsageError(Exception):
    """A command-line usage error found by argparse (exit status 2)."""


class _Parser(argparse.ArgumentParser):
    def __init__(self, *args, **kwargs):
        kwargs.setdefault("allow_abbrev", False)   # no "ambiguous option" from a prefix
        super().__init__(*args, **kwargs)

    def error(self, message):  # one line, no usage block: "psarc run: error: ..."
        raise UsageError(f"{self.prog}: error: {message} (see {self.prog} --help)")


# --------------------------------------------------------------------------------------
# parameters of the case studies
# --------------------------------------------------------------------------------------
def _param_table() -> dict:
    """Parameter name -> list of (case, Param), over every registered case."""
    table: dict = {}
    for case, mod in CASES.items():
        for p in mod.PARAMS:
            table.setdefault(p.name, []).append((case, p))
    return table


def _param_help(entries) -> str:
    """Help of a parameter option: description [unit]; default and range if all cases agree
    (``psarc cases`` lists them per case)."""
    p = entries[0][1]
    units = list(dict.fromkeys(q.unit for _, q in entries))
    text = f"{p.description} [{' or '.join(units)}]"
    cases = [c for c, _ in entries]
    if len(cases) != len(CASES):
        text += f"; cases: {', '.join(cases)}"
    defaults = {("auto" if q.optional else "required") if q.default is None
                else pio.format_value(q.default) for _, q in entries}
    ranges = {q.range_text() for _, q in entries}
    if len(defaults) == 1 and len(ranges) == 1:
        text += f"; default {defaults.pop()}; range {ranges.pop()}"
    else:
        text += "; default and range per case: psarc cases"
    return text.replace("%", "%%")


class _DeprecatedOutput(argparse.Action):
    """``sweep -o/--output FILE``: the old name of ``--out FILE``, with a note on stderr."""

    def __call__(self, parser, namespace, values, option_string=None):
        if option_string in ("-o", "--output"):
            print(f"{parser.prog}: note: {option_string} is deprecated, use --out "
                  "(the same option, the name every command uses)", file=sys.stderr)
        setattr(namespace, self.dest, values)


def _option(name: str) -> str:
    return "--" + name.replace("_", "-")


def _add_param_options(parser) -> None:
    group = parser.add_argument_group(
        "case parameters (SI units in brackets; given options override files and prompts)")
    for name, entries in _param_table().items():
        p = entries[0][1]
        kw = {"dest": f"param_{name}", "default": None, "help": _param_help(entries),
              "metavar": "N" if p.kind == "int" else "VALUE"}
        if p.kind == "choice":
            kw["choices"] = sorted({c for _, q in entries for c in q.choices})
            kw.pop("metavar")
        group.add_argument(_option(name), **kw)


def _units_epilog() -> str:
    lines = ["parameters of the case studies (name [unit]: description):"]
    for name, entries in _param_table().items():
        p = entries[0][1]
        lines.append(f"  {name} [{p.unit}]: {p.description}")
    return "\n".join(lines).replace("%", "%%")


def _explicit_params(args, case: str) -> dict:
    out = {}
    spec = param_spec(case)
    for name in _param_table():
        raw = getattr(args, f"param_{name}", None)
        if raw is None:
            continue
        if name not in spec:
            raise InputError(f"{_option(name)}: case {case!r} has no parameter {name}; "
                             f"its parameters: {', '.join(spec)}")
        out[name] = convert(spec[name], raw, _option(name))
    return out


def gather_inputs(args, case: str, prompt: bool = False) -> tuple[dict, dict]:
    """All inputs of a command for ``case``; returns ``(params, provenance_extra)``."""
    case_module(case)
    params: dict = {}
    extra: dict = {}
    explicit = _explicit_params(args, case)
    if getattr(args, "input", None) and getattr(args, "answers", None):
        raise InputError("give --input or --answers, not both")
    file_params: dict = {}
    options: dict = {}
    if getattr(args, "input", None):
        file_params, options = read_toml(args.input, case)
        extra["input file"] = Path(args.input).name
    elif getattr(args, "answers", None):
        file_params = read_answers(args.answers, case)
        extra["answers file"] = Path(args.answers).name
    material = getattr(args, "material", None) or options.get("material")
    if material:
        g = explicit.get("g", file_params.get("g", 9.81))
        wall = getattr(args, "wall_type", None) or options.get("wall_type", "D2")
        names = [repr(n) for n in material_names()]
        if material not in material_names():
            raise InputError(f"--material: unknown material {material!r}; EN 1991-4 Table E.1 "
                             f"has {', '.join(names[:-1])} and {names[-1]}")
        values, note = psa_inputs(material, wall, g)
        params.update(values)
        extra["material"] = note
    if "method" in options and getattr(args, "method", None) is None:
        args.method = options["method"]
    params.update(file_params)
    if prompt and not getattr(args, "input", None) and not getattr(args, "answers", None):
        params.update(prompt_inputs(case, skip={**params, **explicit}))
    params.update(explicit)
    return params, extra


# --------------------------------------------------------------------------------------
# outputs
# --------------------------------------------------------------------------------------
def _solve(case, method, params):
    return solve(case, method=method or "explicit", **params)


def _report_written(paths) -> None:
    for p in paths:
        say(f"wrote {p}")


# --------------------------------------------------------------------------------------
# subcommands
# --------------------------------------------------------------------------------------
def cmd_cases(args) -> int:
    names = [args.case] if args.case else list(CASES)
    for name in names:
        mod = case_module(name)
        lines = [f"{name}: {getattr(mod, 'TITLE', '')}"]
        rows = [("parameter", "unit", "default", "range", "description")]
        for p in mod.PARAMS:
            default = ("automatic" if p.optional else "required") if p.default is None \
                else pio.format_value(p.default)
            rows.append((p.name, p.unit, default, p.range_text(), p.description))
        widths = [max(len(r[i]) for r in rows) for i in range(4)]
        for r in rows:
            lines.append("  " + "  ".join(r[i].ljust(widths[i]) for i in range(4)) + "  " + r[4])
        say(*lines, "")
    return 0


def cmd_run(args) -> int:
    case = args.case
    case_module(case)
    if args.xlsx and not args.out:
        raise InputError("--xlsx needs --out DIR")
    params, extra = gather_inputs(args, case, prompt=not args.defaults)
    if args.sheet_grid:  # the grid of the case's spreadsheet model (psarc.spreadsheets)
        from .spreadsheets.limits import sheet_grid_result

        if (args.method or "explicit") != "explicit":
            raise InputError("--sheet-grid needs --method explicit (the sheets' scheme)")
        result = sheet_grid_result(case, **params)
    else:
        result = _solve(case, args.method, params)
    if result.meta.get("mc_utilisation_warning"):  # psarc.admissibility.admissibility
        print(f"{PROG} run: warning: {result.meta['mc_utilisation_warning']}", file=sys.stderr)
    if not args.out:
        emit(pio.csv_text(result.wall, provenance(result, "run", extra, "wall"),
                                      force_unit(result)))
        return 0
    files = result_files(result, Path(args.out), "run", extra, plots=not args.no_plots,
                          xlsx=args.xlsx)
    _report_written(write_files(files, args.force))
    return 0


def cmd_example(args) -> int:
    out = Path(args.out)
    files = []
    for case, params in EXAMPLE:
        p = dict(params, n_cells=args.n_cells)
        result = _solve(case, args.method, p)
        files += result_files(result, out, "example", {}, slices=False, compare_table=True,
                               plots=True)
    _report_written(write_files(files, args.force))
    return 0


def cmd_compare(args) -> int:
    from .compare import comparison_figure, comparison_table

    params, extra = gather_inputs(args, args.case)
    result = _solve(args.case, args.method, params)
    table, notes = comparison_table(result)
    for n in notes:
        print(f"{PROG} compare: note: {n}", file=sys.stderr)
    if args.out:
        from .output.plotting import png_bytes

        out = Path(args.out)
        files = [(out / f"{args.case}_compare.csv", lambda: compare_csv(result, "compare", extra)),
                 (out / f"{args.case}_compare.png", lambda: png_bytes(comparison_figure(result)))]
        _report_written(write_files(files, args.force))
        return 0
    rows = min(args.rows, len(table))
    idx = np.unique(np.linspace(0, len(table) - 1, rows).round().astype(int))
    shown = table.iloc[idx].rename(columns=lambda c: pio.unit_column(c))
    with pd.option_context("display.width", 200, "display.max_columns", None):
        say(shown.to_string(index=False, float_format=lambda v: f"{v:.6g}"))
    return 0


def cmd_compare_data(args) -> int:
    data = read_measurements(args.data)
    params, extra = gather_inputs(args, args.case)
    result = _solve(args.case, args.method, params)
    points, tests = compare_with_measurements(result, data, where=str(args.data),
                                              alpha=args.alpha)
    ex = dict(extra, **{"data file": Path(args.data).name,
                        "test": "paired t-test, d = measured - model, two-sided "
                                "(thesis appendix 5)",
                        "alpha": args.alpha})
    header = provenance(result, "compare-data", ex, "paired t-test")
    if args.out:
        out = Path(args.out)
        from .output.plotting import png_bytes, wall_stress_figure

        files = [(out / f"{args.case}_ttest.csv", lambda: pio.csv_text(tests, header)),
                 (out / f"{args.case}_data_vs_model.csv", lambda: pio.csv_text(
                     points, provenance(result, "compare-data", ex, "data vs model"))),
                 (out / f"{args.case}_data_vs_model.png", lambda: png_bytes(wall_stress_figure(
                     result, points={f"measured ({Path(args.data).name})": data})))]
        _report_written(write_files(files, args.force))
    emit(pio.csv_text(tests, header))
    significant = tests[tests["significant"]]
    if len(significant):
        q = ", ".join(significant["quantity"])
        print(f"{PROG} compare-data: model and data differ significantly for {q} "
              f"(p < {args.alpha:g})", file=sys.stderr)
        return 1
    return 0


#: Values of one swept parameter (the product of the ranges is capped by psarc.sweep).
MAX_SWEEP_VALUES = 10**6


def parse_sweep(text: str, spec: dict) -> tuple[str, list]:
    """``name=start:stop:count`` (linspace) or ``name=v1,v2,...`` -> ``(name, values)``."""
    if "=" not in text:
        raise InputError(f"--param {text!r}: expected name=start:stop:count or name=v1,v2,...")
    name, _, rng = text.partition("=")
    name = name.strip().replace("-", "_")
    if name not in spec:
        raise InputError(f"--param {text!r}: unknown parameter {name!r}; valid: {', '.join(spec)}")
    p = spec[name]
    where = f"--param {name}"
    if ":" in rng:
        parts = rng.split(":")
        if len(parts) != 3 or p.kind == "choice":
            raise InputError(f"{where}: expected start:stop:count, got {rng!r}")
        start, stop = (convert(p, s, where) for s in parts[:2])
        try:
            count = int(parts[2])
        except ValueError:
            raise InputError(f"{where}: count must be a whole number, got {parts[2]!r}") from None
        if not 1 <= count <= MAX_SWEEP_VALUES:   # before the values are made
            raise InputError(f"{where}: count must be from 1 to {MAX_SWEEP_VALUES}, got {count} "
                             "(a larger study: several --param ranges, streamed with --out)")
        values = list(np.linspace(float(start), float(stop), count))
        if p.kind == "int":
            if not all(float(v).is_integer() for v in values):
                raise InputError(f"{where}: {start}:{stop}:{count} gives non-integer values")
            values = [int(v) for v in values]
        else:
            values = [float(v) for v in values]
    else:
        values = [convert(p, s, where) for s in rng.split(",") if s.strip() != ""]
        if not values:
            raise InputError(f"{where}: no values")
    return name, values


def cmd_sweep(args) -> int:
    """A design study: :func:`psarc.sweep.sweep` over the Cartesian product of ``--param``."""
    from .sweep import SweepInterrupted, sweep, sweep_header

    case = args.case
    spec = param_spec(case)
    if not args.param:
        raise InputError("give at least one --param name=start:stop:count")
    sweeps = [parse_sweep(t, spec) for t in args.param]
    names = [n for n, _ in sweeps]
    if len(set(names)) != len(names):
        raise InputError(f"--param: a parameter is swept twice ({', '.join(names)})")
    base, extra = gather_inputs(args, case)
    base = {k: v for k, v in base.items() if k not in names}
    method = args.method or "explicit"
    extra = dict(extra, sweep="; ".join(args.param))
    kw = dict(method=method, quantities="all", jobs=args.jobs, progress=None, header=extra, **base)
    try:
        if args.out:
            done = sweep(case, dict(sweeps), out=args.out, force=args.force, **kw)
            say(f"wrote {args.out} ({done.designs} designs, {done.refused} refused)")
            return 0
        table = sweep(case, dict(sweeps), **kw)
        status, rc = f"complete, {len(table)} designs", 0
    except SweepInterrupted as exc:
        print(f"{PROG} sweep: {exc.reason}; wrote {exc.done} of {exc.total} designs"
              + (f" to {exc.path}" if exc.path is not None else ""), file=sys.stderr)
        if exc.table is None:
            return 130
        table, rc = exc.table, 130   # to stdout: the rows done, marked as in a file
        status = f"{exc.reason}, after {exc.done} of {exc.total} designs"
    header = sweep_header(case, method, base, names, extra=extra)
    emit(pio.csv_text(table, header, "N" if case.endswith("3d") else "N/m")
         + f"# status: {status}\n")
    return rc


def cmd_diff_legacy(args) -> int:
    """Run the Python port on an answers file; diff its output with a QB64 output file."""
    from . import legacy
    from .legacy import qb64io

    case = args.case
    case_module(case)
    port = legacy.port(case)     # a ValueError naming the cases with a QBasic program
    qb64io.read_output(Path(args.qb64_output))  # a missing or unreadable file: exit 2
    text, _ = port.run(Path(args.answers))
    rtol, atol = (0.0, 0.0) if args.exact else (args.rtol, args.atol)
    report, same = qb64io.diff_legacy(text, Path(args.qb64_output), rtol, atol, exact=args.exact)
    say(f"a: Python port psarc.legacy.{case} on {Path(args.answers).name}; "
        f"b: {Path(args.qb64_output).name}; rtol={rtol:g}, atol={atol:g}", report)
    return 0 if same else 1


# --------------------------------------------------------------------------------------
# parser
# --------------------------------------------------------------------------------------
def _parent_parsers():
    """The options shared by the commands, as argparse parents: the case, the inputs of a run
    (files, material, method, the case parameters) and ``--force``."""
    case = _Parser(add_help=False)
    case.add_argument("case", help=f"case study: {', '.join(CASES)}")
    inputs = _Parser(add_help=False)
    g = inputs.add_argument_group("inputs")
    g.add_argument("--input", metavar="FILE.toml",
                   help="named parameters from a TOML file (top-level name = value, or [params])")
    g.add_argument("--answers", metavar="FILE",
                   help="replay a QBasic answers file (one answer per prompt, as in "
                        "legacy_qb64/inputs/*.txt)")
    g.add_argument("--material", metavar="NAME",
                   help="phi_deg, phi_w_deg, rho_kg_m3 from EN 1991-4 Table E.1 (e.g. Cement)")
    g.add_argument("--wall-type", choices=WALL_TYPES, default=None,
                   help="EN 1991-4 wall type for --material's wall friction (default D2)")
    inputs.add_argument("--method", choices=METHODS, default=None,
                        help="explicit: the reference march shared with QBasic and the "
                             "spreadsheets (default); accurate: the high-accuracy solver "
                             "(spectral; the method of characteristics for insert3d and "
                             "rathole3d) with an error estimate")
    _add_param_options(inputs)
    force = _Parser(add_help=False)
    force.add_argument("--force", action="store_true", help="overwrite existing files")
    return case, inputs, force


def build_parser() -> argparse.ArgumentParser:
    fmt = argparse.RawDescriptionHelpFormatter
    parser = _Parser(prog=PROG, description="Stresses in silos and hoppers by the principal "
                     "stress arc method (reconstruction of O'Neill 2012).",
                     epilog="exit status: 0 success, 1 differences found or a check failed, "
                     "2 usage or input error.\n\n" + _units_epilog(), formatter_class=fmt)
    parser.add_argument("--version", action="version", version=f"%(prog)s {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", required=True,
                                parser_class=_Parser)

    p = sub.add_parser("cases", help="list the case studies and their parameters",
                       description="The case studies, their parameters with units, defaults "
                       "and allowed ranges.", epilog=_units_epilog(), formatter_class=fmt)
    p.add_argument("case", nargs="?", help="only this case")
    p.set_defaults(func=cmd_cases)

    on_case, with_inputs, with_force = _parent_parsers()
    case_help = f"case study: {', '.join(CASES)}"
    p = sub.add_parser("run", parents=[on_case, with_inputs, with_force],
                       help="solve a case; write tables and plots",
                       description="Solve a case study. With no --input/--answers/--defaults "
                       "the QBasic program's prompts are asked on stderr and read from stdin. "
                       "Without --out the wall table (CSV) goes to stdout.", formatter_class=fmt)
    p.add_argument("--defaults", action="store_true",
                   help="do not prompt: library defaults for every input not given")
    o = p.add_argument_group("output")
    o.add_argument("--out", metavar="DIR", type=out_path,
                   help="write CASE_wall.csv, CASE_field.csv, "
                   "CASE_slices.csv, CASE_wall.png, CASE_field.png here")
    o.add_argument("--xlsx", action="store_true", help="also write the workbook CASE.xlsx")
    o.add_argument("--sheet-grid", action="store_true",
                   help="solve on the grid of the case's spreadsheet model (its cells and "
                   "steps; insert3d, rathole3d: its labels), so that the --xlsx export diffs "
                   "against the recalculated spreadsheets/CASE.xlsx")
    o.add_argument("--no-plots", action="store_true", help="skip the PNG plots")
    p.set_defaults(func=cmd_run)

    ex_lines = ["example inputs (name = value [unit]):"]
    for case, params in EXAMPLE:
        units = param_spec(case)
        ex_lines.append(f"  {case}: " + ", ".join(
            f"{k} = {pio.format_value(v)} [{units[k].unit}]" for k, v in params.items()))
    p = sub.add_parser(
        "example",
        parents=[with_force],
        help="run the built-in example (2D silo and wedge hopper)",
        description="Solve a 2D silo and a 2D wedge hopper (passive) and write "
        "wall and field tables (CSV), the comparison with the classical methods "
        "and plots (PNG).",
        epilog="\n".join(ex_lines).replace("%", "%%") + "\n\n" + _units_epilog(),
        formatter_class=fmt,
    )
    p.add_argument("--out", metavar="DIR", default="psarc-example", type=out_path,
                   help="output directory (default psarc-example)")
    p.add_argument("--n-cells", type=whole(1), default=20, metavar="N",
                   help="cells across each arc [-] (default 20)")
    p.add_argument("--method", choices=METHODS, default=None, help="solver (default explicit)")
    p.set_defaults(func=cmd_example)

    p = sub.add_parser(
        "compare",
        parents=[on_case, with_inputs, with_force],
        help="PSA beside the classical methods for the same inputs",
        description="The PSA wall stresses beside Janssen (silos), the slice "
        "method and Enstad (hoppers, passive), Jenike and EN 1991-4 where they "
        "apply, at the same heights.",
        formatter_class=fmt,
    )
    p.add_argument("--rows", type=whole(1), default=11, metavar="N",
                   help="rows shown on stdout, from the top of the wall down (default 11)")
    p.add_argument("--out", metavar="DIR", type=out_path,
                   help="write CASE_compare.csv and CASE_compare.png")
    p.set_defaults(func=cmd_compare)

    p = sub.add_parser("compare-data", parents=[on_case, with_inputs, with_force],
                       help="measured wall stresses against the model (paired t-test)",
                       description="Paired t-test (thesis appendix five) of measured wall "
                       "stresses against the model at the measured heights. Data: CSV with "
                       "units in the headers, e.g. 'x [m],sigma_w [kPa],tau_w [kPa]' (height "
                       "above the base or the apex). Exit status 1 if p < --alpha.",
                       formatter_class=fmt)
    p.add_argument("--data", required=True, metavar="FILE.csv", help="measured wall stresses")
    p.add_argument("--alpha", type=significance, default=0.05,
                   help="significance level [-] (default 0.05)")
    p.add_argument("--out", metavar="DIR", type=out_path, help="also write CASE_ttest.csv, "
                   "CASE_data_vs_model.csv and CASE_data_vs_model.png")
    p.set_defaults(func=cmd_compare_data)

    p = sub.add_parser(
        "sweep",
        parents=[on_case, with_inputs, with_force],
        help="solve over a range of a parameter; one summary table",
        description="Solve a case over the Cartesian product of --param ranges; "
        "one summary row per point (CSV to stdout or --out FILE), every quantity of "
        "psarc.sweep; a point the model refuses is a row with its reason in the "
        "refusal column. A progress bar (rate, time left) is drawn on stderr when "
        "it is a terminal.",
        formatter_class=fmt,
    )
    p.add_argument("--param", action="append", metavar="NAME=START:STOP:COUNT",
                   help="a swept parameter (also NAME=V1,V2,...); repeatable")
    p.add_argument("--out", "-o", "--output", dest="out", metavar="FILE", type=out_path,
                   action=_DeprecatedOutput, help="write the summary table here, row by row "
                   "(an interrupted sweep leaves the rows done, marked interrupted); -o and "
                   "--output are deprecated names of --out")
    p.add_argument("--jobs", type=whole(1), default=1, metavar="N",
                   help="worker processes (default 1; the rows do not depend on it)")
    p.set_defaults(func=cmd_sweep)

    p = sub.add_parser("diff-legacy", help="diff the Python port against a QB64 output",
                       description="Run the Python port of the QBasic program on an answers "
                       "file and diff it against a QB64 output file (fitsdiff style: a value "
                       "differs when |a - b| > atol + rtol |b|, b the QB64 file; the report "
                       "gives the first and the largest difference). Exit status 1 if any "
                       "value differs.",
                       epilog=_units_epilog(), formatter_class=fmt)
    p.add_argument("qb64_output", metavar="QB64_OUTPUT")
    p.add_argument("--case", required=True, help=case_help)
    p.add_argument("--answers", required=True, metavar="FILE")
    p.add_argument("--rtol", type=tolerance, default=1e-12,
                   help="relative tolerance [-] (default 1e-12; the files print 15 digits)")
    p.add_argument("--atol", type=tolerance, default=0.0,
                   help="absolute tolerance, in each column's unit [Pa, m, N, rad] (default 0)")
    p.add_argument("--exact", action="store_true",
                   help="no tolerance, and the bytes must match too (line ends, exponent letters)")
    p.set_defaults(func=cmd_diff_legacy)

    p = sub.add_parser("xlsx-diff", add_help=False,
                       help="diff two workbooks of the same layout cell by cell "
                            "(psarc xlsx-diff --help)",
                       description="Same as tools/xlsx_diff.py: compare the numeric cells of "
                       "two workbooks (A.xlsx B.xlsx [--rtol --atol --sheets])")
    p.add_argument("rest", nargs=argparse.REMAINDER)
    p.set_defaults(func=cmd_xlsx_diff)
    return parser


def cmd_xlsx_diff(args) -> int:
    """Hand the arguments to :func:`psarc.spreadsheets.diff.main` (its own parser and exit
    codes)."""
    from .spreadsheets import diff

    return diff.main(args.rest)


def _one_line(exc: BaseException) -> str:
    if isinstance(exc, OSError) and exc.filename is not None and exc.strerror:
        return f"{exc.filename}: {exc.strerror}"
    text = str(exc) or type(exc).__name__
    if isinstance(exc, KeyError):
        text = f"missing key {text}"
    return " ".join(text.split())


def main(argv=None) -> int:
    """Run the ``psarc`` command line; returns the exit status (0, 1 or 2)."""
    argv = sys.argv[1:] if argv is None else list(argv)
    if argv[:1] == ["xlsx-diff"]:  # its own parser, --help included
        from .spreadsheets import diff

        return diff.main(argv[1:])
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except UsageError as exc:
        print(_one_line(exc), file=sys.stderr)
        return 2
    except SystemExit as exc:  # --help, --version
        return int(exc.code or 0)
    restore = _sigterm_as_interrupt()
    try:
        return args.func(args)
    except BrokenPipeError:  # stdout closed early (psarc cases | head): stop quietly
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        return 1
    except (ValueError, OSError, ImportError) as exc:
        print(f"{PROG} {args.command}: error: {_one_line(exc)}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f"{PROG} {args.command}: interrupted", file=sys.stderr)
        return 130
    finally:
        restore()


def _sigterm_as_interrupt():
    """Handle SIGTERM like SIGINT (a KeyboardInterrupt: partial outputs are cleaned up);
    returns the function that restores the previous handler."""
    import signal
    import threading

    if threading.current_thread() is not threading.main_thread():
        return lambda: None

    def interrupt(signum, frame):
        raise KeyboardInterrupt

    previous = signal.signal(signal.SIGTERM, interrupt)
    return lambda: signal.signal(signal.SIGTERM, previous)


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
