"""One spelling throughout: British ``-ise`` (``synthesise``, ``Synthesiser``, ``analyse``), as the
prose of README.md and docs/ and the package name ``dpdesign.modelling`` have it.  The identifiers
of dpdesign, its tests and benchmarks hold no ``-ize`` form of the words the package uses
(names of other libraries, e.g. ``DocTestRunner.summarize``, are not ours to respell)."""

from __future__ import annotations

import io
import re
import tokenize
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
AMERICAN = re.compile(r"synthesiz|analyz|summariz|generaliz|optimiz|normaliz|discretiz|lineariz|regulariz",
                      re.IGNORECASE)
#: other libraries' names (scipy.optimize, doctest's summarize and NORMALIZE_WHITESPACE)
FOREIGN = {"summarize", "optimize", "minimize_scalar", "NORMALIZE_WHITESPACE"}


def american_identifiers(source: str) -> list[str]:
    """The NAME tokens of ``source`` spelt with an American ``-ize`` ending of the package's words."""
    if not AMERICAN.search(source):
        return []
    return [t.string for t in tokenize.generate_tokens(io.StringIO(source).readline)
            if t.type == tokenize.NAME and AMERICAN.search(t.string) and t.string not in FOREIGN]


def test_the_checker_sees_an_american_name():
    assert american_identifiers("from x import LmiSynthesizer, synthesise\nsynthesize_file(p)\n") \
        == ["LmiSynthesizer", "synthesize_file"]


def test_identifiers_are_spelt_british():
    bad = [f"{p.relative_to(ROOT)}: {n}" for folder in ("dpdesign", "tests", "benchmarks")
           for p in sorted((ROOT / folder).rglob("*.py")) for n in american_identifiers(p.read_text())]
    assert bad == []
