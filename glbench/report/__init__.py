"""The HTML report of a run and its plots (DESIGN §2: ``report/``): GL-Robot's figures
beside the paper's, the leaderboard per task, the paper's experiments drawn as a run
reproduced them, and the run's provenance, on one self-contained page
(``glbench report RESULTS_DIR``; ``glbench bench`` writes it beside ``report.json``).

Importing this package loads neither matplotlib nor PyBullet; drawing does.
"""

from glbench.report.html import REPORT_NAME, ReportPageError, render_report, write_html_report

__all__ = ["REPORT_NAME", "ReportPageError", "render_report", "write_html_report"]
