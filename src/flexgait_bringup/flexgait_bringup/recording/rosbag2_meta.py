"""rosbag2 bag metadata (format version 9, ROS 2 Jazzy): QoS profiles and ``metadata.yaml``.

``ros2 bag info/play`` read a bag directory through ``metadata.yaml``; the MCAP file carries the
same document in its ``rosbag2`` metadata record, and each channel carries its offered QoS as a
YAML string in the version-9 form (names such as ``reliable``, not enum integers).
"""
from __future__ import annotations

import os
from pathlib import Path

import yaml

BAG_VERSION = 9
ROS_DISTRO = "jazzy"
STORAGE_ID = "mcap"
# rmw's "infinite" duration as rosbag2 writes it (RMW_DURATION_INFINITE split into sec/nsec)
_INFINITE = {"sec": 9223372036, "nsec": 854775807}


def qos_profile(*, latched: bool = False, depth: int | None = None) -> dict:
    """One offered QoS profile in rosbag2's version-9 YAML form.

    Latched topics (the last value matters to late joiners: /gait/active, /robot_description)
    are transient-local with depth 1; streams are volatile with depth 10, the rclpy default.
    """
    return {
        "history": "keep_last",
        "depth": int(depth if depth is not None else (1 if latched else 10)),
        "reliability": "reliable",
        "durability": "transient_local" if latched else "volatile",
        "deadline": dict(_INFINITE),
        "lifespan": dict(_INFINITE),
        "liveliness": "automatic",
        "liveliness_lease_duration": dict(_INFINITE),
        "avoid_ros_namespace_conventions": False,
    }


def qos_yaml(profiles: list[dict]) -> str:
    """The channel-metadata string form of ``offered_qos_profiles``."""
    return yaml.safe_dump(profiles, sort_keys=False, default_flow_style=False).strip()


def parse_qos(value) -> list[dict]:
    """Offered QoS profiles from a channel-metadata string or a metadata.yaml list."""
    if not value:
        return []
    if isinstance(value, str):
        value = yaml.safe_load(value)
    return [dict(p) for p in value] if isinstance(value, list) else []


def is_latched(profiles: list[dict]) -> bool:
    """True when every offered profile is transient-local (what rosbag2 play re-offers)."""
    return bool(profiles) and all(str(p.get("durability", "")).lower() in ("transient_local", "1")
                                  for p in profiles)


def bag_information(*, mcap_name: str, topics: list[dict], counts: dict[str, int], start_ns: int,
                    end_ns: int, message_count: int) -> dict:
    """The ``rosbag2_bagfile_information`` mapping of a one-file MCAP bag.

    ``topics`` holds dicts with name, type, type_hash and qos (a list of profiles); ``counts``
    the number of messages per topic name.
    """
    duration = max(0, end_ns - start_ns) if message_count else 0
    start = start_ns if message_count else 0
    return {
        "version": BAG_VERSION,
        "storage_identifier": STORAGE_ID,
        "duration": {"nanoseconds": int(duration)},
        "starting_time": {"nanoseconds_since_epoch": int(start)},
        "message_count": int(message_count),
        "topics_with_message_count": [
            {
                "topic_metadata": {
                    "name": t["name"],
                    "type": t["type"],
                    "serialization_format": "cdr",
                    "offered_qos_profiles": t["qos"],
                    "type_description_hash": t["type_hash"],
                },
                "message_count": int(counts.get(t["name"], 0)),
            }
            for t in topics
        ],
        # rosbag2's own file/message compression is not used: MCAP compresses its chunks inside
        "compression_format": "",
        "compression_mode": "",
        "relative_file_paths": [mcap_name],
        "files": [{
            "path": mcap_name,
            "starting_time": {"nanoseconds_since_epoch": int(start)},
            "duration": {"nanoseconds": int(duration)},
            "message_count": int(message_count),
        }],
        "custom_data": {},
        "ros_distro": ROS_DISTRO,
    }


def dump_information(info: dict) -> str:
    """YAML text of a bag-information mapping (the ``serialized_metadata`` of the MCAP record)."""
    return yaml.safe_dump(info, sort_keys=False, default_flow_style=False)


def write_metadata_yaml(directory: Path, info: dict) -> Path:
    """Write ``metadata.yaml`` atomically (temporary file, then rename) so that it is never torn."""
    path = Path(directory) / "metadata.yaml"
    tmp = path.with_name(".metadata.yaml.tmp")
    tmp.write_text(dump_information({"rosbag2_bagfile_information": info}), encoding="utf-8")
    os.replace(tmp, path)
    return path


def read_metadata_yaml(path: Path) -> dict:
    """The ``rosbag2_bagfile_information`` mapping of a metadata.yaml (errors name the file)."""
    try:
        doc = yaml.safe_load(Path(path).read_text(encoding="utf-8"))
    except (OSError, yaml.YAMLError) as exc:
        raise ValueError(f"{path}: cannot read rosbag2 metadata: {exc}") from None
    if not isinstance(doc, dict) or not isinstance(doc.get("rosbag2_bagfile_information"), dict):
        raise ValueError(f"{path}: not a rosbag2 metadata.yaml (no 'rosbag2_bagfile_information' mapping)")
    return doc["rosbag2_bagfile_information"]
