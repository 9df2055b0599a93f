"""`run` streams: the rows are assembled as the messages come in bounded memory, and the
metrics are folded in pieces, equal to those of the whole series (issue 10)."""

from __future__ import annotations

import numpy as np
import pytest
from rclpy.serialization import deserialize_message
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64MultiArray, MultiArrayDimension

from helpers import SCENARIOS
from sliding_force.bag.cdr import serialize
from sliding_force.bag.msgdefs import message_class
from sliding_force.bag.suite import SUITE, RowAssembler, assemble, payload, raw_payload
from sliding_force.cli.monitor import undelivered
from sliding_force.core.scenario import load_scenario
from sliding_force.core.simulation import COLUMNS, SimResult, SummaryStream, simulate, summary
from sliding_force.messages import matrix2, stamp_ns, vector3, wrench

KEYS = {key: (stamped, [COLUMNS.index(c) for c in cols])
        for _, key, stamped, cols in SUITE.values()}


@pytest.fixture(scope="module")
def rows() -> np.ndarray:
    """A headless run's rows (3001 samples), times as read back from stamps (ns · 1e-9)."""
    sc = load_scenario(SCENARIOS / "example1.yaml")
    data = simulate(sc, duration=3.0).data
    data[:, 0] = np.round(data[:, 0] * 1e9) * 1e-9
    return data


def _messages(rows: np.ndarray, lag: int, stall: range = range(0), gap: range = range(0)):
    """(key, stamp, payload) in an arrival order like run's: per sample the plant's topics,
    the controller's ``lag`` samples later; the efforts stall (arrive late, all at once) for
    the samples in ``stall``; the sensor topics are missing for the samples in ``gap``."""
    plant = [k for k in KEYS if k in ("F", "Fm", "js", "xe", "dxe", "K")]
    ctrl = [k for k in KEYS if k not in plant]
    late: list = []
    n = len(rows)
    for k in range(n + lag):
        if k < n:
            stamp = round(rows[k, 0] * 1e9)
            for key in plant:
                if key in ("Fm", "js") and k in gap:
                    continue
                yield key, stamp if KEYS[key][0] else None, tuple(rows[k, KEYS[key][1]])
        j = k - lag
        if 0 <= j < n:
            stamp = round(rows[j, 0] * 1e9)
            for key in ctrl:
                msg = (key, stamp if KEYS[key][0] else None, tuple(rows[j, KEYS[key][1]]))
                if key == "tau" and j in stall:
                    late.append(msg)
                    continue
                if key == "tau" and late and j == stall.stop:
                    yield from late
                    late.clear()
                yield msg


@pytest.mark.parametrize("gap", [range(0), range(1000, 1100)])
def test_rows_stream_in_bounded_memory_and_equal_the_series(rows: np.ndarray, gap) -> None:
    """Arrival as in a run (controller 3 samples behind; with or without a 100-sample sensor
    dropout): only the samples in flight are held (those of the dropout until it ends), and
    every row equals the headless one (NaN in the dropout)."""
    asm = RowAssembler(KEYS, max_pending=500)
    peak, out = 0, []
    for key, stamp, values in _messages(rows, lag=3, gap=gap):
        asm.add(key, stamp, values)
        peak = max(peak, asm.held())
        if len(asm.ready) >= 50:
            out.append(asm.take())
    got = np.concatenate([*out, asm.take(finish=True)])
    want = rows.copy()
    for key in ("Fm", "js"):
        want[gap.start:gap.stop, KEYS[key][1]] = np.nan
    np.testing.assert_array_equal(got, want)
    # the ready rows plus the samples in flight, each with its messages
    assert peak <= 50 + (len(gap) + 4) * len(KEYS), peak
    assert asm.dropped == 0


def test_a_stalled_topic_cannot_grow_the_buffer(rows: np.ndarray) -> None:
    """The efforts stall for 1500 samples (7.5x the bound): at most ``max_pending`` samples
    wait; the samples pushed out are incomplete (no effort), the late efforts are dropped,
    and the rows after the stall line up again."""
    bound = 200
    asm = RowAssembler(KEYS, max_pending=bound)
    peak, out = 0, []
    stall = range(500, 2000)
    for key, stamp, values in _messages(rows, lag=3, stall=stall):
        asm.add(key, stamp, values)
        peak = max(peak, asm.held())
        out.append(asm.take())
    got = np.concatenate([*out, asm.take(finish=True)])
    assert len(got) == len(rows)
    assert peak <= bound * (1 + 2 * len(KEYS)), peak
    tau = KEYS["tau"][1]
    incomplete = np.isnan(got[:, tau]).any(axis=1)
    assert 0 < incomplete.sum() <= len(stall)
    np.testing.assert_array_equal(got[~incomplete], rows[~incomplete])
    np.testing.assert_array_equal(got[2000:], rows[2000:])


