"""The warm-up marker: only a finished warm-up makes a cache folder warm."""
import flexgait_common.compiled  # noqa: F401  (sets NUMBA_CACHE_DIR at import: before the test points it elsewhere)
from flexgait_bringup import warmup


def test_only_a_finished_warm_up_makes_the_cache_warm(tmp_path, monkeypatch):
    monkeypatch.setenv("NUMBA_CACHE_DIR", str(tmp_path))
    assert not warmup.is_warm()                       # empty folder
    (tmp_path / "muscles.force_length-93.py311.nbi").write_bytes(b"x")
    assert not warmup.is_warm()                       # some kernels, e.g. from a unit test
    calls = []
    monkeypatch.setattr(warmup.subprocess, "run", lambda *a, **k: calls.append(a))
    warmup.ensure_warm(say=lambda m: None)
    assert len(calls) == 1                            # a cold cache is warmed (in a child process)
    (tmp_path / warmup.MARKER).write_text("warmed\n")
    assert warmup.is_warm()
    warmup.ensure_warm(say=lambda m: None)
    assert len(calls) == 1                            # and a warm one is left alone
