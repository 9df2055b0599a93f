"""One `run`: the two node processes (or the composed one), the monitor node, start,
progress and stop."""

from __future__ import annotations

import os
import signal
import sys
import time
from pathlib import Path
from typing import Any

import rclpy
from rclpy.parameter import Parameter
from rclpy.parameter_client import AsyncParameterClient
from rclpy.signals import SignalHandlerOptions

from sliding_force.bag.suite import in_namespace
from sliding_force.cli.launcher import NodeProcess, ros_env
from sliding_force.cli.monitor import (
    Monitor,
    Sinks,
    open_recorder,
    recorded_topics,
    undelivered,
)
from sliding_force.core.scenario import Scenario
from sliding_force.core.schema import CONTROLLER, PLANT
from sliding_force.core.summary import SimResult

STARTUP_TIMEOUT = 60.0  # s of wall time for the processes to start and the loop to close
DRAIN_TIMEOUT = 2.0  # s to receive the last samples after the plant finished
GRACE_S = 0.3  # s between a node's death and stopping the others (their watchdogs act)


MONITOR_NICE = 10  # realtime: the measuring process takes the CPU the loop leaves


def yield_to_the_loop(nice: int = MONITOR_NICE) -> None:
    """Lower this process's CPU priority (every thread, and those it starts later; the
    node processes, already started, keep theirs): on a shared core the loop it measures
    comes first. Its readers buffer (keep-last 5000, best effort), so it catches up when
    the loop is idle. Raising ``nice`` needs no privilege."""
    tasks = "/proc/self/task"
    for tid in map(int, os.listdir(tasks) if os.path.isdir(tasks) else ()):
        try:
            now = os.getpriority(os.PRIO_PROCESS, tid)
            os.setpriority(os.PRIO_PROCESS, tid, max(now, nice))
        except OSError:  # a thread that ended, or a platform without per-thread nice
            pass


def _err(msg: str) -> None:
    print(msg, file=sys.stderr, flush=True)


