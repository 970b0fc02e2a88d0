"""Recording: rosbag2-compatible MCAP bags (writer, reader, interface lookup, CSV export).

See docs/RECORDING.md for the bag layout and the API.
"""
from .reader import BagReader, TopicInfo
from .writer import BagError, BagWriter, close_on_signals, default_run_id, time_to_ns

__all__ = ["BagError", "BagReader", "BagWriter", "TopicInfo", "close_on_signals", "default_run_id",
           "time_to_ns"]
