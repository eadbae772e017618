"""The port reproduces, byte for byte, the output files of real QB64 runs (legacy_qb64/expected/).

Every answers file ``legacy_qb64/inputs/<name>.txt`` has its real output
``expected/<name>.out.xz`` (xz of the bytes the compiled program wrote) and ``<name>.meta``
(made by ``tools/qb64_expected.py``, see legacy_qb64/README.md). The port's output for the same
answers must be the same bytes: CRLF line ends, ``D`` exponents, spacing, header lines. A
failure names the first differing line and the largest numeric difference.

Nothing here is skipped: a missing output, a ``.meta`` whose .bas or answers hash is not the
current file's (the .bas changed and the outputs were not regenerated with the real compiler)
or a port whose recorded hash is stale fails, saying what to do.
"""
from __future__ import annotations

import hashlib
import lzma
import re

import pytest

from psarc.legacy import PROMPTS, port, run
from psarc.legacy._qbasic import BAS_DIR, sha256_of
from psarc.legacy.qb64io import compare_bytes

NAMES = sorted(p.stem for p in (BAS_DIR / "inputs").glob("*.txt"))
EXPECTED = BAS_DIR / "expected"
REGENERATE = ("regenerate with the real compiler: python tools/qb64_expected.py PATH/TO/qb64pe "
              "(legacy_qb64/README.md)")


def read_meta(path) -> dict:
    out = {}
    for line in path.read_text(encoding="ascii").splitlines():
        if "=" in line:
            k, v = line.split("=", 1)
            out[k.strip()] = v.strip()
    return out


def expected_bytes(name) -> bytes:
    return lzma.decompress((EXPECTED / f"{name}.out.xz").read_bytes())


def test_every_answers_file_belongs_to_a_program():
    assert NAMES and all(name.split("_")[0] in PROMPTS for name in NAMES)
    assert set(PROMPTS) <= set(NAMES)  # every program has its built-in example
    small = {n.split("_")[0] for n in NAMES if "_small_" in n}
    assert small == set(PROMPTS)  # and a small-grid regression case


def test_one_compiler_made_every_output():
    """All outputs from one compiler build (README.md names it; a new compiler means new runs
    of every file, and README.md's "What was verified" updated)."""
    metas = [read_meta(p) for p in sorted(EXPECTED.glob("*.meta"))]
    metas += [read_meta(p) for p in sorted((BAS_DIR / "bad_inputs").glob("*.meta"))]
    assert len({(m["compiler"], m["compiler_source"], m["platform"]) for m in metas}) == 1
    readme = (BAS_DIR / "README.md").read_text(encoding="utf-8")
    commit = re.search(r"commit ([0-9a-f]{40})", metas[0]["compiler_source"]).group(1)
    assert commit in readme


def test_expected_folder_holds_exactly_the_outputs_of_the_answers_files():
    files = {p.name for p in EXPECTED.iterdir()} - {"README.md"}
    assert files == {f"{n}{ext}" for n in NAMES for ext in (".out.xz", ".meta")}
    size = sum(p.stat().st_size for p in EXPECTED.iterdir())
    assert size < 20e6, f"legacy_qb64/expected/ is {size / 1e6:.1f} MB (limit 20 MB)"


@pytest.mark.parametrize("name", NAMES)
def test_meta_matches_the_current_files(name):
    case = name.split("_")[0]
    meta_path = EXPECTED / f"{name}.meta"
    assert meta_path.is_file(), f"no {meta_path.name}: {REGENERATE}"
    meta = read_meta(meta_path)
    current = sha256_of(BAS_DIR / f"{case}.bas")
    assert port(case).BAS_SHA256 == current, "the port is stale (tests/test_legacy_provenance.py)"
    assert meta["bas"] == f"{case}.bas"
    assert meta["bas_sha256"] == current, (
        f"expected/{name}.out was made from {case}.bas {meta['bas_sha256'][:12]}..., the file is "
        f"now {current[:12]}...: {REGENERATE}")
    assert meta["answers"] == f"inputs/{name}.txt"
    assert meta["answers_sha256"] == sha256_of(BAS_DIR / meta["answers"]), (
        f"inputs/{name}.txt changed since its output was made: {REGENERATE}")
    data = expected_bytes(name)
    assert hashlib.sha256(data).hexdigest() == meta["output_sha256"]
    assert len(data) == int(meta["output_bytes"])
    assert meta["rc"] == "0" and meta["console"] == "(nothing)"
    assert meta["compile"] == f"qb64pe -w -x -q -m {case}.bas -o {case} (no compiler output)"
    assert re.search(r"QB64-PE Compiler V\d+\.\d+", meta["compiler"])
    assert re.search(r"QB64pe commit [0-9a-f]{40}", meta["compiler_source"])
    assert "/work/" not in meta_path.read_text(encoding="ascii")  # no machine path


#: The small-grid regression case of every program in the default run; the built-in examples
#: (full-size grids, about a second each in the line-for-line port) with ``-m slow``.
PORT_RUNS = [n if "_small_" in n else pytest.param(n, marks=pytest.mark.slow) for n in NAMES]


@pytest.mark.parametrize("name", PORT_RUNS)
def test_port_reproduces_qb64_output_byte_for_byte(name, tmp_path):
    case = name.split("_")[0]
    theirs = expected_bytes(name)
    out_path = tmp_path / f"{case}.out"
    text = run(case, BAS_DIR / "inputs" / f"{name}.txt", out_path=out_path)
    ours = out_path.read_bytes()
    assert ours == text.encode("ascii")
    report = compare_bytes(ours, theirs)
    assert report.identical, f"{name}: port (a) vs QB64 (b):\n{report.format()}"


def test_a_differing_output_is_reported_by_line_and_number():
    """The comparison itself: one value changed in the last printed digit, and the line ends."""
    theirs = expected_bytes("silo2d_small_active_cohesive")
    lines = theirs.split(b"\r\n")
    k = lines.index(b"# table wall") + 5
    fields = lines[k].split()
    old = fields[6]
    new = old[:15] + bytes([old[15] ^ 1]) + old[16:]  # one digit of sigma_w_Pa
    lines[k] = lines[k].replace(old, new)
    report = compare_bytes(b"\r\n".join(lines), theirs)
    assert not report.identical and report.line == k + 1
    assert report.numbers.n_different == 1
    assert (report.numbers.first.table, report.numbers.first.column) == ("wall", "sigma_w_Pa")
    assert report.numbers.largest == report.numbers.first
    text = report.format()
    assert f"first differing line {k + 1}" in text and "sigma_w_Pa" in text
    lf = compare_bytes(theirs.replace(b"\r\n", b"\n"), theirs)
    assert not lf.identical and lf.line == 1 and lf.numbers.identical  # same numbers, not bytes