class Session:
    def __init__(self, scenario: Scenario, params_file: Path, mode: str,
                 record: str | None = None, full: bool = False, composed: bool = False,
                 namespace: str = "/", foxglove: int | None = None) -> None:
        self.scenario, self.params_file, self.mode, self.record = (
            scenario, params_file, mode, record)
        self.foxglove = foxglove  # port of the live Foxglove WebSocket, or None
        self.namespace = "/" + namespace.strip("/")
        self.full = full  # monitor every column (not only what summary() needs)
        self.composed = composed  # both nodes in one process (nodes/composed.py)
        self.nodes: dict[str, NodeProcess] = {}
        self.failure = ""
        self.metrics: dict | None = None  # summary() of the run, set by run()
        # lockstep topics short of what their node published: topic -> [arrived, published]
        self.undelivered: dict[str, list[int]] = {}
        self.published: dict[str, int] = {}  # the nodes' own counts, per topic

    def run(self) -> tuple[int, SimResult | None]:
        """(exit code, result or None); ``self.metrics`` then holds its summary. The result's
        time series is empty unless ``full`` (the bag has it). Never leaves a child process
        behind."""
        os.environ.setdefault("AMENT_PREFIX_PATH", ros_env()["AMENT_PREFIX_PATH"])
        rclpy.init(args=[], signal_handler_options=SignalHandlerOptions.NO)
        recorder = None
        monitor = None
        code = 0
        result = None
        try:
            if self.record:
                recorder = open_recorder(self.record, self.scenario, self.namespace)
                _err(f"run: recording to {self.record}" if recorder else
                     "run: recording unavailable (sliding_force.bag.writer not importable)")
            if self.foxglove is not None:
                from sliding_force.cli.live_view import HOST, LiveView, write_layout

                view = LiveView(self.foxglove, recorded_topics(self.namespace))
                recorder = Sinks(recorder, view)  # the bag (if any) and the WebSocket
                _err(f"run: Foxglove WebSocket on ws://{HOST}:{view.port}")
                if self.namespace != "/":
                    where = write_layout(self.namespace)
                    _err(f"run: Foxglove layout for {self.namespace}: {where} (Layouts → "
                         "Import from file)")
            monitor = Monitor(self.scenario, recorder, self.full, self.mode, self.namespace)
            from sliding_force.nodes.runtime import make_executor

            executor = make_executor("events")
            executor.add_node(monitor)
            from sliding_force.nodes import heap

            heap.freeze()  # no long collector pauses in the process that takes the metrics
            args = ["--params-file", str(self.params_file)]
            if self.namespace != "/":
                # /clock stays global by convention: a lockstep suite keeps its own
                args += ["-r", f"__ns:={self.namespace}", "-r", "/clock:=clock"]
            if self.composed:
                proc = NodeProcess("sliding_force_composed", args, echo=self._echo)
                self.nodes = {CONTROLLER: proc, PLANT: proc}
            for name in (CONTROLLER, PLANT):
                if name not in self.nodes:
                    self.nodes[name] = NodeProcess(name, args, echo=self._echo)
            if self.mode == "realtime":
                yield_to_the_loop()
            code = self._loop(executor, monitor)
            self._stop_all()
            data = monitor.finish()
            if self.mode == "lockstep":
                self.undelivered = self._undelivered(monitor)
            missing = max(0, getattr(self, "expected", 0) - monitor.stream.rows)
            if code == 0 or self.nodes[PLANT].diverged:
                result = build_result(self.scenario, data, self.nodes, missing,
                                      dict(monitor.received), monitor.max_held,
                                      self.published, self.undelivered)
                self.metrics = monitor.stream.summary(result)
        except KeyboardInterrupt:
            _err("\nrun: interrupted; stopping the nodes")
            code = 130
        finally:
            self._stop_all()
            if recorder is not None:
                recorder.close()
            if monitor is not None:
                monitor.destroy_node()
            rclpy.try_shutdown()
        if self.failure:
            _err(self.failure)
        return code, result

    def _undelivered(self, monitor: Monitor) -> dict[str, list[int]]:
        """Every lockstep stream is reliable, so a topic of which fewer messages arrived than
        its node published lost them in the transport (seen on a starved 2-core box: a
        writer's messages stop arriving mid-run and are not repaired within seconds); what
        is computed from it covers only what arrived. Each is named on stderr; the nodes' counts
        are kept in ``published``."""
        procs = {id(n): n for n in self.nodes.values()}.values()  # composed: one process
        self.published = {topic: n for proc in procs for summ in proc.summaries.values()
                          for topic, n in (summ.get("published") or {}).items()}
        short = undelivered(monitor.arrived(), self.published)
        for topic, (got, sent) in short.items():
            _err(f"run: {topic}: {got} of the {sent} messages published arrived (the DDS "
                 f"transport did not deliver the rest within {DRAIN_TIMEOUT:g} s); the "
                 "metrics from it cover those only")
        return short

    def _echo(self, name: str, line: str) -> None:
        _err(f"[{name}] {line}")

    def _dead(self) -> NodeProcess | None:
        for n in self.nodes.values():
            if n.poll() is not None:
                return n
        return None

    def _fail(self, node: NodeProcess, what: str) -> int:
        node.wait_output()
        lines = "\n".join(f"    {ln}" for ln in node.tail) or "    (no output)"
        self.failure = (f"run: {node.name} {what} ({node.describe_exit()}) at model t = "
                        f"{self._t():.3f} s; its last output:\n{lines}")
        return 1

    def _t(self) -> float:
        return max(0, self._monitor.last_k) / self.scenario.control_rate

    def _loop(self, executor, monitor: Monitor) -> int:
        from sliding_force.nodes.runtime import spin_for  # rclpy's messages: after set-up

        self._monitor = monitor
        T_end = self.scenario.duration
        t0 = time.monotonic()
        unpaused = closed = False
        client = AsyncParameterClient(monitor, in_namespace(f"/{PLANT}", self.namespace))
        future = None
        connected_at = None
        last_progress = 0.0
        tty = sys.stderr.isatty()
        plant = self.nodes[PLANT]
        while True:
            spin_for(executor, 0.02)
            now = time.monotonic()
            dead = self._dead()
            if dead is not None and not (dead is plant and dead.poll() in (0, 2)):
                # Let the survivor's fail-safe act (and be recorded) before stopping it.
                grace_end = time.monotonic() + GRACE_S
                while time.monotonic() < grace_end:
                    spin_for(executor, 0.01)
                return self._fail(dead, "died")
            if dead is plant:
                break
            if not unpaused:
                if connected_at is None and monitor.connected() and client.services_are_ready():
                    connected_at = now
                if connected_at is not None and now - connected_at > 0.3 and future is None:
                    future = client.set_parameters([Parameter("paused", value=False)])
                if future is not None and future.done():
                    res = future.result()
                    if res is None or not res.results[0].successful:
                        self.failure = "run: could not start the plant (set paused=false failed)"
                        return 1
                    unpaused = True
            if not closed and monitor.loop_closed():
                closed = True
                _err(f"run: loop closed ({self.mode}); running {T_end:g} s of model time")
            if not closed and now - t0 > STARTUP_TIMEOUT:
                self.failure = (f"run: the loop did not close within {STARTUP_TIMEOUT:g} s "
                                "(nodes up but no effort seen)")
                return 1
            if closed and now - last_progress > (0.25 if tty else 2.0):
                last_progress = now
                msg = f"run: t = {self._t():7.3f} / {T_end:g} s"
                if tty:
                    print("\r" + msg, end="", file=sys.stderr, flush=True)
                else:
                    _err(msg)
        if tty:
            print(file=sys.stderr)
        plant.wait_output()
        if plant.diverged:
            _err(f"run: the model diverged at t = {plant.diverged[0]:.4f} s: "
                 f"{plant.diverged[1]}")
        n_last = int(round((plant.diverged[0] if plant.diverged else T_end)
                           * self.scenario.control_rate)) - (1 if plant.diverged else 0)
        # drain: until every topic has all samples, or nothing arrived for DRAIN_TIMEOUT s
        self.expected = n_last + 1
        last_total, last_change = -1, time.monotonic()
        while time.monotonic() - last_change < DRAIN_TIMEOUT:
            spin_for(executor, 0.02)
            if all(n > n_last for n in monitor.received.values()):
                break
            # efforts keep coming once the controller's watchdog sends the safe effort:
            # only the other topics say whether samples are still in flight
            total = sum(n for k, n in monitor.received.items() if k != "tau")
            if total != last_total:
                last_total, last_change = total, time.monotonic()
        if self.nodes[CONTROLLER] is not plant and self.nodes[CONTROLLER].poll() is not None:
            return self._fail(self.nodes[CONTROLLER], "died")
        return 0

    def _stop_all(self) -> None:
        """Stop the children; a second Ctrl-C meanwhile must not leave one behind."""
        previous = signal.signal(signal.SIGINT, signal.SIG_IGN)
        try:
            for name in (PLANT, CONTROLLER):
                node = self.nodes.get(name)
                if node is not None:
                    node.stop()
        finally:
            signal.signal(signal.SIGINT, previous)


