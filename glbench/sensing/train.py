"""Training the MS-LSTM from a generated dataset (``glbench sensing train``): the LSTM on
the LSTM set's per-tick labels, then the compensation surface on the compensation set's
switches, and the figures of both — deterministic from the seed on one machine (one
thread, torch's deterministic algorithms, seeded batches).

Each sequence goes through the estimator's own feature code (:func:`batch_features`,
float for float what the streaming form gives); the labels are delayed as the encoder
is, so that the label of a filtered sample is that of the instant it describes. Every
tenth sequence of the LSTM set is held out of the gradient steps and scored.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import torch
from numpy.typing import NDArray

from glbench.errors import ParameterError
from glbench.mechanism import DEFAULT_PARAMS, GLRobotParams
from glbench.sensing.data import Dataset
from glbench.sensing.features import batch_features
from glbench.sensing.filters import CurrentPipeline
from glbench.sensing.lstm import FEATURES, PAPER_INPUTS, ModeLSTM
from glbench.sensing.ms import CurrentStatistics, ParallelPath
from glbench.sensing.switch import Compensation, SwitchDetector

__all__ = [
    "SequenceFeatures",
    "TrainConfig",
    "TrainResult",
    "detect",
    "evaluate_switches",
    "sequence_features",
    "summary",
    "switch_errors",
    "train",
]

VALIDATION_EVERY = 10


@dataclass(frozen=True)
class TrainConfig:
    """How to train.

    Attributes:
        hidden: LSTM units.
        epochs: passes over the training sequences.
        batch: sequences per gradient step.
        lr: Adam's learning rate.
        seed: seeds the weights and the batch order.
        inputs: the LSTM's features (default the paper's: current and its derivative).
        balance: weigh the parallel pinches (label 0 throughout) as much in total as the
            switching closings: the two look alike until tens of ms past the contact,
            and an unweighted loss learns the majority there.
        share_compensation: the compensation set's even-numbered sequences join the
            LSTM's training (its speeds then span the compensation's), the odd ones fit
            the compensation — for an LSTM that reads the motor speed, which must see
            the speeds it will meet; the paper trains its LSTM at 60 rpm only.
    """

    hidden: int = 16
    epochs: int = 12
    batch: int = 32
    lr: float = 1e-2
    seed: int = 0
    inputs: tuple[str, ...] = PAPER_INPUTS
    balance: bool = True
    share_compensation: bool = False

    def __post_init__(self) -> None:
        for name, lo in (("hidden", 1), ("epochs", 1), ("batch", 1)):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, int) or v < lo:
                raise ParameterError(name, f"must be an integer >= {lo}, got {v!r}")
        if not (math.isfinite(self.lr) and self.lr > 0.0):
            raise ParameterError("lr", f"must be a finite number > 0, got {self.lr!r}")
        if tuple(self.inputs) not in (PAPER_INPUTS, FEATURES):
            raise ParameterError("inputs", f"must be {PAPER_INPUTS} or {FEATURES}, got {self.inputs!r}")


@dataclass(frozen=True)
class SequenceFeatures:
    """One sequence ready for the LSTM: inputs ``(n, features)``, delayed labels, delayed
    time and encoder, its loss weight and its facts.
    """

    x: NDArray[np.float64]
    y: NDArray[np.float64]
    t: NDArray[np.float64]
    encoder_rad: NDArray[np.float64]
    facts: dict[str, Any]
    weight: float = 1.0


def sequence_features(
    data: Dataset, inputs: tuple[str, ...] = PAPER_INPUTS, balance: bool = False
) -> list[SequenceFeatures]:
    """Every sequence's features (``inputs``) and aligned labels; with ``balance``, the
    parallel sequences (no switch) weigh as much in total as the switching ones.
    """
    delay = CurrentPipeline().delay
    switching = sum(1 for f in data.sequences if f["true_switch_theta1_rad"] is not None)
    parallel = len(data.sequences) - switching
    out = []
    for i, facts in enumerate(data.sequences):
        s = data.sequence(i)
        f = batch_features(s["t"], s["current_a"], s["encoder_rad"])
        label = np.asarray(s["label"], dtype=float)
        y = label[np.maximum(np.arange(len(label)) - delay, 0)]
        x = np.stack([f[name] for name in inputs], axis=-1)
        weight = 1.0
        if balance and parallel and switching and facts["true_switch_theta1_rad"] is None:
            weight = switching / parallel
        out.append(SequenceFeatures(x, y, f["t"], f["encoder_rad"], facts, weight))
    return out


def _batches(
    seqs: list[SequenceFeatures], order: list[int], size: int
) -> list[tuple[torch.Tensor, torch.Tensor, torch.Tensor]]:
    out = []
    for k in range(0, len(order), size):
        chunk = [seqs[i] for i in order[k : k + size]]
        n = max(len(s.y) for s in chunk)
        x = torch.zeros(len(chunk), n, chunk[0].x.shape[1])
        y = torch.zeros(len(chunk), n)
        m = torch.zeros(len(chunk), n)
        for j, s in enumerate(chunk):
            x[j, : len(s.y)] = torch.from_numpy(s.x).float()
            y[j, : len(s.y)] = torch.from_numpy(s.y).float()
            m[j, : len(s.y)] = s.weight
        out.append((x, y, m))
    return out


def _accuracy(model: ModeLSTM, seqs: list[SequenceFeatures]) -> float:
    if not seqs:
        return math.nan
    right = total = 0
    with torch.no_grad():
        for x, y, m in _batches(seqs, list(range(len(seqs))), 64):
            pred = (model(x) > 0).float()
            inside = (m > 0).float()
            right += int(((pred == y).float() * inside).sum())
            total += int(inside.sum())
    return right / total


def detect(
    model: ModeLSTM,
    seq: SequenceFeatures,
    compensation: Compensation | None = None,
    params: GLRobotParams = DEFAULT_PARAMS,
) -> SwitchDetector:
    """Run the estimator's switch detector over one sequence (the NumPy streaming cell,
    as at run time).
    """
    start = seq.facts["start_theta1_rad"]
    detector = SwitchDetector(model.streamer(), ParallelPath(params, start), compensation, params)
    statistics, contact_t = CurrentStatistics(), None  # the MS surge, as the estimator sees it
    for k in range(len(seq.y)):
        t = float(seq.t[k])
        if contact_t is None and statistics.update(t, float(seq.x[k][0])):  # x[:, 0]: the filtered current
            contact_t = t
        detector.update(t, tuple(float(v) for v in seq.x[k]), float(seq.encoder_rad[k]), contact_t)
        if detector.switch is not None:
            break
    return detector


@dataclass
class TrainResult:
    """A trained model, its compensation and the figures."""

    model: ModeLSTM
    compensation: Compensation
    metrics: dict[str, Any] = field(default_factory=dict)


def switch_errors(
    model: ModeLSTM, seqs: list[SequenceFeatures], compensation: Compensation | None, params: GLRobotParams
) -> dict[str, Any]:
    """Detections over ``seqs``: per switching sequence the raw and compensated errors
    [rad], the misses, and the parallel sequences falsely called enveloping.
    """
    raw, comp, speeds, sizes, truth = [], [], [], [], []
    missed = false_switches = parallel = 0
    for s in seqs:
        det = detect(model, s, compensation, params)
        true = s.facts["true_switch_theta1_rad"]
        if true is None:
            parallel += 1
            false_switches += det.switch is not None
            continue
        if det.switch is None:
            missed += 1
            continue
        raw.append(det.switch.raw_theta1_rad - true)
        comp.append(det.switch.theta1_rad - true)
        speeds.append(det.switch.speed_rpm)
        sizes.append(det.switch.size_m)
        truth.append(true)
    return {
        "raw_error_rad": np.array(raw),
        "error_rad": np.array(comp),
        "speed_rpm": np.array(speeds),
        "size_m": np.array(sizes),
        "missed": missed,
        "parallel": parallel,
        "false_switches": false_switches,
    }


def summary(errors: dict[str, Any]) -> dict[str, Any]:
    """Mean |error| and max |error| [deg] of a :func:`switch_errors`, and the counts."""

    def stats(e: NDArray[np.float64]) -> dict[str, float | None]:
        if e.size == 0:
            return {"mean_abs_deg": None, "max_abs_deg": None, "mean_deg": None}
        d = np.degrees(e)
        return {
            "mean_abs_deg": float(np.mean(np.abs(d))),
            "max_abs_deg": float(np.max(np.abs(d))),
            "mean_deg": float(np.mean(d)),
        }

    return {
        "switches": int(errors["error_rad"].size),
        "missed": errors["missed"],
        "parallel": errors["parallel"],
        "false_switches": errors["false_switches"],
        "raw": stats(errors["raw_error_rad"]),
        "compensated": stats(errors["error_rad"]),
    }


def evaluate_switches(
    model: ModeLSTM, data: Dataset, compensation: Compensation | None, params: GLRobotParams = DEFAULT_PARAMS
) -> dict[str, Any]:
    """The switch figures (:func:`summary`) of ``model`` on ``data``: overall and per speed."""
    seqs = sequence_features(data, model.inputs)
    out: dict[str, Any] = {"all": summary(switch_errors(model, seqs, compensation, params))}
    for speed in sorted({s.facts["speed_rpm"] for s in seqs}):
        subset = [s for s in seqs if s.facts["speed_rpm"] == speed]
        out[f"{speed:g} rpm"] = summary(switch_errors(model, subset, compensation, params))
    return out


def train(
    lstm_set: Dataset,
    compensation_set: Dataset,
    config: TrainConfig = TrainConfig(),
    params: GLRobotParams = DEFAULT_PARAMS,
    log: Any = None,
) -> TrainResult:
    """Train the LSTM, fit the compensation, score both.

    Raises:
        ParameterError: for an LSTM set of fewer than two sequences.
    """
    if len(lstm_set) < 2:
        raise ParameterError("lstm set", f"needs >= 2 sequences, got {len(lstm_set)}")
    torch.set_num_threads(1)
    torch.use_deterministic_algorithms(True)
    torch.manual_seed(config.seed)
    seqs = sequence_features(lstm_set, config.inputs, config.balance)
    held = [s for i, s in enumerate(seqs) if i % VALIDATION_EVERY == VALIDATION_EVERY - 1]
    fit_on = [s for i, s in enumerate(seqs) if i % VALIDATION_EVERY != VALIDATION_EVERY - 1]
    comp_all = sequence_features(compensation_set, config.inputs)
    if config.share_compensation:
        fit_on += comp_all[0::2]
        comp_seqs = comp_all[1::2]
    else:
        comp_seqs = comp_all
    model = ModeLSTM(config.hidden, config.inputs)
    allx = np.concatenate([s.x for s in fit_on])
    model.input_mean.copy_(torch.from_numpy(allx.mean(axis=0)).float())
    model.input_std.copy_(torch.from_numpy(np.maximum(allx.std(axis=0), 1e-6)).float())
    optimiser = torch.optim.Adam(model.parameters(), lr=config.lr)
    loss_fn = torch.nn.BCEWithLogitsLoss(reduction="none")
    rng = np.random.default_rng(config.seed)
    losses = []
    for epoch in range(config.epochs):
        order = [int(i) for i in rng.permutation(len(fit_on))]
        total = 0.0
        for x, y, m in _batches(fit_on, order, config.batch):
            optimiser.zero_grad()
            loss = (loss_fn(model(x), y) * m).sum() / m.sum()
            loss.backward()
            torch.nn.utils.clip_grad_norm_(model.parameters(), 1.0)
            optimiser.step()
            total += float(loss.detach()) * float(m.sum())
        losses.append(total / sum(len(s.y) * s.weight for s in fit_on))
        if log is not None:
            log(f"epoch {epoch + 1}/{config.epochs}: loss {losses[-1]:.5f}")
    model.eval()
    raw = switch_errors(model, comp_seqs, None, params)
    fitted_on = int(raw["raw_error_rad"].size)
    # a model that sees no switch gets no compensation (its metrics show the misses)
    compensation = (
        Compensation.fit(raw["speed_rpm"], raw["size_m"], raw["raw_error_rad"]) if fitted_on else Compensation.none()
    )
    metrics = {
        "loss": losses,
        "compensation_fitted_on": fitted_on,
        "train_accuracy": _accuracy(model, fit_on),
        "validation_accuracy": _accuracy(model, held),
        "validation_switch": summary(switch_errors(model, held, compensation, params)),
        "compensation_switch": summary(switch_errors(model, comp_seqs, compensation, params)),
    }
    return TrainResult(model, compensation, metrics)
