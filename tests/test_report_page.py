"""The HTML report (`glbench report`): the paper's figures beside a run's, the
leaderboard per task, the plots, sections left out for tasks not run, and the page
rendered in headless Chromium without a console error or a broken image."""

from __future__ import annotations

import os
import re
import shutil
from pathlib import Path

import pytest

from glbench.bench.runner import run_suite
from glbench.bench.spec import SuiteSpec, load_task
from glbench.cli import main
from glbench.report import render_report, write_html_report
from glbench.report.html import KIND_TITLES
from glbench.report.paper import PAPER_ROWS, compare
from glbench.report.traces import traces_from_run
from glbench.report.view import HEADLINE_ENTRY, RunView

ROOT = Path(__file__).resolve().parents[1]
CHROMIUM = shutil.which("chromium")
SMALL_TASKS = ("mode-switch-quick", "squeeze-quick", "max-force-quick")
SMALL_ENTRIES = (HEADLINE_ENTRY, "robotiq-2f85-like/current-linear/current-limit")


@pytest.fixture(scope="module")
def small_run(tmp_path_factory) -> Path:
    """A small run with its traces: the quick mode-switch, squeeze and max-force tasks on
    two entries."""
    tasks = tuple(load_task(str(ROOT / "tasks" / f"{name}.toml")) for name in SMALL_TASKS)
    suite = SuiteSpec("small", tasks, entries=SMALL_ENTRIES)
    return run_suite(suite, tmp_path_factory.mktemp("small"), seed=0, workers=2, progress=None, traces=True).parent


def _squeeze_report(deviations_n: list[float]) -> dict:
    """A report of one parallel squeeze task whose headline-entry trials deviate by ``deviations_n``."""
    task = {"name": "sq", "version": 1, "kind": "squeeze", "params": {"grasp": "parallel"}, "repeats": 1}
    trials = [
        {
            "trial_id": f"{i:016x}",
            "task": "sq",
            "task_version": 1,
            "entry": HEADLINE_ENTRY,
            "point": {"theta1_deg": 50.0, "set_force_n": 100.0},
            "outcome": "success",
            "figures": {"abs_deviation_n": abs(d), "deviation_n": d, "deviation_rate": abs(d) / 100.0},
        }
        for i, d in enumerate(deviations_n)
    ]
    trials.append({**trials[0], "trial_id": "f" * 16, "outcome": "no_contact", "figures": {}})
    return {"tasks": [task], "trials": trials, "entries": [HEADLINE_ENTRY]}


def test_the_paper_rows_compute_the_runs_figures_and_say_what_was_not_run():
    rows = {row.key: ours for row, ours in compare(RunView(_squeeze_report([1.0, -3.0])))}
    assert rows["force_mean"] is not None and rows["force_mean"].value == pytest.approx(2.0)
    assert rows["force_max"] is not None and rows["force_max"].value == pytest.approx(3.0)
    assert rows["force_rate"] is not None and rows["force_rate"].value == pytest.approx(2.0)
    assert rows["force_mean"].n == 2 and "2 of 3" in rows["force_mean"].note  # the no-contact squeeze gives none
    assert rows["multi_mean"] is None  # no enveloping squeeze: not run
    assert rows["radial_ratio"] is None and rows["max_normal"] is None and rows["switch_60_mean"] is None
    assert {row.key for row in PAPER_ROWS} == set(rows)


