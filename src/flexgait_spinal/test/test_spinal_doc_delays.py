"""docs/SPINAL.md states the cord's delays; they must be the pathway table's (`flexgait delays`)."""
import pathlib
import re

from flexgait_common.delays import Pathways

DOC = pathlib.Path(__file__).resolve().parents[3] / "docs" / "SPINAL.md"


def _timing_section() -> str:
    text = DOC.read_text()
    return text[text.index("## Timing"):].split("\n## ", 1)[0]


def test_the_descending_delay_in_the_text_and_table_is_the_pathway_tables():
    pw = Pathways.load()
    ticks = round(pw.delay_s("descending") / pw.tick_s)
    sec = _timing_section()
    stated = re.findall(r"descending command as generated at `t - (\d+)`", sec)
    assert stated == [str(ticks)], (stated, ticks)
    row = re.search(r"^\| descending command .*\| (\d+) \|$", sec, re.M)
    assert row is not None and int(row.group(1)) == ticks, (row and row.group(0), ticks)


def test_the_afferent_delays_in_the_table_are_the_pathway_tables():
    pw = Pathways.load()
    d = pw.raw["pathways"]["afferent"]
    expected = {g: round(d["delay_s"][g] / pw.tick_s) for g in ("hip", "knee", "ankle")}
    expected["spindle"] = round(d["spindle_delay_s"] / pw.tick_s)
    expected["joint"] = round(d["joint_delay_s"] / pw.tick_s)
    expected["trunk"] = round(d["trunk_delay_s"] / pw.tick_s)
    sec = _timing_section()
    rows = {g: re.search(rf"^\| F of {g} muscles .*\| (\d+) \|$", sec, re.M) for g in ("hip", "knee", "ankle")}
    rows["spindle"] = re.search(r"^\| l_ce, v_ce of every muscle .*\| (\d+) \|$", sec, re.M)
    rows["joint"] = re.search(r"^\| hip, knee, ankle angles .*\| (\d+) \|$", sec, re.M)
    rows["trunk"] = re.search(r"^\| trunk orientation .*\| (\d+) \|$", sec, re.M)
    got = {g: (int(m.group(1)) if m else None) for g, m in rows.items()}
    assert got == expected
    tick_ms = re.search(r"\| delay \[ticks of ([0-9.]+) ms\] \|", sec)
    assert tick_ms is not None and float(tick_ms.group(1)) == pw.tick_s * 1e3