def test_whole_bag_assembly_is_the_unbounded_stream(rows: np.ndarray) -> None:
    stamped: dict = {}
    ordered: dict = {}
    for key, stamp, values in _messages(rows, lag=2):
        if stamp is None:
            ordered.setdefault(key, []).append(values)
        else:
            stamped.setdefault(key, {})[stamp] = values
    np.testing.assert_array_equal(assemble(stamped, ordered), rows)


@pytest.mark.parametrize("piece", [1, 7, 1000, 3001])
def test_metrics_folded_in_pieces_equal_the_whole(rows: np.ndarray, piece: int) -> None:
    sc = load_scenario(SCENARIOS / "example1.yaml")
    stream = SummaryStream(sc)
    for i in range(0, len(rows), piece):
        stream.add(rows[i:i + piece])
    whole = SimResult(sc, rows)
    got, want = stream.summary(whole), summary(whole)
    # a running sum of squares is rounded per piece: equal to the last digits, not the bit
    for a, b in zip(got.pop("axes"), want.pop("axes"), strict=True):
        assert a.pop("tracking_rms_after_pct") == pytest.approx(b.pop("tracking_rms_after_pct"),
                                                                rel=1e-12)
        assert a == b
    assert got == want
    assert len(stream.tail) <= 1001  # the last second, not the series


def test_raw_payload_reads_what_the_decoder_reads() -> None:
    """The monitor's CDR fast path equals ``payload(deserialize_message(...))`` for every
    suite message type (frame ids and joint names of several lengths: every alignment);
    a big-endian buffer is left to the general decoder."""
    st = stamp_ns(1_234_567_891_011)
    cases = []
    for frame in ("", "a", "ft_sensor", "environment", "abcdefg"):
        cases += [("F", wrench(st, frame, (1.5, -2.25))), ("xe", vector3(st, frame, (3.0, 4e-9)))]
    cases += [("tau", Float64MultiArray(data=[0.1, -7.0])), ("Khat", matrix2(range(4)))]
    labelled = Float64MultiArray(data=[1.0, 2.0, 3.0, 4.0])
    labelled.layout.dim = [MultiArrayDimension(label="row", size=2, stride=4),
                           MultiArrayDimension(label="column", size=2, stride=2)]
    cases.append(("Dk", labelled))
    type_of = {key: type_name for type_name, key, _, _ in SUITE.values()}
    for key, msg in cases:
        data = serialize(msg)
        decoded = deserialize_message(data, message_class(type_of[key]))
        stamp, values = raw_payload(key, data)
        assert values == payload(key, decoded), (key, msg)
        assert stamp == (1_234_567_891_011 if KEYS[key][0] else None)
    for names in ([], ["joint1"], ["joint1", "j2"], ["abc", "defgh", "i"]):
        js = JointState(name=names, position=[1.0, 2.0, 9.0][:max(2, len(names))],
                        velocity=[3.0, 4.0], effort=[5.0, 6.0])
        js.header.stamp, js.header.frame_id = st, "base"[:len(names)]
        stamp, values = raw_payload("js", serialize(js))
        assert (stamp, values) == (1_234_567_891_011, (1.0, 2.0, 3.0, 4.0)), names
    assert raw_payload("F", b"\x01\x00" + serialize(wrench(st, "", (0.0, 0.0)))[2:]) is None


