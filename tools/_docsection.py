"""The generated section of a docs page, between two marker comments: the one rule of the tools
that write one (tools/hoop_admissibility_report.py, tools/rathole_dcrit_table.py).

The section runs from the ``begin`` marker to the ``end`` marker and its line end; the tool's
``generate()`` returns it with both markers, and the hand-written text around it is kept.
``--check`` compares the page with what would be written instead of writing it.
Exit codes: 0 written or up to date, 1 stale (``--check``), 2 usage error (no markers).
"""

from __future__ import annotations

import argparse
import pathlib
import sys
from collections.abc import Callable


def update_section(doc: pathlib.Path, begin: str, end: str, generate: Callable[[], str],
                   check: bool, tool: str) -> int:
    """Rewrite the section of ``doc`` between ``begin`` and ``end`` with ``generate()``.

    Parameters
    ----------
    doc : pathlib.Path
        The docs page.
    begin, end : str
        The marker comments (``generate()`` includes them).
    generate : callable
        Returns the new section; called only if both markers are in the page.
    check : bool
        Compare instead of writing: 1 (and a line on stderr naming ``tool``) if stale.
    tool : str
        The command that regenerates the page, named in the message.

    Returns
    -------
    int
        0 written or up to date, 1 stale, 2 markers not found.
    """
    text = doc.read_text()
    if begin not in text or end not in text:
        print(f"{doc}: markers not found", file=sys.stderr)
        return 2
    head, rest = text.split(begin, 1)
    _, tail = rest.split(end + "\n", 1) if end + "\n" in rest else rest.split(end, 1)
    new = head + generate() + tail
    if check:
        if new != text:
            print(f"{doc} is stale: run {tool}", file=sys.stderr)
            return 1
        return 0
    doc.write_text(new)
    return 0


def main(description: str, doc: pathlib.Path, begin: str, end: str,
         generate: Callable[[], str], tool: str, argv=None) -> int:
    """The command line of such a tool: no option writes the section, ``--check`` checks it.

    Parameters
    ----------
    description : str
        The tool's one-line description (``--help``).
    doc, begin, end, generate, tool
        As :func:`update_section`.
    argv : list of str, optional
        The arguments (default ``sys.argv[1:]``).

    Returns
    -------
    int
        The exit code of :func:`update_section` (2 also for a usage error, from argparse).
    """
    ap = argparse.ArgumentParser(description=description)
    ap.add_argument("--check", action="store_true", help=f"exit 1 if {doc.name}'s generated "
                    "section is stale")
    args = ap.parse_args(argv)
    return update_section(doc, begin, end, generate, args.check, tool)
