"""Designs per second of psarc.solve in a loop, psarc.sweep with one and two workers, and the floor.

Writes its own section of ``docs/numerics.md``, between the markers ``<!-- bench_sweep:begin -->``
and ``<!-- bench_sweep:end -->`` at the end of the file (``tools/bench_accuracy.py`` regenerates
the rest and keeps this section)::

    python tools/bench_sweep.py             # about 4 minutes on 2 cores
    python tools/bench_sweep.py --quick     # smaller counts, for checking (under a minute)
    python tools/bench_sweep.py --rss-designs 1000000   # the 10^6-design memory run (~8 min more)

For every case and both methods, on designs that differ in ``phi_deg`` (30 to 40 degrees, the
case's other inputs at their defaults), all in the same run:

* ``psarc.solve`` in a loop, reading ``Result.wall`` only (the lazy tables are not made), and
  reading ``Result.field`` too (the whole Result: what every design cost before the tables were
  lazy);
* ``psarc.sweep`` with ``jobs=1`` and ``jobs=2`` (the pool's start-up included);
* the floor of the centred cases: the two bare matrix exponentials per design
  (``scipy.linalg.expm`` of the spectral matrices at 24 and 36 modes times the step), which
  any evaluation of the spectral solution needs.

Then the targets: 10^4 cone3d designs with the accurate solver and ``jobs=2``, beside the old
command (``psarc sweep`` of :data:`BASELINE_COMMIT`, before ``psarc.sweep``: every design
validated, then solved with its whole Result and summarised), measured on a subset in the same
run; the time of ``psarc.solve`` with the whole Result read (wall, field with the hoop stress and
the utilisation, meta; median of repeats), with where it goes; and the peak resident memory of
streamed silo2d sweeps of 100 and of many designs, each in its own subprocess.

The BLAS is limited to one thread per process. Times are wall-clock on a machine that may be
shared: the section records the load average at the start and at the end.
"""
from __future__ import annotations

import os

for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import argparse  # noqa: E402
import json  # noqa: E402
import platform  # noqa: E402
import statistics  # noqa: E402
import subprocess  # noqa: E402
import sys  # noqa: E402
import tempfile  # noqa: E402
import time  # noqa: E402
from pathlib import Path  # noqa: E402

import numpy as np  # noqa: E402
from scipy.linalg import expm  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

import psarc  # noqa: E402
from psarc.solve import build_scene  # noqa: E402
from psarc.solvers import spectral as acc  # noqa: E402
from psarc.sweep import CENTRED_CASES, sweep  # noqa: E402

BEGIN, END = "<!-- bench_sweep:begin -->", "<!-- bench_sweep:end -->"
#: Inputs besides the swept phi_deg (the case defaults otherwise).
BASE = {"rathole3d": {"cohesion_Pa": 2000.0, "rathole_half_angle_deg": 5.0}}
METHODS = ("explicit", "accurate")


def designs(case: str, n: int) -> list[dict]:
    return [{"phi_deg": float(v)} for v in np.linspace(30.0, 40.0, n)]


def endless_designs():
    """30, 40, 35, 32.5, 37.5, ... degrees: as many designs as a loop takes, none made twice."""
    k = 0
    while True:
        k += 1
        yield {"phi_deg": 30.0 + 10.0 * ((k * 0.6180339887498949) % 1.0)}


def rate_of(run, n: int) -> float:
    t0 = time.perf_counter()
    run()
    return n / (time.perf_counter() - t0)


def solve_loop_rate(case, method, budget: float, field: bool) -> float:
    """Designs per second of psarc.solve in a loop for about ``budget`` seconds."""
    base = BASE.get(case, {})
    done, t0 = 0, time.perf_counter()
    for d in endless_designs():
        res = psarc.solve(case, method=method, **base, **d)
        _ = res.wall
        if field:
            _ = res.field
        done += 1
        if time.perf_counter() - t0 > budget and done >= 3:
            break
    return done / (time.perf_counter() - t0)


def floor_rate(case, n: int) -> float:
    """Designs per second of the bare matrix exponentials (24 and 36 modes) of the spectral
    solver of a centred case: the matrices are built beforehand, only ``expm`` is timed."""
    mats = []
    for d in designs(case, n):
        scene = build_scene(case, **BASE.get(case, {}), **d)
        tau = acc.march_variable(scene.family, scene.r)
        h = (tau[-1] - tau[0]) / (tau.size - 1)
        for m in (24, 36):
            M, _, _ = acc.semi_discrete_system(scene.family, scene.k_ratio, scene.gamma, m)
            mats.append(M * h)
    t0 = time.perf_counter()
    for Mh in mats:
        expm(Mh)
    return n / (time.perf_counter() - t0)


