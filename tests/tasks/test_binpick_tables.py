"""The code digest that keys cached bin tables (no simulation)."""

from __future__ import annotations

import re

from simplehands.tasks.binpick.tables import code_digest, code_text

SOURCE = '''"""A module."""

import math

#: A constant.
K = 0.5  # (tuned)


def f(x):
    """Scale ``x``."""
    return K * math.sqrt(x)


class C:
    """A class."""

    def g(self):
        """Only a docstring."""
'''


def test_comments_docstrings_and_layout_do_not_change_the_code_text() -> None:
    edited = (
        SOURCE.replace('"""Scale ``x``."""', '"""Scale ``x``, differently worded.\n\n    More."""')
        .replace("# (tuned)", "# (tuned, by hand)")
        .replace("#: A constant.\n", "")
        .replace("return K * math.sqrt(x)", "return K * math.sqrt(\n        x\n    )")
    )
    assert edited != SOURCE
    assert code_text(edited) == code_text(SOURCE)
    # A function left with only its docstring still has a body.
    assert "Pass()" in code_text(SOURCE)


def test_any_change_of_the_code_changes_the_code_text() -> None:
    for old, new in (
        ("K = 0.5", "K = 0.51"),
        ("math.sqrt(x)", "math.sqrt(x + 0)"),
        ("def f(x)", "def f(y)"),
        ("return K", "return -K"),
        ('"""Only a docstring."""', '"""Only a docstring."""\n        return 1'),
    ):
        assert code_text(SOURCE.replace(old, new)) != code_text(SOURCE), (old, new)
    # A string that is not a docstring is code.
    assert code_text("x = 1\n'a'\n") != code_text("x = 1\n'b'\n")


def test_the_digest_is_short_hex_and_stable() -> None:
    d = code_digest()
    assert re.fullmatch(r"[0-9a-f]{12}", d) and code_digest() == d