def test_the_page_holds_every_section_and_leaves_out_what_did_not_run(small_run):
    page = render_report(_load(small_run))
    for anchor in ("paper", "leaderboard", "experiments", "provenance"):
        assert f'id="{anchor}"' in page
    for task in SMALL_TASKS:
        assert f'id="task-{task}"' in page
    assert 'id="fig9"' in page and 'id="fig11"' in page and 'id="fig15"' in page
    absent = re.search(r'<p class="note" id="absent">(.*?)</p>', page)
    assert absent is not None
    for kind in ("pullout", "ring", "size-range", "pick-lift"):
        assert KIND_TITLES[kind] in absent.group(1)
    for kind in ("mode-switch", "squeeze", "max-force"):
        assert KIND_TITLES[kind] not in absent.group(1)
    # the legend tells every cell state apart, and the paper rows without trials say "not run"
    for state in ("value", "undefined", "invalid", "not_run", "not_applicable"):
        assert f'<span class="{state}">' in page
    assert page.count('<td class="not_run">not run</td>') >= 1
    assert "http://" not in page and "https://" not in page  # nothing to fetch
    assert page == render_report(_load(small_run))  # the same report, the same page


def test_fig6_draws_the_runs_own_traces_where_it_stored_them(small_run):
    parallel, enveloping = traces_from_run(small_run, _load(small_run))
    assert "squeeze-quick" in parallel.label and "mode-switch-quick" in enveloping.label
    assert all("this run's trace" in tr.label for tr in (parallel, enveloping))
    assert parallel.true_switch_s is None  # a pinch on the sensor: no proximal contact
    assert enveloping.true_switch_s is not None and 0.5 < enveloping.true_switch_s < 3.0
    assert len(enveloping.t_s) == len(enveloping.current_a) == len(enveloping.enveloping) > 1000
    assert max(enveloping.current_a) > 2 * min(enveloping.current_a[:200])  # the wrap's current rise


def test_glbench_report_writes_the_page_and_refuses_bad_paths_first(small_run, tmp_path, capsys):
    assert main(["report", str(tmp_path / "nothing")]) == 2
    assert "holds no report.json" in capsys.readouterr().err
    blocker = tmp_path / "file"
    blocker.write_text("")
    assert main(["report", str(small_run), "--out", str(blocker / "x")]) == 2
    assert "--out" in capsys.readouterr().err
    assert main(["report", str(small_run), "--out", str(tmp_path / "page"), "--no-traces"]) == 0
    assert (tmp_path / "page" / "report.html").is_file()
    assert 'id="fig6"' not in (tmp_path / "page" / "report.html").read_text()


def test_the_report_renders_in_headless_chromium(small_run, tmp_path):
    if CHROMIUM is None:
        if os.environ.get("GLBENCH_REQUIRE_BROWSER"):
            pytest.fail("Debian's chromium is not installed (.ci/run installs it)")
        pytest.skip("Debian's chromium is not installed (apt-get install chromium)")
    from playwright.sync_api import sync_playwright

    page_path = write_html_report(small_run, tmp_path)  # Fig. 6 from the run's own traces
    problems: list[str] = []
    with sync_playwright() as pw:
        browser = pw.chromium.launch(
            executable_path=CHROMIUM,
            args=["--no-sandbox", "--disable-gpu", "--no-first-run", "--disable-background-networking",
                  "--disable-component-update", "--disable-sync"],
        )  # fmt: skip
        try:
            page = browser.new_page(viewport={"width": 1200, "height": 900})
            page.on("console", lambda m: problems.append(f"console {m.type}: {m.text}") if m.type == "error" else None)
            page.on("pageerror", lambda e: problems.append(f"page error: {e}"))
            page.on("requestfailed", lambda r: problems.append(f"request failed: {r.url[:80]}"))
            page.goto(page_path.as_uri())
            images = page.evaluate(
                "Array.from(document.images).map(i => [i.closest('figure').id, i.complete && i.naturalWidth > 0])"
            )
            page.screenshot(path=str(tmp_path / "report.png"), full_page=True)
        finally:
            browser.close()
    assert not problems
    assert dict(images) == {"fig6": True, "fig9": True, "fig11": True, "fig15": True}
    assert (tmp_path / "report.png").stat().st_size > 10_000


def _load(results: Path) -> dict:
    from glbench.bench.report import load_report

    return load_report(results / "report.json")
