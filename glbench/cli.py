"""The ``glbench`` command line.

Every error the library raises on bad input is a :class:`~glbench.errors.GLBenchError`;
the CLI prints it as one line on stderr and exits with status 2, writing nothing.
"""

from __future__ import annotations

import argparse
import math
import os
import sys
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any, NoReturn

from glbench import __version__
from glbench.errors import GLBenchError, ParameterError

__all__ = ["main"]

EXIT_BAD_INPUT = 2
EXIT_INTERRUPTED = 130
"""128 + SIGINT: a command stopped by Ctrl-C."""
EXIT_CLOSED_PIPE = 141
"""128 + SIGPIPE: what a Unix tool whose reader closed the pipe exits with."""


def _cmd_mechanism(args: argparse.Namespace) -> int:
    _output("--json", args.json)
    from glbench.io import dumps_json, write_atomic
    from glbench.mechanism import DEFAULT_PARAMS
    from glbench.mechanism.envelope import design_report, envelope_failures

    report = design_report(DEFAULT_PARAMS)
    failures = envelope_failures(report)
    print(_format_design(report, failures))
    if args.json:
        payload = {
            "glbench_version": __version__,
            "params": DEFAULT_PARAMS.to_dict(),
            "report": report.to_dict(),
            "envelope_failures": failures,
        }
        write_atomic(args.json, dumps_json(payload))
        print(f"wrote {args.json}")
    return 1 if failures else 0


def _format_design(report: object, failures: list[str]) -> str:
    from glbench.mechanism.envelope import SET_FORCES_N, DesignReport

    assert isinstance(report, DesignReport)
    r = report
    lines = [
        "GL-Robot design envelope (model: glbench.mechanism)",
        f"  coin {r.coin_thickness_m * 1e3:.2f} mm: pads close to {r.min_parallel_gap_m * 1e3:.2f} mm; "
        f"pinched at θ1 = {r.coin_theta1_deg:.2f}° in case {r.coin_case} (parallel), "
        f"stop margin {r.coin_stop_margin_nm:.2f} N·m",
        f"  maximum opening {r.max_opening_m * 1e3:.1f} mm (θ1 = {r.theta1_range_deg[0]:.0f}°)",
        f"  cube {r.cube_side_m * 1e3:.0f} mm (bottom at z = {r.cube_bottom_z_m * 1e3:.1f} mm): {r.cube_mode}, "
        f"case {r.cube_case}, switch at θ1 = {r.cube_switch_theta1_deg:.1f}°, contacts {', '.join(r.cube_contacts)}, "
        f"min force {r.cube_min_force_n:.1f} N at τa = 20 N·m",
        f"  largest enveloped cube {r.largest_enveloped_cube_m * 1e3:.1f} mm",
        f"  joints θ1 {r.theta1_range_deg[0]:.0f}°–{r.theta1_range_deg[1]:.0f}°, θ2 {r.theta2_range_deg[0]:.0f}°–"
        f"{r.theta2_range_deg[1]:.0f}°; parallel mode for θ1 {r.parallel_theta1_range_deg[0]:.0f}°–"
        f"{r.parallel_theta1_range_deg[1]:.0f}° "
        f"(free-closing stop margin {r.free_closing_min_stop_reaction_nm:.2f} N·m)",
        f"  crank travel {r.crank_travel_deg[0]:.1f}°–{r.crank_travel_deg[1]:.1f}°, nut travel "
        f"{r.nut_travel_m * 1e3:.1f} mm, lead screw η = {r.lead_screw_efficiency:.3f} "
        f"({'back-drivable' if r.lead_screw_back_drivable else 'not back-drivable'})",
        f"  maximum output torque {r.max_output_torque_nm:.2f} N·m per finger at the nominal motor torque",
        "  distal-midpoint normal force (parallel pinch, k3 = L3/2):",
        "    θ1 [deg]  τa avail [N·m]  F nominal [N]  F peak [N]  "
        + "  ".join(f"τa for {f:.0f} N [N·m]" for f in SET_FORCES_N),
    ]
    for p in r.poses:
        lines.append(
            f"    {p.theta1_deg:8.0f}  {p.tau_a_available_nm:14.2f}  {p.force_nominal_n:13.1f}  "
            f"{p.force_peak_n:10.1f}  " + "  ".join(f"{t:19.2f}" for t in p.tau_a_for_set_forces_nm)
        )
    lines.append(
        f"  largest normal force at the nominal torque {r.max_normal_force_nominal_n:.0f} N (θ1 = "
        f"{r.max_normal_force_theta1_deg:.0f}°)"
    )
    lines.append("  transmission angles on the parallel path [deg] (min–max):")
    for name, lo in r.transmission_angle_min_deg.items():
        lines.append(f"    {name:15s} {lo:5.1f}–{r.transmission_angle_max_deg[name]:5.1f}")
    if failures:
        lines.append("ENVELOPE NOT MET:")
        lines.extend(f"  - {f}" for f in failures)
    else:
        lines.append("envelope: all requirements met")
    return "\n".join(lines)


