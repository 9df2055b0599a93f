"""A node's parameter services (and its other services) on their own thread, off the 1 kHz
loop's path.

rmw_fastrtps answers a service request only once the client's response reader is matched:
``rmw_send_response`` waits up to the response writer's ``max_blocking_time`` (Fast DDS:
100 ms) for it (rmw_fastrtps_shared_cpp/src/rmw_response.cpp, jazzy). Every ``ros2 param``
invocation is a new DDS participant whose first requests arrive before discovery has matched
its readers, so each answer held the executor thread, the loop's, for up to 0.1 s: three
calls stalled a realtime loop ≈ 0.3 s, and the controller went safe (issue 26). Here the
services of ``node`` (the standard names ``<node>/get_parameters`` … in its namespace) are
served by rclpy's own ``ParameterService`` on a hidden helper node spun by a thread of its
own; the node is created with ``start_parameter_services=False``. The parameter values
themselves stay the node's (rclpy's storage is read and written under the GIL); what a set
changes in the model is installed by the loop's thread at its next sample
(``nodes.params.on_set_callback`` with ``defer``).
"""

from __future__ import annotations

import threading
from typing import Any

from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node
from rclpy.parameter_service import ParameterService


class _ServedFor:
    """What ``ParameterService`` sees as its node: the helper creates the services, under the
    served node's name, and the served node answers them."""

    def __init__(self, served: Node, helper: Node) -> None:
        self._served, self._helper = served, helper

    def get_name(self) -> str:
        return self._served.get_name()

    def create_service(self, *args: Any, **kwargs: Any) -> Any:
        return self._helper.create_service(*args, **kwargs)

    def __getattr__(self, name: str) -> Any:
        return getattr(self._served, name)


class ParameterThread:
    """Serve ``node``'s parameter services from a thread; :meth:`close` stops it."""

    def __init__(self, node: Node) -> None:
        self.helper = Node(f"_{node.get_name()}_parameters", namespace=node.get_namespace(),
                           context=node.context, start_parameter_services=False,
                           enable_rosout=False)
        self._for = _ServedFor(node, self.helper)  # ParameterService keeps a weak reference
        self.service = ParameterService(self._for)
        self.executor = SingleThreadedExecutor(context=node.context)
        self.executor.add_node(self.helper)
        self._stop = threading.Event()
        self.thread = threading.Thread(target=self._spin, name="parameter_services",
                                       daemon=True)
        self.thread.start()

    def serve(self, srv_type: Any, name: str, callback: Any) -> Any:
        """Another of the served node's services, ``name`` relative to it (``release`` is
        ``<node>/release``), answered from this thread: ``callback`` must only hand work to
        the loop's thread."""
        full = f"{self._for.get_fully_qualified_name()}/{name}"
        return self.helper.create_service(srv_type, full, callback)

    def _spin(self) -> None:
        # long waits: an idle node's thread costs no CPU (close() wakes it)
        while not self._stop.is_set() and self.helper.context.ok():
            try:
                self.executor.spin_once(timeout_sec=5.0)
            except Exception:  # the context is shutting down under us
                if self._stop.is_set() or not self.helper.context.ok():
                    return
                raise

    def close(self) -> None:
        """Stop the thread; a thread still inside a service call is left to end with the
        process (a daemon), never waited for (Ctrl-C must not hang on it)."""
        self._stop.set()
        self.executor.wake()
        self.thread.join(0.5)
        if self.thread.is_alive():
            return
        self.executor.shutdown(timeout_sec=0.2)
        self.helper.destroy_node()
