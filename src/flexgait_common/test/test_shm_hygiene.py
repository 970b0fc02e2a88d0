"""Which Fast DDS shared-memory segments flexgait_common.ros.shm_hygiene removes: only participant
segments that no process holds (the lock Fast DDS keeps on ``<segment>_el`` while a participant
lives is an exclusive flock: /proc/locks shows FLOCK WRITE on it for a running rclpy node) and that
are older than the age limit. Run on files in a temporary folder, not on /dev/shm."""
import fcntl
import os
import time

from flexgait_common.ros.shm_hygiene import remove_stale_segments


def _segment(folder, name, size=4096, age_s=600.0):
    seg = folder / name
    seg.write_bytes(b"\0" * size)
    (folder / f"{name}_el").write_bytes(b"")
    old = time.time() - age_s
    os.utime(seg, (old, old))
    return seg


def test_only_unlocked_old_participant_segments_are_removed(tmp_path):
    stale = _segment(tmp_path, "fastrtps_0123456789abcdef", size=8192)
    live = _segment(tmp_path, "fastrtps_fedcba9876543210")
    young = _segment(tmp_path, "fastrtps_00000000000000aa", age_s=5.0)   # being created, maybe
    port = _segment(tmp_path, "fastrtps_port7000")                        # shared by a domain: never
    no_lock = tmp_path / "fastrtps_1111111111111111"                      # no _el file: not judged
    no_lock.write_bytes(b"\0")
    holder = os.open(tmp_path / f"{live.name}_el", os.O_RDONLY)
    fcntl.flock(holder, fcntl.LOCK_EX | fcntl.LOCK_NB)                    # as a live participant does
    try:
        assert remove_stale_segments(tmp_path, dry_run=True) == (1, 8192)
        assert stale.exists()                                             # a dry run removes nothing
        assert remove_stale_segments(tmp_path) == (1, 8192)
    finally:
        os.close(holder)
    assert not stale.exists() and not (tmp_path / f"{stale.name}_el").exists()
    assert live.exists() and young.exists() and port.exists() and no_lock.exists()
    # once its holder is gone, the formerly live one is stale too
    assert remove_stale_segments(tmp_path) == (1, 4096)
    assert not live.exists()


def test_a_missing_folder_is_nothing_to_clean(tmp_path):
    assert remove_stale_segments(tmp_path / "absent") == (0, 0)