def _cmd_assets(args: argparse.Namespace) -> int:
    from glbench.description.gl_robot import ASSET_DIR, generate_assets, stale_assets

    if args.check:
        stale = stale_assets()
        for path in stale:
            print(f"stale: {path}")
        return 1 if stale else 0
    for path in generate_assets(ASSET_DIR):
        print(f"wrote {path}")
    return 0


def _cmd_objects(args: argparse.Namespace) -> int:
    from pathlib import Path

    from glbench.io import write_atomic
    from glbench.objects.registry import OBJECTS_DIR, generate_objects, object_set, stale_objects
    from glbench.sim.objects import render_calibrations

    if args.check:
        stale = stale_objects()
        stale += [
            Path(p)
            for p, d in render_calibrations(object_set()).items()
            if not Path(p).is_file() or Path(p).read_bytes() != d
        ]
        for path in stale:
            print(f"stale: {path}")
        return 1 if stale else 0
    if args.list:
        objs = object_set()
        for name in objs.names():
            spec = objs.spec(name)
            size = " x ".join(f"{x * 1e3:.1f}" for x in spec.size_m)
            print(f"{name:26s} {spec.category:9s} {spec.mass_kg * 1e3:9.1f} g  {size} mm")
        return 0
    paths = generate_objects(OBJECTS_DIR)
    for cal, data in render_calibrations(object_set()).items():  # after the URDFs they load
        write_atomic(cal, data)
        paths.append(Path(cal))
    print(f"wrote {len(paths)} files under {OBJECTS_DIR}")
    return 0


def _cmd_demo(args: argparse.Namespace) -> int:
    from glbench.demo import check_demo_options, run_demo

    options = ("arm", "speed_rpm", "current_limit_a", "hold_s", "close_limit_s", "seed", "fidelity")
    check_demo_options(lambda field: f"--{field.replace('_', '-')}", **{o: getattr(args, o) for o in options})
    _output("--video", args.video)  # its format is checked by run_demo, before any work
    r = run_demo(
        arm=args.arm,
        speed_rpm=args.speed_rpm,
        current_limit_a=args.current_limit_a,
        hold_s=args.hold_s,
        seed=args.seed,
        fidelity=args.fidelity,
        close_limit_s=args.close_limit_s,
        video=args.video,
        gui=args.gui,
    )
    print(f"pick-and-lift demo: {args.arm} + GL-Robot (fidelity {args.fidelity}), cylinder r = 30 mm, 0.3 kg")
    if r.close_stop == "stalled":
        why = f"the driver stalled at its {args.current_limit_a:.1f} A limit after {r.close_s:.1f} s: the fingers hold"
    else:
        why = (
            f"its {args.close_limit_s:.1f} s limit passed before the driver stalled: the fingers had not arrived "
            "(a longer --close-limit-s, or a higher --speed-rpm)"
        )
    print(f"  closed at {args.speed_rpm:.0f} rpm until {why}")
    print(f"  lifted 150 mm; held {args.hold_s:.1f} s")
    print(f"  object stayed: {'yes' if r.object_stayed else 'NO'} (lifted {r.lifted_m * 1e3:.1f} mm)")
    print(f"  grasp mode (ground truth): {r.mode}")
    for finger, phalanges in r.phalanx_normal_n.items():
        forces = ", ".join(f"{p} {f:.1f} N" for p, f in phalanges.items())
        print(f"  {'right' if finger == 'r' else 'left'} finger normal forces: {forces}")
    print(f"  total normal force {r.total_normal_n:.1f} N")
    print(
        f"  grip force: estimated {r.estimated_force_n:.1f} N by ms-lstm (watching the driver, not driving the close), "
        f"true {r.true_grip_n:.1f} N (mean of the fingers)"
    )
    print(
        f"  driver current: free closing {r.current_free_mean_a:.2f} ± {r.current_free_std_a:.2f} A, "
        f"in contact {r.current_hold_mean_a:.2f} ± {r.current_hold_std_a:.2f} A"
    )
    print(f"  simulated {r.simulated_s:.1f} s")
    if r.video is not None:
        print(f"wrote {r.video} ({r.frames} frames, {r.video.stat().st_size / 1e3:.0f} kB)")
    return 0 if r.object_stayed else 1


