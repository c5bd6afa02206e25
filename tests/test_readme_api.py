"""The README's "Python API" examples run as written."""

import pathlib
import re

README = pathlib.Path(__file__).resolve().parents[1] / "README.md"


def _python_blocks() -> list[str]:
    section = README.read_text().split("## Python API", 1)[1].split("\n## ", 1)[0]
    return re.findall(r"```python\n(.*?)```", section, re.S)


def test_the_suite_example_imports_what_it_names():
    first = _python_blocks()[0]
    exec("\n".join(line for line in first.splitlines() if line.startswith(("from ", "import "))), {})


def test_the_one_trial_example_runs_and_lands_near_its_set_force(capsys):
    namespace: dict[str, object] = {}
    exec(_python_blocks()[1], namespace)
    measured, estimated, current = (float(x) for x in capsys.readouterr().out.split())
    assert abs(measured - 100.0) < 5.0  # force feedback on ms-lstm at a 100 N set force
    assert abs(estimated - measured) < 5.0 and current > 0.0