def sweep_rates(case, method, budget: float) -> dict:
    """``psarc.sweep`` with 1 and 2 workers on the same designs (count from a short probe)."""
    base = BASE.get(case, {})
    probe = rate_of(lambda: sweep(case, designs(case, 4), method=method, **base), 4)
    n = int(min(max(probe * budget, 8), 20000))
    grid = designs(case, n)
    r1 = rate_of(lambda: sweep(case, grid, method=method, **base), n)
    r2 = rate_of(lambda: sweep(case, grid, method=method, jobs=2, **base), n)
    return {"n": n, "sweep1": r1, "sweep2": r2}


def old_summary_row(result) -> dict:
    """One row of the table of the old ``psarc sweep`` (``psarc.cli.summary_row`` of
    :data:`BASELINE_COMMIT`, reproduced here for the measurement of the old command): the
    wall-stress extremes, the last arc and the solver's numbers, from the whole Result."""
    w = result.wall
    k = int(np.argmax(w["sigma_w_Pa"].to_numpy()))
    row = {"sigma_w_max_Pa": float(w["sigma_w_Pa"].iloc[k]),
           "x_at_sigma_w_max_m": float(w["x_m"].iloc[k]),
           "tau_w_max_Pa": float(w["tau_w_Pa"].max()),
           "x_last_m": float(w["x_m"].iloc[-1]),
           "sigma_w_last_Pa": float(w["sigma_w_Pa"].iloc[-1])}
    for col in ("sigma_R_axis_Pa", "vertical_force_N"):
        if col in w:
            stem, unit = col.rsplit("_", 1)
            row[f"{stem}_last_{unit}"] = float(w[col].iloc[-1])
    for key, v in result.meta.items():
        number = isinstance(v, (int, float)) and not isinstance(v, bool)
        if key != "method" and (v is None or number):
            row[key] = np.nan if v is None else v
    return row


def today_sweep_rate(case, method, n: int) -> float:
    """The loop of the old ``psarc sweep`` (psarc/cli.py cmd_sweep of :data:`BASELINE_COMMIT`),
    reproduced in this process: validate every point, then solve each with its whole Result
    (field and hoop stress) and summarise it (:func:`old_summary_row`)."""
    base = BASE.get(case, {})
    pts = designs(case, n)
    t0 = time.perf_counter()
    for d in pts:
        build_scene(case, **base, **d)
    rows = []
    for d in pts:
        res = psarc.solve(case, method=method, **base, **d)
        _ = res.field
        rows.append(old_summary_row(res))
    return n / (time.perf_counter() - t0)


#: The last commit before ``psarc.sweep``: the old ``psarc sweep`` command is run from its tree.
BASELINE_COMMIT = "0ce95f46092701e158a32dcf2bfae67aa404c16f"


def today_cli_rate(n: int) -> tuple[float, str]:
    """Designs per second of the old ``psarc sweep`` command (:data:`BASELINE_COMMIT`),
    on cone3d with the accurate solver (``phi_deg`` x ``alpha_deg``), from the difference of a
    run of 10 and one of ``n + 10`` designs (the start-up cancels). Falls back to
    :func:`today_sweep_rate` where the commit is not at hand."""
    with tempfile.TemporaryDirectory() as tmp:
        try:
            tar = subprocess.run(["git", "-C", str(ROOT), "archive", BASELINE_COMMIT],
                                 capture_output=True, check=True).stdout
            subprocess.run(["tar", "-x", "-C", tmp], input=tar, check=True)
        except (OSError, subprocess.CalledProcessError):
            return today_sweep_rate("cone3d", "accurate", n), "the same loop in this process"
        env = dict(os.environ, PYTHONPATH=tmp)
        times = []
        for count in (10, n + 10):
            cmd = [sys.executable, "-m", "psarc", "sweep", "cone3d", "--method", "accurate",
                   "--param", f"phi_deg=30:40:{count // 10}", "--param", "alpha_deg=10:30:10",
                   "-o", str(Path(tmp) / "today.csv"), "--force"]
            t0 = time.perf_counter()
            subprocess.run(cmd, env=env, cwd=tmp, check=True, capture_output=True)
            times.append(time.perf_counter() - t0)
        return n / (times[1] - times[0]), f"`psarc sweep` of commit {BASELINE_COMMIT[:7]}"


