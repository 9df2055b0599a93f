"""rosbag2-compatible MCAP bags without rosbag2: write, read, inspect and repair.

See docs/bags.md for the on-disk layout.
"""

from .errors import BagError, BagTruncatedWarning
from .metadata import default_qos_profiles
from .msgdefs import message_class, message_definition
from .reader import BagMessage, bag_info, format_info, read_messages
from .repair import repair_bag
from .writer import BagWriter

__all__ = [
    "BagError",
    "BagMessage",
    "BagTruncatedWarning",
    "BagWriter",
    "bag_info",
    "default_qos_profiles",
    "format_info",
    "message_class",
    "message_definition",
    "read_messages",
    "repair_bag",
]
