"""The protocols: what each experiment sets up, what drives the gripper in each phase,
when a phase ends and what is observed — all run on one control loop
(:class:`glbench.trials.loop.ControlLoop`).

``trials`` joins a rig (``glbench.sim``), an estimator (``glbench.sensing``) and a
controller (``glbench.control``), and reads ground truth for scoring; ``glbench.bench``
builds tasks and reports on it. Modules: :mod:`~glbench.trials.squeeze` (the force
sensor), :mod:`~glbench.trials.pull` (pull-outs, the enveloping set-up),
:mod:`~glbench.trials.ring` (the elastic ring), :mod:`~glbench.trials.pick`
(pick-and-lift with the arm).
"""

from glbench.trials.loop import ControlLoop

__all__ = ["ControlLoop"]
