"""What every reader returns, and the choice of a channel by name or pattern."""

from __future__ import annotations

import dataclasses
import fnmatch
import re

import numpy as np

from ...errors import InputError

__all__ = ["Channel", "RawRecord", "pick_channel"]


@dataclasses.dataclass
class Channel:
    """One channel of a file: samples, rate (Hz, None when the file does not say)
    and unit text (None when the file does not say)."""

    name: str
    x: np.ndarray
    fs: float | None = None
    unit: str | None = None


@dataclasses.dataclass
class RawRecord:
    """The channels of a file and what it says of the shaft speed: for a channel,
    (rpm, the variable it came from)."""

    channels: dict[str, Channel]
    speed_rpm: dict[str, tuple[float, str]] = dataclasses.field(default_factory=dict)
    format: str = ""


def _matches(names: list[str], pattern: str) -> list[str]:
    if pattern in names:
        return [pattern]
    low = pattern.lower()
    hits = [n for n in names if n.lower() == low]
    if hits:
        return hits
    if any(c in pattern for c in "*?["):
        return [n for n in names if fnmatch.fnmatchcase(n.lower(), low)]
    return [n for n in names if low in n.lower()]


#: the channel taken when none is named and the file holds several, in this order:
#: a drive-end accelerometer (CWRU's ``X130_DE_time``), then any name saying acceleration
_DEFAULT = (re.compile(r"_de_time$"), re.compile(r"acc|accel|vib|_time$"))


def pick_channel(raw: RawRecord, channel: str | None, where: str, what: str = "--channel"):
    """The channel named (exactly, case-insensitively, by a glob pattern or as a part
    of its name: exactly one must match), or the one default channel, or one line."""
    names = list(raw.channels)
    if not names:
        raise InputError(f"{where} holds no signal channel of at least 64 samples")
    shown = ", ".join(names[:20]) + (" ..." if len(names) > 20 else "")
    if channel is not None:
        hits = _matches(names, channel)
        if not hits:
            raise InputError(f"{what} {channel!r} is invalid: {where} has no such channel "
                             f"(channels: {shown})")
        if len(hits) > 1:
            raise InputError(f"{what} {channel!r} is ambiguous: it matches "
                             f"{', '.join(hits)} in {where}; name one")
        return raw.channels[hits[0]]
    if len(names) == 1:
        return raw.channels[names[0]]
    for rule in _DEFAULT:
        hits = [n for n in names if rule.search(n.lower())]
        if hits:
            return raw.channels[hits[0]]
    raise InputError(f"{where} holds {len(names)} channels: name one with --channel "
                     f"(channels: {shown})")


def as_samples(a, name: str) -> np.ndarray | None:
    """A numeric vector (a row or column of a matrix too) of at least 64 samples as
    float, else None (not a channel)."""
    a = np.asarray(a)
    if a.dtype.kind not in "iuf" or a.size < 64:
        return None
    a = np.squeeze(a)
    if a.ndim != 1:
        return None
    return a.astype(float)