def _cmd_validate(args: argparse.Namespace) -> int:
    _output("--json", args.json)
    from glbench.io import dumps_json, write_atomic
    from glbench.sim.agreement import ENVELOPING_CASES, validation_report

    if args.quick:
        report: dict[str, Any] = validation_report(
            poses_deg=(50.0,), forces_n=(125.0,), enveloping_cases=ENVELOPING_CASES[:1], convergence=False
        )
    else:
        report = validation_report(convergence=not args.no_convergence)
    print("model against physics, fidelity linkage (frictionless posts at the distal midpoints, Eq. 34 fed the")
    print("measured joint angles, contact arms and nut force; both fingers, averaged over 0.5 s):")
    print("  θ1 [deg]  set [N]  sim r [N]  sim l [N]  model [N]  total err  worst finger  drift [mm]  swing [N]")
    for r in report["frictionless_pinch"]:
        sim = r["sim_force_n"]
        print(
            f"  {r['theta1_deg']:8.0f}  {r['set_force_n']:7.0f}  {sim['r']:9.1f}  {sim['l']:9.1f}  "
            f"{r['model_force_n']:9.1f}  {100 * r['total_error']:+8.2f}%  {100 * r['worst_finger_error']:11.2f}%  "
            f"{1e3 * r['max_loop_drift_m']:9.3f}  {max(r['sim_force_swing_n'].values()):9.1f}"
        )
    print("  (swing: the distal's contact force's standard deviation from step to step over the hold)")
    print("  enveloping grasps (posts at phalanx midpoints; the model with its engaged stops):")
    for g in report["enveloping"]:
        sim = g["sim_force_n"]["r"]
        print(
            f"    target {tuple(round(x) for x in g['theta_target_deg'])} deg, posts on {g['phalanges']}: "
            f"sim {tuple(round(x, 1) for x in sim)} N, model {tuple(round(x, 1) for x in g['model_force_n'])} N, "
            f"paper's deletion {tuple(round(x, 1) for x in g['paper_deletion_n'])} N; "
            f"total {100 * g['total_error']:+.2f}%, worst phalanx {100 * g['worst_phalanx_error']:.2f}%"
        )
    friction, swing = 100 * report["with_friction_max_total_error"], report["with_friction_max_swing_n"]
    print(f"  with friction μ = 0.5 on the posts: largest total difference {friction:.2f}%, swing {swing:.1f} N")
    fk = ", ".join(f"{a} {v:.2e} m" for a, v in report["fk_pinocchio_vs_pybullet_max_m"].items())
    print(f"  Pinocchio against PyBullet, 200 random arm configurations: {fk}")
    print(
        "  linkage against transmission (same pinches): θ1, set → total force each, difference, largest joint gap, "
        "swing each"
    )
    for c in report["linkage_vs_transmission"]:
        print(
            f"    {c['theta1_deg']:4.0f}° {c['set_force_n']:5.0f} N: {c['linkage_total_n']:7.1f} / "
            f"{c['transmission_total_n']:7.1f} N  {100 * c['total_difference']:+6.2f}%  "
            f"{c['max_joint_difference_deg']:.3f}°  {c['linkage_swing_n']:.1f} / {c['transmission_swing_n']:.1f} N"
        )
    if "convergence_50deg_125N" in report:
        print("  convergence study (θ1 = 50°, 125 N): setting → sim force, error against the model, loop drift")
        for name, v in report["convergence_50deg_125N"].items():
            err, drift = 100 * v["total_error"], 1e3 * v["max_loop_drift_m"]
            print(f"    {name:16s} {v['sim_force_n']:7.1f} N  {err:+6.2f}%  {drift:.3f} mm")
    if args.json:
        write_atomic(args.json, dumps_json(report))
        print(f"wrote {args.json}")
    return 0


def _cmd_run(args: argparse.Namespace) -> int:
    from glbench.bench.report import load_report
    from glbench.bench.runner import RunInterrupted, expand, run_suite
    from glbench.bench.spec import resolve

    if args.address is not None and args.backend != "ray":
        raise ParameterError("--address", "names a Ray cluster: give it with --backend ray")
    _output("--out", args.out, folder=True)
    from glbench.bench.runner import VIDEOS_DIR

    videos = None if args.video is None else Path(args.video or Path(args.out) / VIDEOS_DIR)
    if videos is not None:
        _output("--video", str(videos), folder=True)
    suite = resolve(args.name)
    if args.entries is not None:
        import dataclasses

        from glbench.bench.spec import parse_entries

        names = [e.strip() for e in args.entries.split(",")]
        if not all(names):
            raise ParameterError("--entries", f"needs entry names separated by commas, got {args.entries!r}")
        suite = dataclasses.replace(suite, entries=parse_entries("--entries", names, "entry"))
    trials = expand(suite, args.seed, args.fidelity)
    if args.model is not None:  # a bad model file is refused before the run says anything
        from glbench.sensing.ms_lstm import load_model

        load_model(args.model)
    print(
        f"{suite.name}: {len(suite.tasks)} task(s) × {len(suite.entry_names)} entries, {len(trials)} trials, "
        f"seed {args.seed}, {args.fidelity} fidelity"
    )
    try:
        path = run_suite(
            suite,
            args.out,
            seed=args.seed,
            workers=args.workers,
            fidelity=args.fidelity,
            backend_name=args.backend,
            address=args.address,
            model=args.model,
            traces=args.traces,
            video_dir=videos,
        )
    except RunInterrupted as stop:
        print(
            f"glbench: interrupted: {stop.kept} of {stop.total} trials are kept in {stop.log_path}; "
            "the same command resumes the run",
            file=sys.stderr,
        )
        return EXIT_INTERRUPTED
    report = load_report(path)
    for agg in report["aggregates"]:
        figs = ", ".join(
            f"{k} {v['mean']:.4g}±{v['std']:.2g}" for k, v in agg["figures"].items() if k.endswith(("_n", "_m"))
        )
        outcomes = ", ".join(f"{k} {v}" for k, v in agg["outcomes"].items())
        point = ", ".join(f"{k}={v}" for k, v in agg["point"].items())
        print(f"  {agg['task']} {agg['entry']} [{point}]: {outcomes}; {figs}")
    print(f"wrote {path} ({report['wall_s']:.1f} s)")
    if getattr(args, "leaderboard", False):
        from glbench.bench.leaderboard import write_leaderboard

        for p in write_leaderboard([path], path.parent):
            print(f"wrote {p}")
        _write_page(str(path.parent), None, traces=True)
    return 0


