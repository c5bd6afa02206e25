"""Pick an object of the set with GL-Robot on the UR5 and print, every few control ticks,
each phalanx's normal force (ground truth), the motor current and the estimator's force.

    .venv/bin/python examples/pick_and_print.py [OBJECT] [--every N] [--controller force-feedback]
"""

from __future__ import annotations

import argparse

from glbench.trials.pick import PickTick, run_pick


def main() -> None:
    """Run the pick and print its ticks, then the result."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("object", nargs="?", default="tennis_ball", help="an object (`glbench list objects`)")
    parser.add_argument("--every", type=int, default=200, help="print every N control ticks (default 200)")
    parser.add_argument("--controller", choices=("current-limit", "force-feedback"), default="force-feedback")
    args = parser.parse_args()
    ticks = 0

    def show(tick: PickTick) -> None:
        nonlocal ticks
        ticks += 1
        if ticks % args.every:
            return
        forces = "  ".join(
            f"{finger}: " + " ".join(f"{c.normal_n:6.1f}" for c in tick.truth.contacts[finger].values())
            for finger in tick.truth.contacts
        )
        estimate = "     —" if tick.estimate is None else f"{tick.estimate.force_n:6.1f}"
        print(f"t {tick.reading.t:6.3f} s  I {tick.reading.current_a:5.2f} A  estimate {estimate} N  "
              f"phalanges (prox int dist) [N] {forces}")  # fmt: skip

    result = run_pick(args.object, controller=args.controller, observe=show)
    print(f"{result.name}: {result.outcome}, lifted {result.lifted_m * 1e3:.1f} mm, peak squeeze "
          f"{result.peak_squeeze_n:.1f} N, hold squeeze {result.hold_squeeze_n:.1f} N, mode {result.mode}")  # fmt: skip


if __name__ == "__main__":
    main()
