"""The LSTM of the MS-LSTM estimator (section III-C, Fig. 7): per time step, the filtered
current and its first derivative in, the grasp mode out — parallel (0) or enveloping
(1), as a logit. Small enough for a 1 kHz loop on one core, and streamed: :meth:`step`
carries the hidden state from tick to tick, so a tick costs one cell update, not a
re-run of the window; it gives the same logits as :meth:`forward` over the whole
sequence (a test checks it). For the control loop, :meth:`ModeLSTM.streamer` copies the
weights into :class:`LSTMStreamer`, the same cell in NumPy (float64): a torch call per
tick costs ~130 µs of overhead for a 16-unit cell, the NumPy cell a few µs.

The inputs are standardised with the training set's means and spreads, which are part
of the model (buffers saved with its state dict).
"""

from __future__ import annotations

import numpy as np
import torch
from numpy.typing import NDArray
from torch import nn

__all__ = ["LSTMStreamer", "ModeLSTM"]


PAPER_INPUTS = ("current_a", "derivative_a_s")
"""The paper's inputs: the filtered current [A] and its first derivative [A/s]."""
FEATURES = (*PAPER_INPUTS, "speed_rad_s")
"""Every feature the estimator computes; ``speed_rad_s`` is the motor speed from the
delayed encoder (:mod:`glbench.sensing.features`)."""


class ModeLSTM(nn.Module):
    """A one-layer LSTM and a linear read-out.

    Args:
        hidden: hidden units.
        inputs: the features it reads, a prefix of :data:`FEATURES` (default the paper's two).
    """

    def __init__(self, hidden: int = 16, inputs: tuple[str, ...] = PAPER_INPUTS) -> None:
        super().__init__()
        if tuple(inputs) != FEATURES[: len(inputs)] or len(inputs) < 2:
            raise ValueError(f"inputs must be {PAPER_INPUTS} or {FEATURES}, got {inputs!r}")
        self.hidden = hidden
        self.inputs = tuple(inputs)
        n = len(self.inputs)
        self.lstm = nn.LSTM(n, hidden, batch_first=True)
        self.head = nn.Linear(hidden, 1)
        self.input_mean: torch.Tensor
        self.input_std: torch.Tensor
        self.register_buffer("input_mean", torch.zeros(n))
        self.register_buffer("input_std", torch.ones(n))

    def _scale(self, x: torch.Tensor) -> torch.Tensor:
        return (x - self.input_mean) / self.input_std

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        """Logits [batch, time] for inputs [batch, time, features]."""
        out, _ = self.lstm(self._scale(x))
        return self.head(out).squeeze(-1)

    def streamer(self) -> LSTMStreamer:
        """The NumPy streaming form of this model (for the control loop)."""
        return LSTMStreamer(self)

    def step(
        self, x: torch.Tensor, state: tuple[torch.Tensor, torch.Tensor] | None
    ) -> tuple[torch.Tensor, tuple[torch.Tensor, torch.Tensor]]:
        """One tick: the logit [batch] for inputs [batch, features], and the new state."""
        out, new_state = self.lstm(self._scale(x).unsqueeze(1), state)
        return self.head(out[:, 0]).squeeze(-1), new_state


def _sigmoid(x: NDArray[np.float64]) -> NDArray[np.float64]:
    return np.asarray(1.0 / (1.0 + np.exp(-x)))


class LSTMStreamer:
    """One-sample-at-a-time inference of a :class:`ModeLSTM` in NumPy, carrying (h, c).

    Args:
        model: the trained model (its weights are copied).
    """

    def __init__(self, model: ModeLSTM) -> None:
        sd = {k: v.detach().double().numpy().copy() for k, v in model.state_dict().items()}
        self.w_ih, self.w_hh = sd["lstm.weight_ih_l0"], sd["lstm.weight_hh_l0"]
        self.bias = sd["lstm.bias_ih_l0"] + sd["lstm.bias_hh_l0"]
        self.w_out, self.b_out = sd["head.weight"][0], float(sd["head.bias"][0])
        self.mean, self.std = sd["input_mean"], sd["input_std"]
        self.hidden = model.hidden
        self.reset()

    def reset(self) -> None:
        """Start a new sequence."""
        self.h = np.zeros(self.hidden)
        self.c = np.zeros(self.hidden)

    def step(self, *features: float) -> float:
        """One tick's logit from the model's features in order (PyTorch's gate order:
        input, forget, cell, output).
        """
        x = (np.array(features) - self.mean) / self.std
        z = self.w_ih @ x + self.w_hh @ self.h + self.bias
        n = self.hidden
        gates = _sigmoid(z)  # elementwise: the input, forget and output gates' slices of it
        i, f, g, o = gates[:n], gates[n : 2 * n], np.tanh(z[2 * n : 3 * n]), gates[3 * n :]
        self.c = f * self.c + i * g
        self.h = o * np.tanh(self.c)
        return float(self.w_out @ self.h + self.b_out)