def full_result_ms(case, repeats: int, warm_s: float = 0.0,
                   span_s: float = 0.0) -> tuple[float, float, int]:
    """Median and fastest time of psarc.solve(method="accurate") with the whole Result read: the
    wall, the field (the hoop stress, the utilisation), the tables, the slices and the meta
    (the fastest shows how much of the median is the shared machine's load), after ``warm_s``
    seconds of the same solves, over at least ``repeats`` solves and ``span_s`` seconds: this
    machine's speed swings by a third within a fraction of a second and is slower for a second
    or two after an idle spell, so 21 solves in a row (0.15 s of cone3d) sample one swing. [ms,
    ms, -]"""
    base = BASE.get(case, {})

    def one():
        t0 = time.perf_counter()
        res = psarc.solve(case, method="accurate", **base)
        _ = res.wall, res.field, res.tables, res.slices, dict(res.meta)
        return time.perf_counter() - t0
    start = time.perf_counter()
    while time.perf_counter() - start < warm_s:
        one()
    times, start = [], time.perf_counter()
    while len(times) < repeats or time.perf_counter() - start < span_s:
        times.append(one())
    return 1e3 * statistics.median(times), 1e3 * min(times), len(times)


def full_result_parts(case, repeats: int) -> dict:
    """Where the time of :func:`full_result_ms` goes (separate repeats, timed inside): median
    times of building the scene (``psarc.solve.build_scene``: parameters, arcs, grid) and of
    tracing the characteristics (``Nodes.trace``, psarc/solvers/tracing.py) [ms], and the
    minor page faults per solve (fresh memory the allocator maps for the tables)."""
    import resource

    from psarc.solvers import characteristics

    solve_module = sys.modules["psarc.solve"]
    spent = {"scene": 0.0, "trace": 0.0}

    def timed(key, fn):
        def wrapper(*a, **k):
            t0 = time.perf_counter()
            try:
                return fn(*a, **k)
            finally:
                spent[key] += time.perf_counter() - t0
        return wrapper

    saved = solve_module.build_scene, characteristics.Nodes.trace
    solve_module.build_scene = timed("scene", saved[0])
    characteristics.Nodes.trace = timed("trace", saved[1])
    base = BASE.get(case, {})
    parts = {"scene": [], "trace": [], "total": []}
    faults = 0
    try:
        for _ in range(repeats):
            spent.update(scene=0.0, trace=0.0)
            f0, t0 = resource.getrusage(resource.RUSAGE_SELF).ru_minflt, time.perf_counter()
            res = psarc.solve(case, method="accurate", **base)
            _ = res.wall, res.field, res.tables, res.slices, dict(res.meta)
            parts["total"].append(time.perf_counter() - t0)
            faults += resource.getrusage(resource.RUSAGE_SELF).ru_minflt - f0
            parts["scene"].append(spent["scene"])
            parts["trace"].append(spent["trace"])
    finally:
        solve_module.build_scene, characteristics.Nodes.trace = saved
    out = {k: 1e3 * statistics.median(v) for k, v in parts.items()}
    out["faults"] = faults / repeats
    return out


KEPT_PAGES_SCRIPT = r"""
import json, statistics, sys, time
import psarc
case, repeats, base = sys.argv[1], int(sys.argv[2]), json.loads(sys.argv[3])
times = []
for _ in range(repeats + 1):
    t0 = time.perf_counter()
    res = psarc.solve(case, method="accurate", **base)
    _ = res.wall, res.field, res.tables, res.slices, dict(res.meta)
    times.append(time.perf_counter() - t0)
print(json.dumps(1e3 * statistics.median(times[1:])))
"""
#: glibc told to keep freed memory (no trimming, no per-array mmap): the same computation
#: without the page faults of fresh memory, for comparison only (not the target's setting).
KEPT_PAGES_ENV = {"MALLOC_MMAP_THRESHOLD_": str(32 * 2**20), "MALLOC_TRIM_THRESHOLD_": str(2**30)}


def kept_pages_ms(case, repeats: int) -> float:
    """:func:`full_result_ms` in a subprocess with :data:`KEPT_PAGES_ENV`. [ms]"""
    env = dict(os.environ, PYTHONPATH=str(ROOT), **KEPT_PAGES_ENV)
    out = subprocess.run([sys.executable, "-c", KEPT_PAGES_SCRIPT, case, str(repeats),
                          json.dumps(BASE.get(case, {}))], env=env, capture_output=True,
                         text=True, check=True)
    return float(out.stdout.strip().splitlines()[-1])


