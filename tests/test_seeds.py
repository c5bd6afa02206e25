"""Random streams (:mod:`glbench.seeds`): each consumer draws its own child stream of a
trial's seed."""

import numpy as np
import pytest

from glbench.driver import DriverCommand, MotorDriver
from glbench.mechanism import DEFAULT_PARAMS
from glbench.seeds import STREAMS, child_seed, rng


def test_each_stream_has_its_own_reproducible_seed():
    seeds = {s: child_seed(12345, s) for s in STREAMS}
    assert len(set(seeds.values())) == len(STREAMS)
    assert seeds == {s: child_seed(12345, s) for s in STREAMS}
    assert 12345 not in seeds.values()  # no stream is the trial seed's own sequence
    assert child_seed(12346, "domain") != seeds["domain"]
    assert all(0 <= v < 2**63 for v in seeds.values())
    with pytest.raises(ValueError, match="unknown random stream"):
        child_seed(1, "placement")  # type: ignore[arg-type]


def test_streams_of_one_seed_do_not_share_a_sequence():
    a = rng(7, "domain").uniform(size=1000)
    b = rng(7, "driver-noise").uniform(size=1000)
    assert abs(np.corrcoef(a, b)[0, 1]) < 0.1
    assert not np.array_equal(a, b)


def _noisy_currents(seed: int) -> list[float]:
    driver = MotorDriver(DEFAULT_PARAMS, seed=seed, noise=True)
    driver.apply(DriverCommand(speed_rpm=60.0, current_limit_a=2.0))
    out = []
    for _ in range(50):
        driver.step(5e-4, 100.0)
        out.append(driver.read().current_a)
    return out


def test_the_drivers_noise_and_the_domain_randomisation_do_not_share_a_stream():
    # the same trial seed gives the same noise, another other noise; the dataset's domain
    # randomisation of the same seed draws another sequence than the driver's noise
    assert _noisy_currents(3) == _noisy_currents(3)
    assert _noisy_currents(3) != _noisy_currents(4)
    driver = MotorDriver(DEFAULT_PARAMS, seed=3, noise=True)
    assert driver._noise_draws.generator.bit_generator.state == rng(3, "driver-noise").bit_generator.state
    assert driver._noise_draws.generator.bit_generator.state != rng(3, "domain").bit_generator.state


def test_block_draws_are_the_generators_normal_draws_to_the_bit():
    from glbench.seeds import GaussianDraws

    reference, blocks = rng(11, "driver-noise"), GaussianDraws(rng(11, "driver-noise"))
    sigmas = [0.03 + 0.001 * (i % 97) for i in range(3 * GaussianDraws.BLOCK + 5)]  # across block edges
    assert [blocks.draw(s) for s in sigmas] == [float(reference.normal(0.0, s)) for s in sigmas]
