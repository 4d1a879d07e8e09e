"""Small number formats of the printed tables: fixed decimals without a negative zero,
counts with their noun in number."""

from __future__ import annotations

__all__ = ["fixed", "plural"]


def fixed(x: float, digits: int = 4) -> str:
    """``x`` with ``digits`` decimals; a value that rounds to zero prints ``0.0000``,
    never ``-0.0000`` (a damping ratio of -3e-7 is the eigen-solver's rounding).

    >>> fixed(-3e-7), fixed(-0.01234, 3), fixed(2.0, 1)
    ('0.0000', '-0.012', '2.0')
    """
    return f"{round(float(x), digits) + 0.0:.{digits}f}"


def plural(n: int, word: str) -> str:
    """``1 support``, ``2 supports``.

    >>> plural(1, "support"), plural(3, "node")
    ('1 support', '3 nodes')
    """
    return f"{n} {word}" if n == 1 else f"{n} {word}s"