def test_stiffness_error_as_run_assembles_the_rows(rows):
    """As `run` gets them: no true-K_e topic unless it records (the K_* columns NaN), and
    the last sample never answered (no estimate). K̂_e's error over the last second comes
    from the scenario's K_e and the rows that have an estimate: the mean and max of
    100·‖K̂_e − K_e‖/‖K_e‖ over those rows, computed here directly."""
    from sliding_force.core.metrics import tail_mask

    sc = load_scenario(SCENARIOS / "example1.yaml")
    khat = [COLUMNS.index(f"Khat_{ij}") for ij in ("11", "12", "21", "22")]
    k = [COLUMNS.index(f"K_{ij}") for ij in ("11", "12", "21", "22")]
    ros = rows.copy()
    ros[:, k] = np.nan
    ros[-1, khat] = np.nan
    got = SummaryStream(sc).add(ros).summary(SimResult(sc, ros, False, None, "", 0.0))
    m = tail_mask(rows[:, 0], 1.0)
    m[-1] = False
    err = (100.0 * np.linalg.norm(rows[m][:, khat] - rows[m][:, k], axis=1)
           / np.linalg.norm(rows[m][:, k], axis=1))
    assert got["stiffness_error_mean_pct"] == pytest.approx(float(np.mean(err)), rel=1e-12)
    assert got["stiffness_error_max_pct"] == pytest.approx(float(np.max(err)), rel=1e-12)


def test_undelivered_names_the_topics_short_of_what_was_published() -> None:
    """The nodes' own counts are the reference: a topic a fault or a sensor delay thinned
    (fewer published) is complete; one this process did not listen to is not judged."""
    arrived = {"/joint_states": 571, "/a/state": 101, "/b/state": 601}
    published = {"/joint_states": 571, "/a/state": 601, "/b/state": 601, "/unheard": 601}
    assert undelivered(arrived, published) == {"/a/state": [101, 601]}


def test_efforts_that_answer_nothing_are_left_out_and_the_last_samples_hold():
    """The controller's safe, idle and shutdown efforts name a sample already answered (or
    none): they answer nothing. A run with a one-period sensor delay leaves the controller
    one sample short; at the end that sample holds the last effort, and has no F_d: nothing
    was asked for it (issue 23)."""
    from sliding_force.messages import NO_ANSWER

    ms = 1_000_000
    asm = RowAssembler(["F", "tau", "Fd"], max_pending=100, epoch_ns=5 * ms)
    for k in range(3):
        stamp = 5 * ms + k * ms
        asm.add("F", stamp, (10.0 + k, 0.0))
        if k < 2:  # sample 2 never reaches the controller
            asm.add("Fd", stamp, (10.0, 10.0))
            asm.add("tau", stamp, (float(k), -float(k)))
    asm.add("tau", 6 * ms, (0.0, 0.0))  # the idle effort names sample 1 again
    asm.add("tau", NO_ANSWER, (0.0, 0.0))  # a safe effort before any sample
    got = asm.take(finish=True)
    c = {name: COLUMNS.index(name) for name in ("t", "tau_1", "Fd_x", "F_x")}
    assert got[:, c["t"]].tolist() == [0.0, 0.001, 0.002]  # offsets from the epoch
    assert got[:, c["tau_1"]].tolist() == [0.0, 1.0, 1.0]  # held, not the idle 0
    assert got[:2, c["Fd_x"]].tolist() == [10.0, 10.0] and np.isnan(got[2, c["Fd_x"]])
    assert asm.non_answers == 2


def test_rows_wait_for_the_epoch_and_a_bag_without_one_is_model_time():
    from sliding_force.bag.suite import _epoch

    asm = RowAssembler(["F"], max_pending=10, epoch_ns=None)
    E = 1_797_853_891_000_000_000
    asm.add("F", E, (1.0, 1.0))
    assert len(asm.take()) == 0  # no epoch yet
    asm.set_epoch(E)
    asm.add("F", E + 1_000_000, (2.0, 2.0))
    assert asm.take(finish=True)[:, 0].tolist() == [0.0, 0.001]
    assert _epoch([], {"F": {0: (), 1_000_000: ()}}) == 0  # a bag from before the epoch
    assert _epoch([], {"F": {E: ()}}) is None  # wall-clock stamps: the first sample's


def test_the_run_process_loads_no_numba():
    """`run`'s own process (its monitor, recorder, live view, metrics) runs no kernel: it
    must not import numba (142 MB peak before; bench/monitor_rss.py measures it)."""
    import subprocess
    import sys

    code = ("import sys\n"
            "from sliding_force.cli import main, run_cmd, session, monitor, live_view\n"
            "import sliding_force.analysis.report, sliding_force.bag.writer\n"
            "print(sorted(m for m in sys.modules if m.split('.')[0] in ('numba', 'llvmlite')))")
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                       timeout=60)
    assert r.returncode == 0, r.stderr
    assert r.stdout.strip() == "[]", r.stdout
