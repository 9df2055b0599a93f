"""`run --foxglove [PORT]`: the suite's topics, as `run`'s monitor receives them, served on
a Foxglove WebSocket (foxglove-sdk's server) for users without a ROS GUI: Foxglove → *Open
connection* → *Foxglove WebSocket* → ``ws://localhost:PORT``, with the layout of
config/foxglove/.

Each topic is a channel with message encoding ``cdr`` and its ``ros2msg`` schema (the text a
bag stores, bag/msgdefs.py), so Foxglove decodes the same bytes the nodes publish; the log
time is the wall clock at receipt, as in a recording. A client that connects later gets the
messages from then on (the latched robot_description only if it was there at the start).
"""

from __future__ import annotations

from typing import Any

from sliding_force.bag.msgdefs import message_definition

HOST = "127.0.0.1"
DEFAULT_PORT = 8765  # Foxglove's default


class LiveView:
    """A Foxglove WebSocket server with one channel per topic (``{topic: type name}``);
    ``write`` is a recorder's (raw CDR bytes, log time in ns)."""

    def __init__(self, port: int, topics: dict[str, str], host: str = HOST) -> None:
        import foxglove

        self.context = foxglove.Context()  # ours alone: no other logger's channels
        self.channels = {
            topic: foxglove.Channel(topic, message_encoding="cdr", context=self.context,
                                    schema=foxglove.Schema(
                                        name=type_name, encoding="ros2msg",
                                        data=message_definition(type_name).encode()))
            for topic, type_name in topics.items()}
        self.server = foxglove.start_server(name="sliding_force", host=host, port=port,
                                            context=self.context)

    @property
    def port(self) -> int:
        return self.server.port

    def write(self, topic: str, data: Any, log_time_ns: int) -> None:
        ch = self.channels.get(topic)
        if ch is not None:
            ch.log(bytes(data), log_time=log_time_ns)

    def close(self) -> None:
        self.server.stop()
