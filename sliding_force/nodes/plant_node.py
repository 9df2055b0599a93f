"""``plant_sim``: the arm, F/T sensor and environment of a scenario, as a ROS 2 node.

Publishes, once per control period, stamped epoch + k·T for sample k (the epoch, latched on
``~/epoch``, is 0 in lockstep, where the plant publishes ``/clock``, and the ROS time of sample
0 in realtime, so the stamps are the node's clock):
``joint_states`` (JointState: position rad, velocity rad/s, effort N·m being applied),
``ft_sensor/wrench`` (WrenchStamped, frame ``ft_sensor``, measured force N) and the ground
truth ``~/ground_truth/{wrench,deformation,deformation_rate,stiffness}``; in lockstep mode
also ``/clock``; with the last sample (or at divergence) the latched ``~/done`` (UInt64: the
index of the last sample published); ``~/markers`` and the latched ``robot_description``
for viewers (nodes/viz.py). Subscribes ``effort_controller/commands``
(Float64MultiArray, N·m per joint) and holds the last valid effort. ``fault.*`` parameters
inject sensor faults (dropout, noise burst, delay, NaN wrench samples) and an environment
stiffness step (core/faults.py, docs/reliability.md). See docs/nodes.md.
"""

from __future__ import annotations

import json
import math
import sys
import time
from collections import deque
from collections.abc import Callable
from typing import Any

from builtin_interfaces.msg import Time
from geometry_msgs.msg import Vector3Stamped, WrenchStamped
from rclpy.clock import Clock, ClockType
from rclpy.node import Node
from rosgraph_msgs.msg import Clock as ClockMsg
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64MultiArray, UInt64

from sliding_force.core import simulation
from sliding_force.core.faults import FaultInjector, SensorOutput
from sliding_force.core.kernel import layout
from sliding_force.core.lockstep import Handshake
from sliding_force.core.plant import Plant
from sliding_force.core.scene import drawn_surface
from sliding_force.core.schema import PLANT
from sliding_force.core.sensor import Sensor
from sliding_force.messages import SampleTimes, stamp_ns
from sliding_force.nodes import heap, params, runtime, warm, wire
from sliding_force.nodes.param_thread import ParameterThread
from sliding_force.nodes.stats import Deadlines, Histogram, WallPeriods, percentiles
from sliding_force.nodes.viz import PlantViz

EXIT_DIVERGED = 2
EXIT_NO_CONTROLLER = 1  # realtime: the controller never answered the first sample
# realtime: s from seeing the controller connected to publishing sample 0. The plant sees
# the controller's readers matched before the controller has matched the plant's writers;
# sample 0 sent in between waited for a resend (two processes: the first answer took
# 50-90 ms, and every stamp then trailed the clock by that much)
SETTLE_S = 0.5
UNDECLARED_DELAY = (  # logged once at the start of a realtime run of such a design
    "this design declares no actuation delay (simulation.actuation_delay_periods: 0): in "
    "realtime an effort that misses its period acts a period late, a delay it was not "
    "designed for (it may diverge); run it in lockstep, or use a design that declares one "
    "(config/example1_real_sensor.yaml)")