RSS_SCRIPT = r"""
import json, resource, sys, time
import numpy as np
import psarc
n, jobs, path = int(sys.argv[1]), int(sys.argv[2]), sys.argv[3]
t0 = time.perf_counter()
done = psarc.sweep("silo2d", {"height_m": list(np.linspace(1.0, 20.0, n // 100)),
                              "phi_w_deg": list(np.linspace(10.0, 29.0, 100))},
                   n_cells=1, jobs=jobs, out=path, force=True, max_designs=n)
dt = time.perf_counter() - t0
self_kb = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
child_kb = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
print(json.dumps({"n": done.designs, "refused": done.refused, "seconds": dt,
                  "rss_mib": self_kb / 1024, "worker_rss_mib": child_kb / 1024}))
"""


def rss_run(n: int, jobs: int) -> dict:
    """Peak resident memory of a streamed silo2d sweep of ``n`` designs, in a subprocess."""
    with tempfile.TemporaryDirectory() as tmp:
        env = dict(os.environ, PYTHONPATH=str(ROOT))
        out = subprocess.run([sys.executable, "-c", RSS_SCRIPT, str(n), str(jobs),
                              str(Path(tmp) / "rss.csv")], env=env, capture_output=True,
                             text=True, check=True)
        got = json.loads(out.stdout.strip().splitlines()[-1])
        with open(Path(tmp) / "rss.csv") as fh:
            got["lines"] = sum(1 for line in fh if not line.startswith("#")) - 1
        return got


def fmt_rate(v) -> str:
    if v is None:
        return "-"
    return f"{v:,.0f}" if v >= 100 else (f"{v:.1f}" if v >= 10 else f"{v:.2f}")


