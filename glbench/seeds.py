"""Random streams: every consumer of randomness in a trial draws from its own stream of
the trial's seed, so that adding draws to one (more noise samples, another randomised
quantity) leaves the others as they were, and no two share a sequence.

The streams: ``driver-noise`` (a motor driver's current noise), ``domain`` (the sensing
dataset's domain randomisation: friction, mass, placement, start pose, set force). Each
is a child stream of the seed; neither is the seed's own sequence.
"""

from __future__ import annotations

import zlib
from typing import Literal

import numpy as np

__all__ = ["STREAMS", "GaussianDraws", "Stream", "child_seed", "rng"]

Stream = Literal["driver-noise", "domain"]
STREAMS: tuple[Stream, ...] = ("driver-noise", "domain")


def child_seed(seed: int, stream: Stream) -> int:
    """The seed of ``stream`` under ``seed``: NumPy's ``SeedSequence`` of ``seed`` with the
    stream's CRC-32 as spawn key (63 bits), which neither another stream nor any seed's
    own sequence shares.
    """
    if stream not in STREAMS:
        raise ValueError(f"unknown random stream {stream!r} (known: {', '.join(STREAMS)})")
    sequence = np.random.SeedSequence(entropy=int(seed), spawn_key=(zlib.crc32(stream.encode()),))
    return int(sequence.generate_state(1, dtype=np.uint64)[0] >> np.uint64(1))


def rng(seed: int, stream: Stream) -> np.random.Generator:
    """A generator on ``stream`` of ``seed``."""
    return np.random.default_rng(child_seed(seed, stream))


class GaussianDraws:
    """Normal draws one at a time from ``generator``, fetched in blocks: ``draw(σ)`` is
    ``generator.normal(0.0, σ)`` to the bit, the same values in the same order (NumPy
    computes a normal as loc + scale × a standard normal, and a block of standard normals
    is those draws in sequence), without a call into NumPy per draw (about 2 µs).
    """

    BLOCK = 512

    def __init__(self, generator: np.random.Generator) -> None:
        self._generator = generator
        self._block: list[float] = []
        self._next = 0

    @property
    def generator(self) -> np.random.Generator:
        """The generator drawn from."""
        return self._generator

    def draw(self, sigma: float) -> float:
        """One draw of N(0, σ²)."""
        if self._next == len(self._block):
            self._block = self._generator.standard_normal(self.BLOCK).tolist()
            self._next = 0
        z = self._block[self._next]
        self._next += 1
        return 0.0 + sigma * z
