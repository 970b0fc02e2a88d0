"""`flexgait experiment report`: the experiments' summaries collected beside the paper's numbers."""
from __future__ import annotations

import json
import subprocess
import sys


def test_the_report_lists_each_run_with_the_papers_number_and_its_command(tmp_path):
    runs = {"transfer-original": {"line": "transfer original: 5/98 walk 20 s", "library": "original"},
            "generalization-fine-original": {"line": "7 of 329 stable", "library": "original", "grid": "fine"},
            "random-transitions-original": {"line": "+-1: 0/36", "library": "original"},
            "transitions-original": {"line": "0 of 6 paths", "library": "original"},
            "transitions-original-basis": {"line": "1 of 6 paths", "library": "original", "points": "basis",
                                           "method": None},
            "something-else": {"line": "not an experiment"}}
    for name, s in runs.items():
        (tmp_path / name).mkdir()
        (tmp_path / name / "summary.json").write_text(json.dumps(s))
    (tmp_path / "generalization-fine-original" / "generalization.png").write_bytes(b"")
    (tmp_path / "pca-broken").mkdir()
    (tmp_path / "pca-broken" / "summary.json").write_text("{not json")
    out = tmp_path / "docs" / "r.md"         # elsewhere: figures are linked relative to the report
    p = subprocess.run([sys.executable, "-m", "flexgait_bringup.cli", "experiment", "report", "--from", str(tmp_path),
                        "--out", str(out)], capture_output=True, text=True, timeout=120)
    assert p.returncode == 0, p.stderr
    text = out.read_text()
    table = text.split("| experiment |", 1)[1]       # the runs' table, after the libraries'
    rows = [line for line in table.splitlines()[2:] if line.startswith("| ")]
    kinds = [r.split(" | ")[0][2:] for r in rows]
    # five experiment folders (the broken one reported as such), the unrelated folder left out;
    # random-transitions is not mistaken for transitions
    assert sorted(kinds) == ["generalization", "pca", "random-transitions", "transfer", "transitions", "transitions"]
    # transitions through basis points take no method; a run from before --points was interpolated
    assert "`flexgait experiment transitions --library original --points basis`" in text
    assert "`flexgait experiment transitions --library original --points interpolated`" in text
    assert "179 of 340" in text and "`flexgait experiment generalization --grid fine --library original`" in text
    assert "unreadable summary.json" in text and "not an experiment" not in text
    assert "![](../generalization-fine-original/generalization.png)" in text
    # the library the runs used, with its size and range beside the paper's
    assert "| original | 98 points, cadence 88-138 steps/min" in text and "the short-slow region sparse" in text
    bad = subprocess.run([sys.executable, "-m", "flexgait_bringup.cli", "experiment", "report", "--from",
                          str(tmp_path / "none")], capture_output=True, text=True, timeout=120)
    assert bad.returncode == 2 and "no such folder" in bad.stderr