def section(res: dict, args) -> str:
    L = [BEGIN, "", "## 9. Design studies: designs per second (tools/bench_sweep.py)", ""]
    add = L.append
    add(f"Generated by `python tools/bench_sweep.py{' --quick' if args.quick else ''}"
        f"{f' --rss-designs {args.rss_designs}' if args.rss_designs != RSS_DEFAULT else ''}`"
        f" in {res['seconds']:.0f} s on {res['machine']}; BLAS one thread per process; load "
        f"average {res['load_start']} at the start and {res['load_end']} at the end (the machine "
        "is shared, so the rates are lower bounds of what it does alone). Designs differ in "
        "`phi_deg` (30 to 40 degrees), the other inputs at the case defaults. Columns: "
        "`psarc.solve` in a loop reading `Result.wall` only (the lazy field is not made) and "
        "reading `Result.field` too (the whole Result, what every design cost before the tables "
        "were lazy); "
        "`psarc.sweep` with `jobs=1` and `jobs=2` on the same designs (pool start-up included); "
        "the floor of the centred cases, the two bare matrix exponentials per design (24 and "
        "36 modes) that any evaluation of the spectral solution needs.\n")
    add("| case | method | solve, wall [designs/s] | solve, whole Result | sweep, jobs=1 | "
        "sweep, jobs=2 | floor: expm only | sweep jobs=2 / whole Result |")
    add("| --- | --- | ---: | ---: | ---: | ---: | ---: | ---: |")
    for r in res["cases"]:
        ratio = r["sweep2"] / r["solve_full"]
        add(f"| {r['case']} | {r['method']} | {fmt_rate(r['solve_wall'])} | "
            f"{fmt_rate(r['solve_full'])} | {fmt_rate(r['sweep1'])} ({r['n']} designs) | "
            f"{fmt_rate(r['sweep2'])} | {fmt_rate(r.get('floor'))} | {ratio:.1f}x |")
    t = res["targets"]
    add("")
    add("### Targets\n")

    def ok(c):
        return "met" if c else "**not met**"

    add(f"- **{t['n_cone']} cone3d designs, accurate solver, `jobs=2`**: {t['cone_seconds']:.1f} s "
        f"({t['cone_rate']:,.0f} designs/s; {t['cone_refused']} refused; largest error estimate "
        f"{t['cone_err']:.1e}); extrapolated to 10^4 designs: {1e4 / t['cone_rate']:.1f} s "
        f"(target 20 s: {ok(1e4 / t['cone_rate'] <= 20)}). The old command ({t['today_how']}, "
        f"before `psarc.sweep`, on {t['n_today']} designs of the same kind in this run): "
        f"{t['today_rate']:,.1f} designs/s, so 10^4 designs take {1e4 / t['today_rate']:.0f} s; "
        f"ratio {t['cone_rate'] / t['today_rate']:.1f}x (target 10x: "
        f"{ok(t['cone_rate'] / t['today_rate'] >= 10)}).")
    for case, target in (("cone3d", 10.0), ("insert3d", 50.0), ("rathole3d", 50.0)):
        (ms, fastest, n_solves), parts = t["full_ms"][case], t["parts"][case]
        kept = t["kept_ms"][case]
        warm, span = FULL_TIMING[args.quick]
        how = (f"median of {n_solves} solves over {span:g} s after {warm:g} s of them" if span
               else f"median of {n_solves}")
        traced = (f", tracing the characteristics (psarc/solvers/tracing.py) "
                  f"{parts['trace']:.0f} ms" if parts["trace"] > 0 else "")
        add(f"- **`psarc.solve(\"{case}\", method=\"accurate\")` with the whole Result** (wall, "
            f"field with the hoop stress and the utilisation, tables, meta; {how}): {ms:.1f} ms "
            f"(fastest {fastest:.1f} ms; target {target:g} ms, "
            f"judged on the median: {ok(ms <= target)}). Of it "
            f"(separate repeats, {parts['total']:.1f} ms): building the scene (parameters, arcs, "
            f"grid) {parts['scene']:.1f} ms{traced}; {parts['faults']:,.0f} minor page faults per "
            f"solve (fresh memory for the tables). With glibc told to keep freed memory "
            f"(`MALLOC_MMAP_THRESHOLD_`, `MALLOC_TRIM_THRESHOLD_`; for comparison only): "
            f"{kept:.1f} ms.")
    small, big = t["rss_small"], t["rss_big"]
    ratio = big["rss_mib"] / small["rss_mib"]
    ratio_w = big["worker_rss_mib"] / small["worker_rss_mib"]
    verdict = (ok(max(ratio, ratio_w) <= 1.5) if big["n"] >= 10**6
               else "measured at fewer designs; `--rss-designs 1000000` for the target")
    add(f"- **Flat memory, streamed silo2d sweep** (`n_cells=1`, `out=FILE`, `jobs=2`, each run "
        f"in its own process): {small['n']} designs: peak RSS {small['rss_mib']:.0f} MiB (main "
        f"process), {small['worker_rss_mib']:.0f} MiB (largest worker); {big['n']:,} designs "
        f"({big['lines']:,} rows written, {big['refused']:,} refused, {big['seconds']:.0f} s, "
        f"{big['n'] / big['seconds']:,.0f} designs/s): {big['rss_mib']:.0f} MiB and "
        f"{big['worker_rss_mib']:.0f} MiB; ratios {ratio:.2f} and {ratio_w:.2f} (target 1.5 "
        f"at 10^6 designs: {verdict}).")
    add("")
    add("Where the time goes, and what is left: the sweep of a centred case builds no table and "
        "marches the spectral solution projected on the wall and the axis "
        "(`psarc.solvers.spectral.spectral_wall_axis`); what remains per design is the scene "
        "(the arcs, `psarc.scene.arc_grid`), the two spectral systems, their condition numbers "
        "and exponentials, each a few NumPy calls on 24 x 24 and 36 x 36 matrices. The whole "
        "Result of a centred case adds the field interpolated at the cell centres and its hoop "
        "stress, each one matrix product of the node values "
        "(`psarc.solvers.spectral.horizontal_balance_operators`), the utilisation, and the "
        "tables' columns, each table one block filled in place (the page faults above count "
        "the fresh memory mapped for them). The annular cases (insert3d, rathole3d) trace their "
        "characteristics "
        "(psarc/solvers/tracing.py: on a line piece and on the insert's pencil one autonomous "
        "flow, `psarc.solvers.lineflow` and `psarc.solvers.pencilflow`, whose time function is "
        "fitted once and whose ln G and J are quadratures on adaptive panels, all "
        "characteristics in one rate evaluation a round; DOP853 where the flow does not apply) "
        "from every node of the regions' interpolants (wall, inner end, the field's tensor "
        "grid): " + "; ".join(
            f"{case} {100 * p['trace'] / p['total']:.0f} % of its whole Result in the tracing "
            f"and {100 * p['scene'] / p['total']:.0f} % in the scene"
            for case, p in ((c, t["parts"][c]) for c in FULL_CASES if t["parts"][c]["trace"] > 0))
        + " (the separate repeats above); the rest is the field's interpolation at the cells, "
        "its hoop stress and utilisation, the insert's forces, and the tables.")
    add("")
    add(END)
    return "\n".join(L) + "\n"


