"""tools/qb64_expected.py, the regeneration of the real outputs, run without a real compiler.

A stand-in ``qb64pe`` "compiles" ``<case>.bas`` into a script that runs the port
(``python -m psarc.legacy <case> ...``); the tool, run on a copy of legacy_qb64/, must then write
the committed output bytes and a complete ``.meta``. This checks the procedure of
legacy_qb64/README.md ("Rebuilding the expected outputs") in CI, not QB64.
"""
from __future__ import annotations

import lzma
import os
import shutil
import stat
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]

FAKE = """#!/bin/sh
# stand-in for qb64pe: -v, or -w -x -q -m CASE.bas -o OUT
if [ "$1" = "-v" ]; then echo "QB64-PE Compiler V4.6.0-STANDIN"; exit 0; fi
case_name=$(basename "$5" .bas)
printf '#!/bin/sh\\nPYTHONPATH="%s" exec "%s" -m psarc.legacy %s "$@"\\n' "{root}" "{python}" "$case_name" > "$7"
chmod +x "$7"
"""


@pytest.mark.slow  # subprocess (tools/qb64_expected.py and the port it runs)
def test_tool_writes_the_committed_bytes_and_meta(tmp_path):
    legacy = tmp_path / "legacy_qb64"
    shutil.copytree(ROOT / "legacy_qb64", legacy, ignore=shutil.ignore_patterns("*.out.xz"))
    fake = tmp_path / "qb64pe"
    fake.write_text(FAKE.format(root=ROOT, python=sys.executable))
    fake.chmod(fake.stat().st_mode | stat.S_IXUSR)
    name = "silo2d_small_active_cohesive"
    proc = subprocess.run([sys.executable, str(ROOT / "tools" / "qb64_expected.py"), str(fake),
                           "--only", name, "--no-bad-inputs", "--legacy-dir", str(legacy)],
                          capture_output=True, text=True, env=dict(os.environ, PYTHONPATH=str(ROOT)),
                          timeout=300)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert "compiled rathole3d.bas: no warnings" in proc.stdout
    made = lzma.decompress((legacy / "expected" / f"{name}.out.xz").read_bytes())
    committed = lzma.decompress((ROOT / "legacy_qb64" / "expected" / f"{name}.out.xz").read_bytes())
    assert made == committed
    new = (legacy / "expected" / f"{name}.meta").read_text().splitlines()
    old = (ROOT / "legacy_qb64" / "expected" / f"{name}.meta").read_text().splitlines()
    keys = [ln.split("=", 1)[0] for ln in old]
    assert [ln.split("=", 1)[0] for ln in new if not ln.startswith("compiler_source=")] == \
        [k for k in keys if k != "compiler_source"]
    same = [k for k in keys if k not in ("seconds", "compiler", "compiler_source", "platform")]
    assert {ln for ln in new if ln.split("=", 1)[0] in same} == \
        {ln for ln in old if ln.split("=", 1)[0] in same}
    assert str(tmp_path) not in "\n".join(new)  # no machine path in a .meta