def _write_page(results: str, out: str | None, *, traces: bool) -> None:
    import time

    from glbench.report import write_html_report

    print("drawing the HTML report" + (" (and closing Fig. 6's two grasps)" if traces else ""), flush=True)
    start = time.perf_counter()
    page = write_html_report(results, out, traces=traces)
    print(f"wrote {page} ({page.stat().st_size / 1e3:.0f} kB, {time.perf_counter() - start:.1f} s)")


def _cmd_report(args: argparse.Namespace) -> int:
    from glbench.report.html import report_path

    _output("--out", args.out, folder=True)
    report_path(args.results)  # refused before any work
    _write_page(args.results, args.out, traces=not args.no_traces)
    return 0


def _cmd_bench(args: argparse.Namespace) -> int:
    args.name = args.suite
    args.leaderboard = True
    return _cmd_run(args)


def _cmd_leaderboard(args: argparse.Namespace) -> int:
    _output("--out", args.out, folder=True)
    from pathlib import Path

    from glbench.bench.leaderboard import write_leaderboard

    paths = write_leaderboard(args.reports, args.out or Path(args.reports[0]).parent)
    print(paths[1].read_text())
    for p in paths:
        print(f"wrote {p}")
    return 0


def _cmd_calibrate(args: argparse.Namespace) -> int:
    import json

    from glbench.bench.calibration import CALIBRATION_PATH, calibrate_all
    from glbench.io import dumps_json, write_atomic

    fresh = calibrate_all()
    for name, line in fresh["grippers"].items():
        print(
            f"{name:20s} F = {line['gain_n_per_a']:.3f} N/A × i + {line['offset_n']:.3f} N "
            f"(at {line['reference_gap_m'] * 1e3:.1f} mm; rms residual {line['rms_residual_n']:.3f} N)"
        )
    if args.check:
        try:
            shipped = json.loads(CALIBRATION_PATH.read_text())
        except (OSError, json.JSONDecodeError):
            shipped = None
        same = shipped == json.loads(dumps_json(fresh))
        print(f"{CALIBRATION_PATH}: {'up to date' if same else 'stale'}")
        return 0 if same else 1
    write_atomic(CALIBRATION_PATH, dumps_json(fresh))
    print(f"wrote {CALIBRATION_PATH}")
    return 0