class PlantNode(Node):
    """Integrates the model one period per sample; all physics is in ``core``."""

    def __init__(self) -> None:
        # the parameter services answer from their own thread (nodes/param_thread.py)
        super().__init__(PLANT, start_parameter_services=False)
        self.param_thread: ParameterThread | None = None
        self._deferred: deque[Callable[[], None]] = deque()  # live sets, for the loop thread
        try:
            self._setup()
        except ValueError as exc:  # a parameter or a combination of them: one FATAL line
            raise runtime.fatal(self, exc) from None
        self.param_thread = ParameterThread(self)

    def _apply_sets(self) -> None:
        """Install the live parameter sets accepted since the last call (loop thread)."""
        while self._deferred:
            self._deferred.popleft()()

    def destroy_node(self) -> None:
        if self.param_thread is not None:
            self.param_thread.close()
            self.param_thread = None
        super().destroy_node()

    def _setup(self) -> None:
        self.specs = params.node_specs(PLANT)
        self.values: dict[str, Any] = params.declare_all(self, self.specs)
        self.scenario = params.scenario_of(self.values, PLANT)
        self.plant, _ = simulation.build_loop(self.scenario)
        warm.warm_up(self.scenario)  # the compiled kernel, before any sample
        self.faults = FaultInjector(self.scenario.faults, self.scenario.control_rate,
                                    self.scenario.sensor.delay_periods)
        self.mode, self.executor_kind = params.start_validation(
            self, self.specs, self.values, self._rebuild, self._deferred.append)
        self.finished: int | None = None
        self.x = self.plant.initial_state()
        self.k = 0
        self._last_out = -1  # index of the newest sample the sensor topics carried
        self.tau = (0.0, 0.0)  # the last valid effort command (N·m)
        self.applied = (0.0, 0.0)  # the effort acting over the last period
        self._answers: deque[tuple[int, tuple[float, float]]] = deque()  # (sample, effort)
        self.started = False
        self.handshake = Handshake(time.perf_counter)  # lockstep: which effort answers
        self.times = SampleTimes(self.scenario.control_rate)  # stamps; epoch set at the start
        self.deadlines = Deadlines(self.values["deadline_periods"]  # realtime: on time?
                                   or self.scenario.actuation_delay + 1)
        self.wall = WallPeriods(self.scenario.period, time.monotonic)  # realtime ticks
        self.rejected = 0
        self.unnamed = 0  # efforts naming no sample: matched by arrival order
        self._last_warn = -math.inf
        self._t_effort: float | None = None
        self.latency = Histogram()  # s, sample publish -> the effort answering it
        self.sensor_sent = 0  # joint state + wrench pairs published
        self.jitter = Histogram()  # s, |time between effort arrivals - period|
        self._wall0 = 0.0
        self._wall_end: float | None = None  # when the model finished (not the shutdown)
        self._first_answer_s: float | None = None  # realtime: sample 0 published -> answered
        self._connected_at: float | None = None  # monotonic s the controller was first seen
        self._t_sample0: float | None = None  # monotonic s sample 0 was taken (realtime)
        names = self.values["arm.joint_names"]
        self.joint_names = list(names)
        # the sensor messages as bytes, built once; each sample writes its stamp and values
        self._js = wire.CdrTemplate(
            JointState(name=self.joint_names, position=[0.0, 0.0], velocity=[0.0, 0.0],
                       effort=[0.0, 0.0]),
            [f"{f}[{i}]" for f in ("position", "velocity", "effort") for i in (0, 1)])
        self._w = wire.CdrTemplate(runtime.wrench_message(), ["wrench.force.x",
                                                              "wrench.force.y"])
        self._gt_w = wire.CdrTemplate(runtime.wrench_message(), ["wrench.force.x",
                                                                 "wrench.force.y"])
        self._gt_v = wire.CdrTemplate(runtime.vector3(Time(), "environment", (0.0, 0.0)),
                                      ["vector.x", "vector.y"])
        self._gt_m = wire.CdrTemplate(runtime.matrix2((0.0,) * 4),
                                      [f"data[{i}]" for i in range(4)])
        q = runtime.sensor_qos(self.mode, self.values["sensor_reliability"])
        self.pub_js = self.create_publisher(JointState, runtime.JOINT_STATES, q)
        self.pub_wrench = self.create_publisher(WrenchStamped, runtime.WRENCH, q)
        gt = "~/ground_truth/"
        self.pub_gt_wrench = self.create_publisher(WrenchStamped, gt + "wrench", q)
        self.pub_gt_xe = self.create_publisher(Vector3Stamped, gt + "deformation", q)
        self.pub_gt_dxe = self.create_publisher(Vector3Stamped, gt + "deformation_rate",
                                                q)
        self.pub_gt_k = self.create_publisher(Float64MultiArray, gt + "stiffness", q)
        self.pub_gt_contact = self.create_publisher(Vector3Stamped, gt + "contact", q)
        self._gt_listeners = runtime.Listeners([self.pub_gt_wrench, self.pub_gt_xe,
                                                self.pub_gt_dxe, self.pub_gt_k,
                                                self.pub_gt_contact])
        self.viz = PlantViz(self, self.plant.arm, self.values, self.scenario.control_rate,
                            self.mode, drawn_surface(self.scenario.environment))
        # ~/markers, robot_description
        self.pub_misses = self.create_publisher(UInt64, "~/deadline_misses", runtime.COMMAND_QOS)
        self.pub_done = self.create_publisher(UInt64, "~/done", runtime.LATCHED_QOS)
        self.pub_epoch = self.create_publisher(Time, runtime.EPOCH, runtime.LATCHED_QOS)
        self.pub_clock = (self.create_publisher(ClockMsg, runtime.CLOCK, runtime.CLOCK_QOS)
                          if self.mode == "lockstep" else None)
        self.sub_effort = self.create_subscription(Float64MultiArray, runtime.EFFORT,
                                                   self._on_effort, runtime.effort_qos(self.mode),
                                                   raw=True)
        self.steady = Clock(clock_type=ClockType.STEADY_TIME)
        self.create_timer(0.05, self._supervise, clock=self.steady)
        self.tick_timer = None
        self.get_logger().info(
            f"mode={self.mode} executor={self.executor_kind} "
            f"rate={self.scenario.control_rate:g} Hz "
            f"duration={self.scenario.duration:g} s; waiting for the controller")

    # -- parameters ---------------------------------------------------------------------
    def _rebuild(self, new: dict[str, Any], changed: set[str]):
        scen = params.scenario_of(new, PLANT)
        # build_scenario refuses a stiffness step whose environment would not be passive
        plant = Plant(self.plant.arm, Sensor(scen.sensor), scen.environment, scen.limits)

        def install() -> None:
            self.scenario, self.plant = scen, plant
            self.faults.set_params(scen.faults)

        return install

    @property
    def misses(self) -> int:
        """Realtime periods whose sample was not answered in time (``deadline_periods``)."""
        return self.deadlines.misses

    @property
    def n_samples(self) -> int:
        return int(round(self.scenario.duration * self.scenario.control_rate))

    # -- callbacks ----------------------------------------------------------------------
    def _on_effort(self, raw: bytes) -> None:
        data, answers = wire.effort(raw)
        stamp = (None if answers is None
                 else self.times.index(answers[0] * 1_000_000_000 + answers[1]))
        self.unnamed += stamp is None
        valid = len(data) == 2 and all(math.isfinite(v) for v in data)
        self.handshake.reply(valid, stamp)
        if not valid:
            self.rejected += 1
            now = time.monotonic()
            if now - self._last_warn > 1.0:
                self._last_warn = now
                self.get_logger().warning(
                    f"rejected effort command {list(data)!r}: expected 2 finite values (N·m); "
                    f"{self.rejected} rejected so far")
            if self._lockstep_answered():  # answers the sample; the held effort is kept
                self._step()
            return
        now = time.perf_counter()
        lat = self.deadlines.answered(now, stamp)
        if lat is not None:
            self.latency.add(lat)
        if self._t_effort is not None:
            self.jitter.add(abs(now - self._t_effort - self.scenario.period))
        self._t_effort = now
        self.tau = (float(data[0]), float(data[1]))
        self._answers.append((self.deadlines.answer_k, self.tau))
        if self.mode == "realtime" and self.started and self.tick_timer is None:
            self._start_ticks()  # the first answer arrived: periods start (no cold-start miss)
        elif self._lockstep_answered():
            self._step()

    def _lockstep_answered(self) -> bool:
        return (self.mode == "lockstep" and self.started and not self.values["paused"]
                and self.handshake.answered)

    def _start_ticks(self) -> None:
        """The answer to the first sample arrived: the world's clock runs from when that
        sample was taken (its stamp is the epoch), so every stamp is on the wall clock's grid;
        the periods that ended while it was answered are integrated at the first tick, with
        that answer held (a slow first answer costs deadlines, never the stamps)."""
        self._first_answer_s = time.perf_counter() - self._wall0  # sample 0 out -> answer
        self.wall.start(self._t_sample0)
        self.tick_timer = self.create_timer(self.scenario.period, self._tick, clock=self.steady)

    def _tick(self) -> None:
        """Realtime: one wall-clock period has passed, or more if this tick is late (the
        world does not wait: every period that ended is integrated, the effort held)."""
        if self.finished is not None:
            return
        self._apply_sets()
        if self.values["paused"]:
            self.wall.pause()
            return
        for _ in range(self.wall.due()):
            # the last sample (k = n_samples) is never integrated: its answer is not due
            if self.k < self.n_samples and self.deadlines.tick(self.k):
                self.pub_misses.publish(UInt64(data=self.misses))
            self._step()
            if self.finished is not None:
                return

    def _supervise(self) -> None:
        """Slow steady-clock timer: start the loop, resume lockstep after a pause."""
        if self.finished is not None:
            return
        self._apply_sets()
        if not self.started:
            if self.values["paused"] or not self._controller_connected():
                self._connected_at = None
                return
            now = time.monotonic()
            if self._connected_at is None:
                self._connected_at = now
            if self.mode == "realtime" and now - self._connected_at < SETTLE_S:
                return  # discovery completes both ways: sample 0 is not held up by it
            self.started = True
            self._wall0 = time.perf_counter()
            # stamps: model time in lockstep (the /clock published), else ROS time from now
            epoch = 0 if self.mode == "lockstep" else self.get_clock().now().nanoseconds
            self._t_sample0 = time.monotonic()  # realtime: the world's period 0 began
            self.times = SampleTimes(self.scenario.control_rate, epoch)
            self.pub_epoch.publish(stamp_ns(epoch))
            self.get_logger().info("controller connected: loop closed")
            if self.mode == "realtime" and self.scenario.actuation_delay == 0:
                self.get_logger().warning(UNDECLARED_DELAY)
            if not self._publish_sample():  # the sensor's delay line fills: nothing to answer
                self._step(until_published=True)
        elif self.mode == "lockstep" and not self.values["paused"]:
            hs = self.handshake
            if hs.ready:
                self._step()
            elif hs.stalled():
                self.get_logger().warning(
                    f"no effort answered sample {self.k} within {hs.stall_s:g} s; "
                    f"going on with the held effort ({hs.stalls} so far)")
                self._step()
        elif (self.mode == "realtime" and self.tick_timer is None
              and time.perf_counter() - self._wall0 > self.values["start_timeout"]):
            # the world never starts uncontrolled: no answer, no run
            self.get_logger().error(
                f"no effort answered the first sample within {self.values['start_timeout']:g} "
                "s (start_timeout) of the controller connecting; the world was not started")
            self.finished = EXIT_NO_CONTROLLER
            self._publish_done()

    def _controller_connected(self) -> bool:
        return (self.sub_effort.get_publisher_count() >= 1
                and self.pub_js.get_subscription_count() >= 1
                and self.pub_wrench.get_subscription_count() >= 1)

    # -- one sample -----------------------------------------------------------------------
    def _step(self, until_published: bool = False) -> None:
        """The effort answering sample k is held over [t_k, t_k+1]; then publish k+1.

        Lockstep (and, with ``until_published``, a realtime start whose first samples are
        still in the sensor's delay line): a sample that did not reach the sensor topics
        (dropout, delay filling) expects no answer, so the plant goes on at once with the
        held effort."""
        self._apply_sets()
        while self.finished is None:
            if self.k >= self.n_samples:
                self.finished, self._wall_end = 0, time.perf_counter()
                return
            sc = self.scenario
            # over [t_k, t_k+1] acts the newest answer to a sample <= k - d (d: the declared
            # actuation delay; 0: the answer to sample k, or the held one if it is late)
            due = self.k - sc.actuation_delay
            while self._answers and self._answers[0][0] <= due:
                self.applied = self._answers.popleft()[1]
            self.x = self.plant.advance(self.x, self.applied, sc.period,
                                        min(sc.integration_step, sc.period),
                                        self.faults.stiffness_factor(self.k))
            self.k += 1
            if (self._publish_sample() or self.values["paused"]
                    or (self.mode != "lockstep" and not until_published)):
                return

    def _publish_sample(self) -> bool:
        """Publish sample k (clock, sensor output through the fault injector, ground truth);
        True if the sensor topics got a sample (an answer is expected)."""
        sc, x = self.scenario, self.x
        F = self.plant.contact_force(x)
        reason = simulation.check_bounds(x, F, sc, self.plant)
        t = self.k * sc.period
        if reason:
            self.get_logger().error(
                f"model diverged at t={t:.6f} s: {reason}; state q=({x[0]:.6g}, {x[1]:.6g}) rad "
                f"dq=({x[2]:.6g}, {x[3]:.6g}) rad/s x_e=({x[4]:.6g}, {x[5]:.6g}) m "
                f"dx_e=({x[6]:.6g}, {x[7]:.6g}) m/s F=({F[0]:.6g}, {F[1]:.6g}) N")
            self.finished, self._wall_end = EXIT_DIVERGED, time.perf_counter()
            self._publish_done()
            return False
        Fm = self.plant.sensor.measure(F, self.k)
        stamp = stamp_ns(self.times.ns(self.k))
        if self.pub_clock is not None:  # lockstep: the epoch is 0, the stamp is model time
            self.pub_clock.publish(ClockMsg(clock=stamp))
        out, events = self.faults.apply(self.k, (x[0], x[1], x[2], x[3], *self.applied), Fm)
        for line in events:
            self.get_logger().warning(line)
        self.handshake.published(out is not None, None if out is None else out.k)
        if out is not None:
            self.deadlines.published(self.k, self.handshake.t_sample, out.k)
            self._publish_sensor(out)
            self._last_out = out.k
        if self.k >= self.n_samples:  # the last sample: its answer is not integrated
            self._publish_done()
        # the controller has its sample: the display and the ground truth follow, if watched
        self.viz.sample(self.k, x, Fm, stamp)
        read = self._gt_listeners
        if not read:
            return out is not None
        sec, nsec = stamp.sec, stamp.nanosec
        if read.read(self.pub_gt_wrench):
            read.publish(self.pub_gt_wrench, self._gt_w.fill(F[:2], sec, nsec))
        if read.read(self.pub_gt_xe):
            read.publish(self.pub_gt_xe, self._gt_v.fill((x[4], x[5]), sec, nsec))
        if read.read(self.pub_gt_dxe):
            read.publish(self.pub_gt_dxe, self._gt_v.fill((x[6], x[7]), sec, nsec))
        if read.read(self.pub_gt_k):
            read.publish(self.pub_gt_k, self._gt_m.fill(self.plant.stiffness_matrix(
                x, self.faults.stiffness_factor(self.k))))
        if read.read(self.pub_gt_contact):  # the unilateral contact's flags (1: touching)
            read.publish(self.pub_gt_contact, self._gt_v.fill(
                x[layout.X_CONTACT:layout.X_CONTACT + 2], sec, nsec))
        return out is not None

    def _publish_sensor(self, out: SensorOutput) -> None:
        """Joint state and wrench of sample ``out.k`` (with its own stamp)."""
        sec, nsec = self.times.parts(out.k)
        self.pub_js.publish(self._js.fill(out.joint[:6], sec, nsec))
        self.pub_wrench.publish(self._w.fill(out.wrench[:2], sec, nsec))
        self.sensor_sent += 1

    # -- end ------------------------------------------------------------------------------
    def _publish_done(self) -> None:
        """Latched: the run is over; the data is the index (stamp) of the last sample the
        sensor topics carried (with a sensor delay, older than the model's last sample):
        the controller goes idle once it answered that one."""
        self.pub_done.publish(UInt64(data=max(0, self._last_out)))

    def summary(self) -> dict[str, Any]:
        T = self.scenario.period
        end = self._wall_end if self._wall_end is not None else time.perf_counter()
        wall = end - self._wall0 if self.started else 0.0
        model = self.k * T
        return {
            "mode": self.mode, "executor": self.executor_kind, "samples": self.k + 1,
            "model_time_s": model, "wall_time_s": wall,
            "realtime_factor": model / wall if wall > 0 else None,
            "deadline_misses": self.misses if self.mode == "realtime" else None,
            "deadline_periods": self.deadlines.periods if self.mode == "realtime" else None,
            "deadline_met_pct": (100.0 * (1.0 - self.misses / self.k)
                                 if self.mode == "realtime" and self.k else None),
            "late_ticks": self.wall.late_ticks if self.mode == "realtime" else None,
            "first_answer_us": (None if self._first_answer_s is None
                                else self._first_answer_s * 1e6),
            "caught_up_periods": self.wall.caught_up if self.mode == "realtime" else None,
            "rejected_commands": self.rejected, "unnamed_efforts": self.unnamed,
            "cpu_s": time.process_time(),
            "latency_us": percentiles(self.latency, 1e6),
            "effort_period_jitter_us": percentiles(self.jitter, 1e6),
            "faults": dict(self.faults.counts), "lockstep_stalls": self.handshake.stalls,
            "gc_pause_us": percentiles(heap.PAUSES.hist, 1e6),
            # messages published per topic (`run` checks what arrived)
            "published": {self.pub_js.topic_name: self.sensor_sent,
                          self.pub_wrench.topic_name: self.sensor_sent,
                          **self._gt_listeners.sent()},
        }

    def on_shutdown(self) -> None:
        if self.finished is not None and not runtime.flush_publishers(self):
            self.get_logger().warning("some subscribers did not acknowledge the last samples")
        s = self.summary()
        self.get_logger().info("summary: " + json.dumps(s))  # `run` reads this line
        if self.mode == "realtime" and self.k:
            self.get_logger().info(
                f"{self.misses} deadline misses in {self.k} periods "
                f"({s['deadline_met_pct']:.2f} % on time within "
                f"{self.deadlines.periods} period{'s' if self.deadlines.periods > 1 else ''})")


def main(args: list[str] | None = None) -> int:
    return runtime.run_node(PlantNode, args)


if __name__ == "__main__":
    sys.exit(main())
