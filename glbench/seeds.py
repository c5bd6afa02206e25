"""Random streams: every consumer of randomness in a trial draws from its own stream of
the trial's seed, so that adding draws to one (more noise samples, another randomised
quantity) leaves the others as they were, and no two share a sequence.

The streams: ``driver-noise`` (a motor driver's current noise: the trial's seed itself,
the stream every trial has), ``domain`` (the sensing dataset's domain randomisation:
friction, mass, placement, start pose, set force — a child stream of the seed).
"""

from __future__ import annotations

import zlib
from typing import Literal

import numpy as np

__all__ = ["STREAMS", "Stream", "child_seed", "rng"]

Stream = Literal["driver-noise", "domain"]
STREAMS: tuple[Stream, ...] = ("driver-noise", "domain")


def child_seed(seed: int, stream: Stream) -> int:
    """The seed of ``stream`` under ``seed``: ``seed`` itself for ``driver-noise``; for
    every other stream NumPy's ``SeedSequence`` of ``seed`` with the stream's CRC-32 as
    spawn key (63 bits), which no trial seed's own sequence shares.
    """
    if stream not in STREAMS:
        raise ValueError(f"unknown random stream {stream!r} (known: {', '.join(STREAMS)})")
    if stream == "driver-noise":
        return int(seed)
    sequence = np.random.SeedSequence(entropy=int(seed), spawn_key=(zlib.crc32(stream.encode()),))
    return int(sequence.generate_state(1, dtype=np.uint64)[0] >> np.uint64(1))


def rng(seed: int, stream: Stream) -> np.random.Generator:
    """A generator on ``stream`` of ``seed``."""
    return np.random.default_rng(child_seed(seed, stream))
