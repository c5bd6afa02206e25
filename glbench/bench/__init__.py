"""The benchmark: tasks as data, the trial runner, reports (DESIGN §9–10)."""