def _cmd_sensing_dataset(args: argparse.Namespace) -> int:
    _output("--out", args.out)
    import time
    from pathlib import Path

    from glbench.bench.dataset import BLOCK_SPEEDS_RPM, PINCHES, generate, plan_sequences
    from glbench.objects.family import FAMILY_DEG, HELD_OUT_DEG

    angles = FAMILY_DEG if args.family == "family" else HELD_OUT_DEG
    objects = [f"cylinder_switch_{a}deg" for a in angles]
    default_speeds = {"lstm": [60.0], "compensation": [50.0, 60.0, 70.0, 80.0], "test": [55.0, 65.0, 75.0]}
    speeds = args.speeds_rpm or default_speeds[args.set]
    per_object = args.per_object or {"lstm": 75, "compensation": 25, "test": 10}[args.set]
    plan = plan_sequences(objects, speeds, per_object, args.seed)
    blocks = args.blocks if args.blocks is not None else {"lstm": 400, "compensation": 0, "test": 40}[args.set]
    if blocks:
        block_speeds = list(BLOCK_SPEEDS_RPM) if args.set == "lstm" and not args.speeds_rpm else speeds
        per = max(1, blocks // (len(PINCHES) * len(block_speeds)))
        plan += plan_sequences(list(PINCHES), block_speeds, per, args.seed + 1)
    print(f"{len(plan)} sequences: {len(objects)} cylinders ({args.family}) x {speeds} rpm x {per_object}", end="")
    print(f", {blocks} blocks")
    start = time.perf_counter()
    meta = {
        "set": args.set, "family": args.family, "speeds_rpm": speeds, "per_object": per_object,
        "blocks": blocks, "seed": args.seed,
    }  # fmt: skip
    data = generate(plan, workers=args.workers, meta=meta, log=lambda m: print(m, flush=True))
    wall = time.perf_counter() - start
    out = Path(args.out)
    data.save(out)
    ticks = int(data.arrays["offsets"][-1])
    missed = sum(1 for s in data.sequences if s["object"] not in PINCHES and s["true_switch_theta1_rad"] is None)
    print(f"wrote {out}: {len(data)} sequences, {ticks} ticks, {missed} without a switch, sha256 {data.digest()}")
    print(f"generation wall time {wall:.1f} s ({wall / max(len(data), 1):.2f} s a sequence, {args.workers} worker(s))")
    return 0


def _cmd_sensing_train(args: argparse.Namespace) -> int:
    _output("--out", args.out)
    import json
    import time
    from pathlib import Path

    import numpy
    import torch

    from glbench.sensing.data import load_dataset
    from glbench.sensing.lstm import FEATURES, PAPER_INPUTS
    from glbench.sensing.ms_lstm import MSLSTMModel, save_model
    from glbench.sensing.train import TrainConfig, train

    inputs = PAPER_INPUTS if args.inputs == "paper" else FEATURES
    config = TrainConfig(
        hidden=args.hidden,
        epochs=args.epochs,
        batch=args.batch,
        lr=args.lr,
        seed=args.seed,
        inputs=inputs,
        share_compensation=args.share_compensation,
    )
    lstm_set = load_dataset(Path(args.lstm_set))
    compensation_set = load_dataset(Path(args.compensation_set))
    start = time.perf_counter()
    result = train(lstm_set, compensation_set, config, log=print)
    wall = time.perf_counter() - start
    meta = {
        "glbench": __version__,
        "torch": str(torch.__version__),
        "numpy": numpy.__version__,
        "config": {
            "hidden": config.hidden,
            "epochs": config.epochs,
            "batch": config.batch,
            "lr": config.lr,
            "inputs": list(config.inputs),
            "balance": config.balance,
            "share_compensation": config.share_compensation,
        },
        "seed": config.seed,
        "lstm_set_sha256": lstm_set.digest(),
        "lstm_set_sequences": len(lstm_set),
        "compensation_set_sha256": compensation_set.digest(),
        "compensation_set_sequences": len(compensation_set),
        "metrics": result.metrics,
    }
    out = Path(args.out)
    save_model(out, MSLSTMModel(result.model, result.compensation, meta))
    print(json.dumps({k: v for k, v in result.metrics.items() if k != "loss"}, indent=2))
    print(f"wrote {out}; training wall time {wall:.1f} s")
    return 0


def _cmd_sensing_evaluate(args: argparse.Namespace) -> int:
    import json
    from pathlib import Path

    from glbench.sensing.data import load_dataset
    from glbench.sensing.ms_lstm import DEFAULT_MODEL_PATH, load_model
    from glbench.sensing.train import evaluate_switches

    model = load_model(Path(args.model) if args.model else DEFAULT_MODEL_PATH)
    data = load_dataset(Path(args.dataset))
    print(json.dumps(evaluate_switches(model.lstm, data, model.compensation), indent=2))
    return 0


def _cmd_describe(args: argparse.Namespace) -> int:
    from glbench.bench.kinds import KINDS
    from glbench.bench.kinds.base import describe_params
    from glbench.bench.spec import load_task

    values = None
    if args.name in KINDS:
        kind = KINDS[args.name]
        print(f"kind {kind.name}")
    else:
        try:
            task = load_task(args.name)
        except GLBenchError:
            if args.name.endswith(".toml"):  # a spec file: what is wrong with it is the error
                raise
            raise ParameterError(
                "name", f"{args.name!r} is neither a task kind (`glbench list kinds`) nor a task (`glbench list tasks`)"
            ) from None
        kind, values = KINDS[task.kind], task.params
        print(f"task {task.name} v{task.version}, kind {kind.name}, {task.repeats} repeat(s): {task.description}")
    doc = (kind.__doc__ or "").strip().split("\n\n")[0]
    print(" ".join(line.strip() for line in doc.splitlines()))
    print()
    declared = getattr(kind, "PARAMS", None)
    if declared is None:
        print("(this kind declares no PARAMS)")
        return 0
    for line in describe_params(declared, values):
        print(line)
    return 0


def _cmd_list(args: argparse.Namespace) -> int:
    from glbench.bench.kinds import KINDS
    from glbench.bench.spec import load_task, suite_names, task_names

    if args.what == "tasks":
        for name in task_names():
            t = load_task(name)
            print(f"{name:24s} {t.kind:10s} v{t.version}  {t.description}")
    elif args.what == "suites":
        for name in suite_names():
            print(name)
    elif args.what == "kinds":
        for name in sorted(KINDS):
            kind = KINDS[name]
            print(f"{name:12s} {(kind.__doc__ or '').strip().splitlines()[0]}")
    elif args.what == "grippers":
        from glbench.grippers import gripper_names, gripper_spec

        for g in map(gripper_spec, gripper_names()):
            lo, hi = g.grip_force_range_n
            print(f"{g.name:20s} stroke {g.stroke_m * 1e3:5.1f} mm, {lo:g}-{hi:g} N  {g.description}")
    elif args.what == "estimators":
        from glbench.bench.entries import ESTIMATORS

        for name in ESTIMATORS.names():
            print(f"{name:16s} {ESTIMATORS.get(name).description}")
    elif args.what == "controllers":
        from glbench.bench.entries import CONTROLLERS

        for name in CONTROLLERS.names():
            print(f"{name:16s} {CONTROLLERS.get(name).description}")
    elif args.what == "arms":
        from glbench.robots.arms import ARMS

        for name in ARMS:
            arm = ARMS[name]
            print(f"{name:16s} {len(arm.joints)} joints, flange {arm.flange_link}, {arm.urdf}")
    elif args.what == "entries":
        from glbench.bench.entries import DEFAULT_ENTRIES

        for name in DEFAULT_ENTRIES:
            print(name)
    else:
        from glbench.objects import object_set

        objs = object_set()
        for name in objs.names():
            spec = objs.spec(name)
            print(f"{name:28s} {spec.category:9s} {spec.mass_kg * 1e3:9.1f} g")
    return 0


def _int_at_least(lowest: int) -> Callable[[str], int]:
    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"must be an integer >= {lowest}, got {text!r}") from None
        if value < lowest:
            raise argparse.ArgumentTypeError(f"must be an integer >= {lowest}, got {value}")
        return value

    return parse


