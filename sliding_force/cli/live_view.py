"""`run --foxglove [PORT]`: the suite's topics, as `run`'s monitor receives them, served on
a Foxglove WebSocket (foxglove-sdk's server) for users without a ROS GUI: Foxglove → *Open
connection* → *Foxglove WebSocket* → ``ws://localhost:PORT``, with the layout of
config/foxglove/.

Each topic is a channel with message encoding ``cdr`` and its ``ros2msg`` schema (the text a
bag stores, bag/msgdefs.py), so Foxglove decodes the same bytes the nodes publish; the log
time is the wall clock at receipt, as in a recording. A client that connects later gets the
messages from then on, and the last message of the latched robot_description (what a
transient-local reader gets on ROS) as soon as it subscribes to it.
:func:`layout` is the shipped Foxglove layout with its topics moved into a namespace
(`run --namespace NS --foxglove`).
"""

from __future__ import annotations

import json
import tempfile
import threading
from pathlib import Path
from typing import Any

from sliding_force.bag.msgdefs import message_definition
from sliding_force.bag.suite import DESCRIPTION_TOPIC, in_namespace

HOST = "127.0.0.1"
DEFAULT_PORT = 8765  # Foxglove's default
LAYOUT = Path(__file__).resolve().parents[2] / "config" / "foxglove" / "sliding_force.json"


def layout(namespace: str = "/", source: Path = LAYOUT) -> dict[str, Any]:
    """The Foxglove layout ``source`` with every topic it names moved into ``namespace``
    (as the nodes resolve them there: ``/joint_states`` in ``arm1`` is ``/arm1/joint_states``)."""
    text = source.read_text()
    if namespace.strip("/"):
        doc = json.loads(text)
        panels = doc["configById"]
        for cfg in panels.values():
            if "topics" in cfg:
                cfg["topics"] = {in_namespace(t, namespace): v for t, v in cfg["topics"].items()}
            for path in cfg.get("paths", ()):
                topic, dot, rest = path["value"].partition(".")
                if topic.startswith("/") and dot:
                    path["value"] = in_namespace(topic, namespace) + dot + rest
        return doc
    return json.loads(text)


def write_layout(namespace: str, folder: Path | None = None) -> Path:
    """:func:`layout` for ``namespace`` as ``sliding_force_<ns>.json`` in ``folder`` (default
    the system's temporary folder: nothing of the user's is replaced); returns its path."""
    folder = Path(tempfile.gettempdir()) if folder is None else folder
    path = folder / f"sliding_force_{namespace.strip('/').replace('/', '_')}.json"
    path.write_text(json.dumps(layout(namespace), indent=2) + "\n")
    return path


class _Latched:
    """The server listener: a client's subscription to a latched channel re-sends its last
    message (to that channel's subscribers)."""

    def __init__(self, view: LiveView) -> None:
        self.view = view

    def on_subscribe(self, client: Any, channel: Any) -> None:
        self.view.resend(channel.topic)

    def on_unsubscribe(self, client: Any, channel: Any) -> None:
        pass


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
        self.latched = {t for t in topics if t.endswith(DESCRIPTION_TOPIC)}  # in any namespace
        self._last: dict[str, tuple[bytes, int]] = {}  # latched topic -> last (data, time)
        self._lock = threading.Lock()  # the server's thread calls resend()
        self.server = foxglove.start_server(name="sliding_force", host=host, port=port,
                                            context=self.context,
                                            server_listener=_Latched(self))

    @property
    def port(self) -> int:
        return self.server.port

    def write(self, topic: str, data: Any, log_time_ns: int) -> None:
        ch = self.channels.get(topic)
        if ch is None:
            return
        data = bytes(data)
        if topic in self.latched:
            with self._lock:
                self._last[topic] = (data, log_time_ns)
        ch.log(data, log_time=log_time_ns)

    def resend(self, topic: str) -> None:
        """Log the last message of latched ``topic`` again (a client just subscribed)."""
        with self._lock:
            last = self._last.get(topic)
        if last is not None:
            self.channels[topic].log(last[0], log_time=last[1])

    def close(self) -> None:
        self.server.stop()

