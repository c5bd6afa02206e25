"""Estimator speed per control tick on one core: the current pipeline (median → mean →
delay), the ``ms`` estimator, the whole ``ms-lstm`` estimator (the shipped model) on a
closing that switches — mean tick, and the one tick at the switch that tabulates the
enveloping statics — and the mode LSTM in its streaming form against re-running it over
a window each tick.

Run: ``.venv/bin/python benchmarks/estimator_speed.py``
"""

from __future__ import annotations

import math
import time

import torch

from glbench.driver import DriverReading
from glbench.sensing.base import GraspSetup
from glbench.sensing.filters import CurrentPipeline
from glbench.sensing.lstm import ModeLSTM
from glbench.sensing.ms import MSEstimator
from glbench.sensing.ms_lstm import MSLSTMEstimator

TICKS = 5000
"""2.5 s of 0.5 ms ticks."""
WINDOW = 200
"""The window a non-streaming LSTM would re-run each tick (100 ms at 0.5 ms)."""


def _readings(n: int) -> list[DriverReading]:
    return [
        DriverReading(t=i * 5e-4, current_a=0.3 + 0.01 * math.sin(i), encoder_rad=0.01 * i, velocity_rad_s=20.0)
        for i in range(n)
    ]


def _closing(n: int) -> list[DriverReading]:
    """A closing at 60 rpm whose current surges at 1.2 s and levels at 1.15 A — the shape
    of a switch onto a held cylinder (measured in the simulator)."""
    out = []
    for i in range(n):
        t = i * 5e-4
        rise = min(max((t - 1.2) / 0.06, 0.0), 1.0)
        current = round(0.25 + 0.9 * rise + 0.02 * math.sin(37.0 * i), 2)
        out.append(DriverReading(t=t, current_a=current, encoder_rad=6.2832 * t, velocity_rad_s=6.2832))
    return out


def _per_tick_us(fn, n: int) -> float:  # type: ignore[no-untyped-def]
    t0 = time.perf_counter()
    for i in range(n):
        fn(i)
    return (time.perf_counter() - t0) / n * 1e6


def main() -> None:
    torch.set_num_threads(1)
    readings = _readings(TICKS)
    pipeline = CurrentPipeline()
    print(f"current pipeline          {_per_tick_us(lambda i: pipeline.update(readings[i]), TICKS):8.1f} µs/tick")
    ms = MSEstimator(GraspSetup(0.1, math.radians(30.0)))
    print(f"ms estimator              {_per_tick_us(lambda i: ms.update(readings[i]), TICKS):8.1f} µs/tick")
    closing = _closing(TICKS)
    est = MSLSTMEstimator(GraspSetup(0.1, math.radians(37.0)))
    ticks = []
    for r in closing:
        t0 = time.perf_counter()
        est.update(r)
        ticks.append(time.perf_counter() - t0)
    switch = est.detector.switch
    at = f"switch at {switch.t:.3f} s" if switch is not None else "no switch"
    rest = sorted(ticks)[:-1]
    print(f"ms-lstm estimator         {sum(rest) / len(rest) * 1e6:8.1f} µs/tick (mean; {at})")
    print(f"ms-lstm, slowest tick     {max(ticks) * 1e6:8.1f} µs (the switch: the statics table)")
    model = ModeLSTM().eval()
    x = torch.randn(1, TICKS, 2)
    state: list[tuple[torch.Tensor, torch.Tensor] | None] = [None]

    def stream(i: int) -> None:
        _, state[0] = model.step(x[:, i], state[0])

    streamer = model.streamer()
    xs = x[0].tolist()
    print(f"LSTM, NumPy streaming     {_per_tick_us(lambda i: streamer.step(*xs[i]), TICKS):8.1f} µs/tick")
    with torch.inference_mode():
        print(f"LSTM, torch streaming     {_per_tick_us(stream, TICKS):8.1f} µs/tick")
        n = 500
        print(f"LSTM, {WINDOW}-step window    {_per_tick_us(lambda i: model(x[:, i : i + WINDOW]), n):8.1f} µs/tick")


if __name__ == "__main__":
    main()