_positive_int = _int_at_least(1)
_non_negative_int = _int_at_least(0)
"""Counts (workers, sequences, epochs) are ≥ 1; seeds and optional counts ≥ 0."""


def _positive_float(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be a number > 0, got {text!r}") from None
    if not (math.isfinite(value) and value > 0.0):
        raise argparse.ArgumentTypeError(f"must be a finite number > 0, got {text!r}")
    return value


def _output(option: str, path: str | None, *, folder: bool = False) -> None:
    """Refuse, before any work, an output ``path`` that cannot be written: one under a
    regular file, in a folder without write permission, or (for a ``folder``) a file, (for
    a file) a folder.

    Raises:
        ParameterError: naming ``option`` and the path.
    """
    if path is None:
        return
    target = Path(path)
    if target.exists():
        if folder and not target.is_dir():
            raise ParameterError(option, f"{target} is a file, not a folder")
        if not folder and target.is_dir():
            raise ParameterError(option, f"{target} is a folder, not a file")
        if not os.access(target if folder else target.parent, os.W_OK):
            raise ParameterError(option, f"{target} cannot be written (no permission)")
        return
    parent = target.parent
    while not parent.exists():
        parent = parent.parent
    if not parent.is_dir():
        raise ParameterError(option, f"{target} cannot be created: {parent} is a file")
    if not os.access(parent, os.W_OK):
        raise ParameterError(option, f"{target} cannot be created in {parent} (no permission)")


def _add_plugin_option(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--plugin",
        action="append",
        default=[],
        metavar="MODULE",
        help="import MODULE first: a plugin that registers grippers, estimators, controllers, kinds or arms "
        "(repeatable; packaged plugins are found through their entry points without it)",
    )


def _add_run_options(parser: argparse.ArgumentParser, default_out: str) -> None:
    """The options of a suite run (``run`` and ``bench``)."""
    _add_plugin_option(parser)
    parser.add_argument("--out", default=default_out, help="output folder (resumed if it holds this run)")
    parser.add_argument(
        "--workers",
        type=_positive_int,
        default=None,
        help="trials at once (default: all cores; with --backend ray, the cluster's CPUs)",
    )
    from glbench.bench.backends import BACKENDS

    parser.add_argument(
        "--backend",
        choices=tuple(BACKENDS),
        default="local",
        help="where the trials run: local processes (default) or Ray tasks (README: Running on a cluster)",
    )
    parser.add_argument(
        "--address",
        default=None,
        metavar="HOST:PORT",
        help="with --backend ray: the Ray cluster to join (`auto` on one of its nodes); default: start Ray here",
    )
    parser.add_argument(
        "--seed", type=_non_negative_int, default=0, help="the suite seed (>= 0); each trial's seed derives from it"
    )
    parser.add_argument(
        "--model",
        default=None,
        metavar="MODEL.pt",
        help="the MS-LSTM model file the ms-lstm entries load (default: the shipped one; `glbench sensing train`)",
    )
    parser.add_argument(
        "--traces",
        action="store_true",
        help="store each trial's time series in OUT/traces/<trial_id>.parquet (README: Trial traces)",
    )
    parser.add_argument(
        "--video",
        nargs="?",
        const="",
        default=None,
        metavar="DIR",
        help="film each trial offscreen into DIR/<trial_id>.gif (default DIR: OUT/videos)",
    )
    parser.add_argument(
        "--fidelity", choices=("linkage", "transmission"), default="transmission", help="GL-Robot's physics"
    )
    parser.add_argument(
        "--entries",
        default=None,
        metavar="E1,E2",
        help="comma-separated gripper/estimator/controller entries (default: the suite's; `glbench list entries`)",
    )


class _Parser(argparse.ArgumentParser):
    """An argument parser whose refusal is one line, as every other refusal of the CLI:
    the problem, and where the usage is (argparse prints the whole usage first).
    """

    def error(self, message: str) -> NoReturn:
        self.exit(EXIT_BAD_INPUT, f"{self.prog}: error: {message} (see `{self.prog} --help`)\n")


def _build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="glbench", description="GL-Robot grasping benchmark")
    parser.add_argument("--version", action="version", version=f"glbench {__version__}")
    sub = parser.add_subparsers(dest="command", required=True)
    mech = sub.add_parser("mechanism", help="report GL-Robot's design envelope, computed by the mechanism model")
    mech.add_argument("--json", metavar="PATH", help="also write the figures as JSON to PATH")
    mech.set_defaults(func=_cmd_mechanism)
    assets = sub.add_parser("assets", help="regenerate assets/gl_robot (URDF, meshes, loop sidecar) from GLRobotParams")
    assets.add_argument("--check", action="store_true", help="only report stale files; exit 1 if any")
    assets.set_defaults(func=_cmd_assets)
    objs = sub.add_parser("objects", help="regenerate objects/ (graded cylinders' specs, meshes, URDFs) from the specs")
    objs.add_argument("--check", action="store_true", help="only report stale files; exit 1 if any")
    objs.add_argument("--list", action="store_true", help="list the object set")
    objs.set_defaults(func=_cmd_objects)
    from glbench.demo import CLOSE_LIMIT_S

    demo = sub.add_parser("demo", help="pick a cylinder from the table with the arm and GL-Robot, lift it, report")
    demo.add_argument("--arm", default="ur5", help="arm from the registry (`glbench list arms`); default ur5")
    demo.add_argument("--speed-rpm", type=float, default=1500.0, help="motor speed while closing [rpm]")
    demo.add_argument("--current-limit-a", type=float, default=4.0, help="driver current limit [A]")
    demo.add_argument("--hold-s", type=float, default=2.0, help="how long to hold the lifted object [s]")
    demo.add_argument(
        "--close-limit-s",
        type=float,
        default=CLOSE_LIMIT_S,
        help=f"the close ends when the driver stalls at its limit, or after this long [s] (default {CLOSE_LIMIT_S:g})",
    )
    demo.add_argument(
        "--video",
        metavar="FILE",
        default=None,
        help="film the pick offscreen into FILE (.gif, or .mp4: the video extra)",
    )
    demo.add_argument("--gui", action="store_true", help="watch in PyBullet's GUI (needs a display)")
    demo.add_argument("--seed", type=_non_negative_int, default=0, help="seed of the driver's noise (>= 0)")
    demo.add_argument(
        "--fidelity",
        choices=("linkage", "transmission"),
        default="linkage",
        help="GL-Robot's physics (default linkage)",
    )
    _add_plugin_option(demo)
    demo.set_defaults(func=_cmd_demo)
    val = sub.add_parser("validate", help="the mechanism model against the physics (minutes)")
    val.add_argument("--json", metavar="PATH", help="also write the figures as JSON to PATH")
    val.add_argument("--no-convergence", action="store_true", help="skip the convergence study")
    val.add_argument("--quick", action="store_true", help="one pose, one force, one enveloping grasp (under a minute)")
    val.set_defaults(func=_cmd_validate)
    run = sub.add_parser("run", help="run a task or a suite (tasks/, tasks/suites/) and write its report")
    run.add_argument("name", metavar="TASK|SUITE", help="a task or suite name, or a task spec's .toml path")
    _add_run_options(run, "results/run")
    run.set_defaults(func=_cmd_run)
    bench = sub.add_parser("bench", help="run the default suite (what `make bench` calls) and write its report")
    bench.add_argument("--suite", default="quick", help="the suite (default quick)")
    _add_run_options(bench, "results/bench")
    bench.set_defaults(func=_cmd_bench)
    page = sub.add_parser("report", help="write a run's HTML report (report.html): the paper's figures beside ours")
    page.add_argument("results", metavar="RESULTS_DIR", help="a run's output folder (holding report.json), or the file")
    page.add_argument("--out", default=None, help="output folder (default: beside report.json)")
    page.add_argument(
        "--no-traces", action="store_true", help="leave out Fig. 6's current traces (they close two grasps, ~10 s)"
    )
    _add_plugin_option(page)
    page.set_defaults(func=_cmd_report)
    board = sub.add_parser("leaderboard", help="merge run reports into leaderboard.json and a Markdown table")
    board.add_argument("reports", nargs="+", metavar="REPORT", help="report.json files")
    board.add_argument("--out", default=None, help="output folder (default: the first report's)")
    _add_plugin_option(board)
    board.set_defaults(func=_cmd_leaderboard)
    cal = sub.add_parser("calibrate", help="recalibrate the current-linear estimator of every gripper (a minute)")
    cal.add_argument("--check", action="store_true", help="only compare with the shipped file; exit 1 if stale")
    cal.set_defaults(func=_cmd_calibrate)
    sensing = sub.add_parser("sensing", help="the MS-LSTM estimator: generate its dataset, train it")
    ssub = sensing.add_subparsers(dest="sensing_command", required=True)
    ds = ssub.add_parser("dataset", help="generate a sensing dataset in the simulator (Parquet)")
    ds.add_argument("--set", choices=("lstm", "compensation", "test"), default="lstm", help="which set (default lstm)")
    ds.add_argument("--family", choices=("family", "held_out"), default="family", help="the cylinders (default family)")
    ds.add_argument(
        "--speeds-rpm", type=_positive_float, nargs="+", default=None, help="speeds [rpm] (default: the set's)"
    )
    ds.add_argument(
        "--per-object", type=_positive_int, default=None, help="grasps per object and speed (default: the set's)"
    )
    ds.add_argument(
        "--blocks",
        type=_non_negative_int,
        default=None,
        help="parallel pinches, half blocks, half the force sensor (default: lstm 400, test 40, else 0)",
    )
    ds.add_argument("--seed", type=_non_negative_int, default=0, help="seed of the randomisation (default 0)")
    ds.add_argument("--workers", type=_positive_int, default=1, help="processes (default 1)")
    ds.add_argument("--out", required=True, help="output path (a Parquet file, .parquet)")
    ds.set_defaults(func=_cmd_sensing_dataset)
    tr = ssub.add_parser("train", help="train the MS-LSTM's LSTM and fit its compensation; write the model file")
    tr.add_argument("--lstm-set", required=True, help="the LSTM set (.parquet from `glbench sensing dataset`)")
    tr.add_argument("--compensation-set", required=True, help="the compensation set (.parquet)")
    tr.add_argument("--out", default="assets/sensing/ms_lstm.pt", help="the model file (default: the shipped one)")
    tr.add_argument("--hidden", type=_positive_int, default=16, help="LSTM units (default 16)")
    tr.add_argument("--epochs", type=_positive_int, default=12, help="passes over the LSTM set (default 12)")
    tr.add_argument("--batch", type=_positive_int, default=32, help="sequences per step (default 32)")
    tr.add_argument("--lr", type=_positive_float, default=1e-2, help="Adam's learning rate (default 0.01)")
    tr.add_argument("--seed", type=_non_negative_int, default=0, help="seed (default 0)")
    tr.add_argument(
        "--inputs",
        choices=("paper", "with-speed"),
        default="paper",
        help="the LSTM's features: the paper's current and its derivative (default), or those and the motor speed",
    )
    tr.add_argument(
        "--share-compensation",
        action="store_true",
        help="train the LSTM also on half the compensation set (its speeds); fit the compensation on the other half",
    )
    tr.set_defaults(func=_cmd_sensing_train)
    ev = ssub.add_parser("evaluate", help="the switch angle errors of a model on a dataset, by speed and overall")
    ev.add_argument("dataset", help="a dataset (.parquet from `glbench sensing dataset`)")
    ev.add_argument("--model", default=None, help="the model file (default: the shipped one)")
    ev.set_defaults(func=_cmd_sensing_evaluate)
    desc = sub.add_parser("describe", help="a task kind's parameters (unit, range, default), or a task's values")
    desc.add_argument("name", metavar="TASK|KIND", help="a task kind (`glbench list kinds`) or a task, by name or path")
    _add_plugin_option(desc)
    desc.set_defaults(func=_cmd_describe)
    lst = sub.add_parser(
        "list", help="list tasks, suites, task kinds, objects, grippers, estimators, controllers, arms or entries"
    )
    lst.add_argument(
        "what",
        choices=("tasks", "suites", "kinds", "objects", "grippers", "estimators", "controllers", "arms", "entries"),
    )
    _add_plugin_option(lst)
    lst.set_defaults(func=_cmd_list)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the CLI; returns the process exit status."""
    parser = _build_parser()
    args = parser.parse_args(argv)
    try:
        if getattr(args, "plugin", None):
            from glbench.plugins import load_plugins

            load_plugins(args.plugin)
        return int(args.func(args))
    except GLBenchError as exc:
        print(f"glbench: error: {exc}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except KeyboardInterrupt:
        print("glbench: interrupted", file=sys.stderr)
        return EXIT_INTERRUPTED
    except BrokenPipeError:
        # the reader went away (`glbench list objects | head`): stop quietly, and let no
        # later flush of stdout complain at exit
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        return EXIT_CLOSED_PIPE
    except OSError as exc:  # an output path that cannot be written, an unreadable input
        print(f"glbench: error: {exc.filename or ''}: {exc.strerror or exc}", file=sys.stderr)
        return EXIT_BAD_INPUT


if __name__ == "__main__":  # pragma: no cover
    raise SystemExit(main())