def build_result(scenario: Scenario, data: Any, nodes: dict[str, NodeProcess],
                 missing: int, received: dict[str, int] | None = None,
                 buffered_max: int = 0, published: dict[str, int] | None = None,
                 undelivered: dict[str, list[int]] | None = None) -> SimResult:
    plant = nodes[PLANT]
    div = plant.diverged
    ps = plant.summaries.get(PLANT) or {}
    res = SimResult(scenario, data, div is not None, div[0] if div else None,
                    div[1] if div else "", float(ps.get("wall_time_s") or 0.0))
    keys = ("mode", "executor", "deadline_misses", "deadline_periods", "deadline_met_pct",
            "latency_us", "effort_period_jitter_us", "realtime_factor", "late_ticks",
            "caught_up_periods", "rejected_commands", "unnamed_efforts", "gc_pause_us")
    cs = nodes[CONTROLLER].summaries.get(CONTROLLER) or {}
    layout = "composed" if nodes[CONTROLLER] is plant else "processes"
    res.extra["ros"] = {k: ps.get(k) for k in keys} | {
        "controller": {k: cs.get(k) for k in ("samples", "skipped", "dropped", "safe_events",
                                              "watchdog_stalls", "gc_pause_us",
                                              "joint_states_decoded_in_full")},
        "incomplete_samples": missing, "received": received or {}, "layout": layout,
        "buffered_max": buffered_max,  # most samples + messages run held at once
        "published": published or {},  # lockstep: messages per topic, the nodes' counts
        "undelivered": undelivered or {}}  # lockstep topics short: [arrived, published]
    return res
