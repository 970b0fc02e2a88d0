"""`flexgait library merge`: rows in order, bit-exact, each keeping its source; refusals."""
import subprocess
import sys

from flexgait_supraspinal.library import library_from_points, load_library


def _merge(*argv):
    return subprocess.run([sys.executable, "-m", "flexgait_bringup.cli", "library", "merge", *map(str, argv)],
                          capture_output=True, text=True, timeout=120)


def test_merge_concatenates_rows_bit_for_bit_and_refuses_shared_gait_points(tmp_path):
    pts = load_library().points
    a, b = tmp_path / "a.csv", tmp_path / "b.csv"
    library_from_points(pts[:5]).write(a)
    library_from_points(pts[5:8]).write(b)
    p = _merge(a, b, "--out", tmp_path / "ab.csv")
    assert p.returncode == 0, p.stderr
    merged = load_library(tmp_path / "ab.csv")
    assert merged.points == pts[:8]                      # values (repr floats) and provenance columns
    # a gait point two rows share would make the recombination divide by a zero distance
    p = _merge(a, a, "--out", tmp_path / "aa.csv")
    assert p.returncode == 2 and "row 1 has the gait point" in p.stderr and "unique" in p.stderr
    assert not (tmp_path / "aa.csv").exists()
    p = _merge(a, b, "--out", a)
    assert p.returncode == 2 and "one of the libraries merged" in p.stderr
    p = _merge(a, tmp_path / "missing.csv", "--out", tmp_path / "x.csv")
    assert p.returncode == 2 and "missing.csv" in p.stderr
