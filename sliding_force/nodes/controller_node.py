"""``sliding_force_controller``: the sliding-mode force law of ``core.law`` as a ROS 2 node.

Subscribes ``joint_states`` and ``ft_sensor/wrench``; when both carry the same stamp (one
sample), runs ``controller.update`` once and publishes ``effort_controller/commands``
(Float64MultiArray, N·m per joint) and its state on ``~/state/...`` (see docs/nodes.md);
``~/state/desired_force`` is the force asked for the sample's own time (the profile, a live
change crossing over, or the override), not the law's internal, predicted one.
A sample's index k (and model time k·T) follows from its stamp and the plant's latched
epoch (``plant_sim/epoch``, messages.SampleTimes; without one, the first sample's stamp is
the epoch); the period is ``simulation.control_rate``.
``~/reference`` (WrenchStamped, force.x/y in N) overrides the reference profile until
``reference_timeout_periods`` samples pass without a new message.

Fail-safe (docs/reliability.md): a sample with a non-finite or impossible value is dropped
and counted; a watchdog on a steady clock (started by the first input) sends the safe effort
(``safety.safe_mode``) when an input has not been refreshed for ``safety.timeout_periods``
periods, publishes ``/diagnostics``, and hands back to the law, blended, when data returns
(the state machine is ``core.failsafe.FailSafe``). The effort always passes the saturation
and rate limit last (core/safety.py). When the plant's latched ``plant_sim/done`` says the
run is over and its last sample was answered, the controller goes idle: zero effort once,
no watchdog; it exits if ``exit_when_plant_done``.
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
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from geometry_msgs.msg import Vector3Stamped, WrenchStamped
from rclpy.clock import Clock, ClockType
from rclpy.node import Node
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64MultiArray, String, UInt64
from std_srvs.srv import Trigger

from sliding_force.bag import cdr
from sliding_force.core import simulation
from sliding_force.core.failsafe import FailSafe
from sliding_force.core.law import Reference, Sample
from sliding_force.core.pairing import Paired, Pairing
from sliding_force.core.reference import ReferenceSignal
from sliding_force.core.safety import input_problem
from sliding_force.core.schema import CONTROLLER
from sliding_force.messages import SampleTimes
from sliding_force.nodes import heap, params, runtime, warm, wire
from sliding_force.nodes.param_thread import ParameterThread
from sliding_force.nodes.stats import Histogram, percentiles

# Initial values of the estimator state and the derivative filter: fixed at start
# (SlidingForceController.set_params keeps the running state), so a live set is refused.
RESTART_ONLY = ("controller.K_e_hat", "controller.D_k", "controller.force_rate_cutoff_hz")


class ControllerNode(Node):
    """Callbacks store the newest joint state and wrench; a complete sample runs the law."""

    def __init__(self) -> None:
        # the parameter services answer from their own thread (nodes/param_thread.py)
        super().__init__(CONTROLLER, start_parameter_services=False)
        self.param_thread: ParameterThread | None = None
        self._deferred: deque[Callable[[], None]] = deque()  # live sets, for the loop thread
        try:
            self._setup()
        except ValueError as exc:  # a parameter or a combination of them: one FATAL line
            raise runtime.fatal(self, exc) from None
        self.param_thread = ParameterThread(self)
        self.param_thread.serve(Trigger, "release", self._on_release)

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
        self.specs = params.node_specs(CONTROLLER)
        self.values: dict[str, Any] = params.declare_all(self, self.specs)
        self.scenario = params.scenario_of(self.values, CONTROLLER)
        _, self.ctrl = simulation.build_loop(self.scenario)
        warm.warm_up(self.scenario)  # the compiled kernel, before any sample
        self.reference = ReferenceSignal(self.scenario.reference)
        self.mode, self.executor_kind = params.start_validation(
            self, self.specs, self.values, self._rebuild, self._deferred.append)
        names = self.values["arm.joint_names"]
        self.joint_names = tuple(names)
        self._js_reader = cdr.JointStateReader(names)  # raw joint_states: q, dq by name
        # joint state and wrench halves matched by stamp (a joint state k+1 arriving before
        # wrench k must not replace joint state k: a skipped sample breaks the Ḟ_s difference)
        self.pairing = Pairing(1.0e9 / self.scenario.control_rate)
        self.times: SampleTimes | None = None  # from the plant's epoch (or the first sample)
        self._last_k = -1
        self._last_stamp: int | None = None  # ns, the stamp of the newest sample run
        self._override: Reference | None = None
        self._override_left = 0
        self.samples = 0
        self.dropped = 0  # samples refused by the input guard
        self.finished: int | None = None
        self.stopping = False  # set by runtime.run_nodes on SIGINT / SIGTERM
        self.idle = False  # the plant said the run is over; nothing more is sent
        self._done_at: int | None = None  # the plant's last sample, once it said so
        self.failsafe = FailSafe(self.scenario.safety, self.scenario.period,
                                 self.mode == "realtime", time.monotonic)
        self.compute = Histogram()  # bounded: constant memory over any run length
        # realtime: a wrench's stamp against this node's ROS clock (the wall clock) at receipt
        self.stamp_age = Histogram() if self.mode == "realtime" else None
        self.pub_effort = self.create_publisher(Float64MultiArray, runtime.EFFORT,
                                                runtime.command_qos(self.mode))
        self._effort_msg = wire.EffortTemplate(2)  # bytes, reused; names its sample
        self._matrix = wire.CdrTemplate(runtime.matrix2((0.0,) * 4),
                                        [f"data[{i}]" for i in range(4)])
        self._vector = wire.CdrTemplate(runtime.vector3(Time(), runtime.SENSOR_FRAME,
                                                        (0.0, 0.0)), ["vector.x", "vector.y"])
        st, q = "~/state/", runtime.sensor_qos(self.mode, self.values["sensor_reliability"])
        self.pub_s = self.create_publisher(Vector3Stamped, st + "sliding_surface", q)
        self.pub_fd = self.create_publisher(Vector3Stamped, st + "desired_force", q)
        self.pub_task = self.create_publisher(Vector3Stamped, st + "task", q)
        self.pub_dfs = self.create_publisher(Vector3Stamped, st + "force_rate", q)
        self.pub_err = self.create_publisher(Vector3Stamped, st + "estimator_error", q)
        self.pub_khat = self.create_publisher(Float64MultiArray, st + "stiffness_estimate", q)
        self.pub_dk = self.create_publisher(Float64MultiArray, st + "uncertainty_bound", q)
        self._state_listeners = runtime.Listeners([self.pub_s, self.pub_fd, self.pub_task,
                                                   self.pub_dfs, self.pub_err, self.pub_khat,
                                                   self.pub_dk])
        self.pub_phase = self.create_publisher(String, st + "phase", runtime.LATCHED_QOS)
        self._phase: str | None = None  # the last published phase
        self.pub_diag = self.create_publisher(DiagnosticArray, runtime.DIAGNOSTICS, 10)
        self._steady = Clock(clock_type=ClockType.STEADY_TIME)
        self._watchdog = None  # created by the first input: no 1 kHz timer while nothing runs
        self.create_timer(1.0, self._publish_diagnostics, clock=self._steady)
        sq = runtime.sensor_sub_qos(self.mode)
        self.create_subscription(JointState, runtime.JOINT_STATES, self._on_joint_states, sq,
                                 raw=True)
        self.create_subscription(WrenchStamped, runtime.WRENCH, self._on_wrench, sq, raw=True)
        self.create_subscription(WrenchStamped, "~/reference", self._on_reference,
                                 runtime.SENSOR_SUB_QOS)
        self.create_subscription(UInt64, runtime.PLANT_DONE, self._on_plant_done,
                                 runtime.LATCHED_QOS)
        self.create_subscription(Time, runtime.PLANT_EPOCH, self._on_epoch, runtime.LATCHED_QOS)
        self.get_logger().info(f"mode={self.mode} executor={self.executor_kind}; waiting for "
                               f"{self.resolve_topic_name(runtime.JOINT_STATES)} and "
                               f"{self.resolve_topic_name(runtime.WRENCH)}")

    def _rebuild(self, new: dict[str, Any], changed: set[str]):
        # initial estimator/filter state (schema restart_only): set_params keeps the running one
        fixed = [s.name for s in self.specs if s.restart_only and s.name in changed]
        if fixed:
            raise ValueError(f"{', '.join(fixed)}: initial state of the estimator/filter, "
                             "fixed at start; restart the node to change it")
        scen = params.scenario_of(new, CONTROLLER)

        def install() -> None:
            self.ctrl.set_params(scen.law_params)  # the selected law's parameters, blended
            self.ctrl.set_safety(scen.safety)
            self.failsafe.set_params(scen.safety)
            if scen.reference != self.scenario.reference:  # crossed over from the old one
                now = max(self._last_k, 0) * self.scenario.period + self.ctrl.lead_time
                self.reference = self.reference.change(scen.reference, now)
            self.scenario = scen

        return install

    # -- callbacks: convert and store ---------------------------------------------------
    def _on_joint_states(self, raw: bytes) -> None:
        try:
            sec, nsec, q, dq = self._js_reader.read(raw)
        except (ValueError, IndexError):
            self.get_logger().warning("joint_states without the arm's joints; ignored",
                                      throttle_duration_sec=1.0)
            return
        sf = self.scenario.safety
        why = (input_problem(q, 1e3, "joint position")
               or input_problem(dq, sf.max_joint_speed, "joint speed"))
        if why:
            self._drop(why)
            return
        self._fresh("joint_states")
        self._run(self.pairing.joint(sec * 1_000_000_000 + nsec, (q, dq)))

    def _on_wrench(self, raw: bytes) -> None:
        sec, nsec, fx, fy = wire.wrench_force(raw)
        why = input_problem((fx, fy), self.scenario.safety.max_force, "force")
        if why:
            self._drop(why)
            return
        self._fresh("wrench")
        stamp = sec * 1_000_000_000 + nsec
        if self.stamp_age is not None:
            self.stamp_age.add((time.time_ns() - stamp) * 1e-9)
        self._run(self.pairing.wrench(stamp, (fx, fy)))

    def _on_reference(self, msg: WrenchStamped) -> None:
        if self._override is None:
            self.get_logger().info("~/reference: overriding the reference profile")
        self._override = Reference((msg.wrench.force.x, msg.wrench.force.y))
        self._override_left = self.values["reference_timeout_periods"]

    def _on_plant_done(self, msg: UInt64) -> None:
        """The plant's run is over after sample ``msg.data``: idle once it is answered."""
        self._done_at = int(msg.data)
        if self._last_k >= self._done_at:
            self._go_idle()

    def _on_epoch(self, msg: Time) -> None:
        """The plant's epoch (ns of ROS time at sample 0): the stamps' origin. It may come
        after the first samples (another topic); it is never later than their stamps, so
        the indices only move forward."""
        self.times = SampleTimes(self.scenario.control_rate,
                                 msg.sec * 1_000_000_000 + msg.nanosec)

    def _fresh(self, name: str) -> None:
        self.failsafe.fresh(name)
        if self._watchdog is None and not self.idle:
            self._watchdog = self.create_timer(self.failsafe.tick_s, self._on_watchdog,
                                               clock=self._steady)

    # -- samples ---------------------------------------------------------------------------
    def _run(self, got: Paired | None) -> None:
        """A sample the pairing completed (None: none): run it unless the run is over."""
        if got is None or self.idle:
            return
        if self.times is None:  # no epoch from a plant (yet): model time starts here
            self.times = SampleTimes(self.scenario.control_rate, got.stamp)
        k = self.times.index(got.stamp)
        self._last_stamp = got.stamp
        if got.skipped:
            # samples lost: the law's derivatives use the stamps, so the next Ḟ_s is the
            # slope over the gap (kernel/law.py, differentiate)
            self.get_logger().warning(f"samples {k - got.skipped}..{k - 1} never arrived",
                                      throttle_duration_sec=1.0)
        (q, dq), F = got.joint, got.wrench
        self._step(k, q, dq, F)
        if self._done_at is not None and k >= self._done_at:
            self._go_idle()

    def _step(self, k: int, q: tuple[float, float], dq: tuple[float, float],
              F: tuple[float, float]) -> None:
        """One sample: read -> core -> write (live parameter sets first)."""
        self._apply_sets()
        self._last_k = k
        t = k * self.scenario.period
        c0 = time.perf_counter()
        if self.failsafe.safe:
            why = self.failsafe.resume()
            self.get_logger().info(f"inputs fresh again after {why}: resuming")
            self._publish_diagnostics()
        override = self._override_now()
        ref = override or self.reference(t + self.ctrl.lead_time)  # when the effort acts
        out = self.ctrl.update(t, Sample(q, dq, F), ref)
        tau = self.failsafe.blend(out.tau)
        if not all(map(math.isfinite, tau)):  # never reaches the actuators
            self._drop("non-finite effort from the law")
            tau = (0.0, 0.0)
        self._send(tau)
        self.compute.add(time.perf_counter() - c0)
        self.samples += 1
        if self.ctrl.phase != self._phase:
            self._phase_changed(t)
        read = self._state_listeners
        if not read:
            return
        sec, nsec = divmod(self._last_stamp, 1_000_000_000)
        # F_d as asked for this sample's own time t_k (the override, or the profile with any
        # live change), not the law's internal one (taken a prediction lead ahead, with the
        # damping injected through the reference: ControlOutput.F_d)
        asked = override.F_d if override is not None else self.reference(t).F_d
        for pub, v in ((self.pub_s, out.s), (self.pub_fd, asked), (self.pub_dfs, out.dF_s),
                       (self.pub_err, out.estimator_error), (self.pub_task, out.task)):
            if read.read(pub):  # only what someone reads: each publish costs ~20 µs
                read.publish(pub, self._vector.fill(v, sec, nsec))
        for pub, m in ((self.pub_khat, out.K_hat), (self.pub_dk, out.D_k)):
            if read.read(pub):
                read.publish(pub, self._matrix.fill(m))

    def _phase_changed(self, t: float) -> None:
        """The task entered another phase at model time t (s): latched on ~/state/phase,
        and logged (with where it located the surface, at a contact)."""
        old, self._phase = self._phase, self.ctrl.phase
        self.pub_phase.publish(String(data=self._phase))
        if old is None:
            return
        where = ""
        if self._phase == "contact":
            xs = self.ctrl.located_surface
            where = f" (surface located at [{xs[0] * 1e3:.3f}, {xs[1] * 1e3:.3f}] mm)"
        self.get_logger().info(f"task: {old} -> {self._phase} at t = {t:.3f} s{where}")

    def _on_release(self, request: Trigger.Request, response: Trigger.Response
                    ) -> Trigger.Response:
        """~/release (std_srvs/Trigger), on the services' thread: the task lets go at the
        loop thread's next sample (core.controller.SampledController.release)."""
        why = self.ctrl.release_refused()
        response.success = why is None
        if why is None:
            self._deferred.append(self._release)
            response.message = f"release asked in phase {self.ctrl.phase}"
        else:
            response.message = why
        return response

    def _release(self) -> None:
        self.ctrl.release()
        self.get_logger().info(f"~/release: letting go (phase {self.ctrl.phase})")

    # -- fail-safe ------------------------------------------------------------------------
    def _send(self, tau: tuple[float, float]) -> None:
        """Publish ``tau`` (N·m), naming the newest sample run (the one it answers, or for
        the safe and idle efforts the last one seen)."""
        self.failsafe.sent(tau)
        last = self._last_stamp
        stamp = divmod(last, 1_000_000_000) if last is not None else (None, 0)
        self.pub_effort.publish(self._effort_msg.fill(tau, *stamp))

    def _drop(self, why: str) -> None:
        self.dropped += 1
        self.get_logger().warning(f"sample dropped: {why} ({self.dropped} so far)",
                                  throttle_duration_sec=1.0)

    def _on_watchdog(self) -> None:
        """Steady-clock tick: a stale input sends the safe effort (core.failsafe). Not once
        this process is being stopped (Ctrl-C of a launch stops the plant too: its silence
        is then no fault)."""
        if self.stopping:
            return
        tau, entered = self.failsafe.tick()
        if tau is None:
            return
        if self._done_at is not None:  # the plant ended; its last sample never came
            self._go_idle()
            return
        if entered:
            self.get_logger().error(f"going safe ({self.scenario.safety.safe_mode}): "
                                    f"{self.failsafe.why}")
            self._publish_diagnostics()
        self.ctrl.hold(tau)
        self._send(tau)

    def _go_idle(self) -> None:
        """The run is over: zero effort once, no watchdog; exit if asked."""
        if self.idle:
            return
        self.idle = True
        if self._watchdog is not None:
            self._watchdog.cancel()
        self._send((0.0, 0.0))
        self.get_logger().info(f"the plant finished after sample {self._done_at}: idle "
                               f"(zero effort sent) after {self.samples} samples")
        self._publish_diagnostics()
        if self.values["exit_when_plant_done"]:
            self.finished = 0

    def _publish_diagnostics(self) -> None:
        self._apply_sets()  # also while no sample comes (1 Hz)
        me = self.get_fully_qualified_name()  # /arm1/sliding_force_controller: one per suite
        st = DiagnosticStatus(name=f"{me}: safety", hardware_id=me)
        fs = self.failsafe
        if fs.safe:
            st.level, st.message = DiagnosticStatus.ERROR, f"safe effort: {fs.why}"
        elif self.idle:
            st.level, st.message = DiagnosticStatus.OK, "idle: the plant finished"
        elif self.dropped:
            st.level, st.message = DiagnosticStatus.WARN, "running; samples were dropped"
        else:
            st.level, st.message = DiagnosticStatus.OK, "running"
        st.values = [KeyValue(key=k, value=str(v)) for k, v in (
            ("state", "safe" if fs.safe else "idle" if self.idle else "running"),
            ("dropped_samples", self.dropped), ("safe_events", fs.safe_events),
            ("skipped_samples", self.pairing.skipped), ("samples", self.samples),
            ("watchdog_stalls", fs.stalls),
            ("safe_mode", self.scenario.safety.safe_mode))]
        arr = DiagnosticArray(status=[st])
        arr.header.stamp = self.get_clock().now().to_msg()
        self.pub_diag.publish(arr)

    def _override_now(self) -> Reference | None:
        """The ~/reference override for this sample (counted down), or None: the profile."""
        if self._override is not None:
            if self._override_left > 0:
                self._override_left -= 1
                return self._override
            self._override = None
            self.get_logger().info("~/reference timed out: back to the reference profile")
        return None

    def on_shutdown(self) -> None:
        # Leave the actuators with no force command rather than the last one (an effort
        # forward controller would hold it forever).
        if self.samples and not self.idle:
            self._send((0.0, 0.0))
        if self.samples:
            runtime.flush_publishers(self, 0.2)
        s = {"samples": self.samples, "skipped": self.pairing.skipped, "dropped": self.dropped,
             "safe_events": self.failsafe.safe_events, "watchdog_stalls": self.failsafe.stalls,
             "compute_us": percentiles(self.compute, 1e6), "cpu_s": time.process_time(),
             "stamp_age_us": (None if self.stamp_age is None
                              else percentiles(self.stamp_age, 1e6)),
             "joint_states_decoded_in_full": self._js_reader.full_decodes,
             "published": self._state_listeners.sent(),  # `run` checks what arrived
             "gc_pause_us": percentiles(heap.PAUSES.hist, 1e6)}
        self.get_logger().info("summary: " + json.dumps(s))  # `run` reads this line


def main(args: list[str] | None = None) -> int:
    return runtime.run_node(ControllerNode, args)


if __name__ == "__main__":
    sys.exit(main())