def write_section(path: Path, text: str) -> None:
    """Replace the section between the markers, or append it at the end of the file."""
    old = path.read_text() if path.exists() else ""
    i, j = old.find(BEGIN), old.find(END)
    if i >= 0 and j > i:
        new = old[:i] + text.rstrip("\n") + old[j + len(END):]
        new = new.rstrip("\n") + "\n"
    else:
        new = old.rstrip("\n") + ("\n\n" if old else "") + text
    path.write_text(new)


RSS_DEFAULT = 100_000
#: The cases of the full-Result targets.
FULL_CASES = ("cone3d", "insert3d", "rathole3d")
#: Seconds of warm-up and the least time spanned by the targets' solves (quick: none).
FULL_TIMING = {False: (1.0, 3.0), True: (0.0, 0.0)}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="smaller counts (under a minute)")
    ap.add_argument("--rss-designs", type=int, default=RSS_DEFAULT,
                    help=f"designs of the large memory run (default {RSS_DEFAULT}; 1000000 for the "
                         "memory target, about 8 minutes more)")
    ap.add_argument("--cases", nargs="*", default=None, help="subset of psarc.CASES")
    ap.add_argument("--out", type=Path, default=ROOT / "docs" / "numerics.md")
    args = ap.parse_args(argv)
    args.repeats = 3 if args.quick else 7
    args.full_repeats = 5 if args.quick else 21   # the targets: more repeats, the load varies
    budget = 0.4 if args.quick else 1.2
    t_start = time.perf_counter()
    load_start = " ".join(f"{v:.2f}" for v in os.getloadavg())
    cases = args.cases or list(psarc.CASES)
    rows = []
    for case in cases:
        for method in METHODS:
            print(f"{case} {method} ...", file=sys.stderr, flush=True)
            r = {"case": case, "method": method,
                 "solve_wall": solve_loop_rate(case, method, budget / 2, field=False),
                 "solve_full": solve_loop_rate(case, method, budget / 2, field=True),
                 **sweep_rates(case, method, budget)}
            if case in CENTRED_CASES and method == "accurate":
                r["floor"] = floor_rate(case, 50 if args.quick else 200)
            rows.append(r)
    print("targets ...", file=sys.stderr, flush=True)
    n_cone = 2000 if args.quick else 10_000
    grid = [{"phi_deg": float(p), "alpha_deg": float(a)}
            for p in np.linspace(30.0, 40.0, n_cone // 100) for a in np.linspace(10.0, 30.0, 100)]
    t0 = time.perf_counter()
    table = sweep("cone3d", grid, method="accurate", jobs=2)
    cone_seconds = time.perf_counter() - t0
    n_today = 40 if args.quick else 200
    today, today_how = today_cli_rate(n_today)
    targets = {"n_cone": n_cone, "cone_seconds": cone_seconds, "cone_rate": n_cone / cone_seconds,
               "cone_refused": int((table["refusal"] != "").sum()),
               "cone_err": float(table["error_estimate"].max()), "n_today": n_today,
               "today_rate": today, "today_how": today_how,
               "full_ms": {c: full_result_ms(c, args.full_repeats, *FULL_TIMING[args.quick])
                           for c in FULL_CASES},
               "parts": {c: full_result_parts(c, args.repeats) for c in FULL_CASES},
               "kept_ms": {c: kept_pages_ms(c, args.repeats) for c in FULL_CASES}}
    print("memory ...", file=sys.stderr, flush=True)
    targets["rss_small"] = rss_run(100, 2)
    targets["rss_big"] = rss_run(2000 if args.quick else args.rss_designs, 2)
    res = {"cases": rows, "targets": targets, "seconds": time.perf_counter() - t_start,
           "machine": f"{platform.machine()}, {os.cpu_count()} cores, Python "
                      f"{platform.python_version()}, NumPy {np.__version__}",
           "load_start": load_start, "load_end": " ".join(f"{v:.2f}" for v in os.getloadavg())}
    write_section(args.out, section(res, args))
    print(f"wrote the bench_sweep section of {args.out}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
