"""The controller's sample pairing (core/pairing.py), without DDS: halves matched by stamp,
old halves dropped, skipped samples counted. Over DDS it runs in every node test."""

from sliding_force.core.pairing import Pairing

T = 1_000_000  # ns: 1 kHz


def test_halves_pair_by_stamp_in_either_order():
    p = Pairing(T)
    assert p.joint(0, "q0") is None
    got = p.wrench(0, "F0")
    assert (got.stamp, got.joint, got.wrench, got.skipped) == (0, "q0", "F0", 0)
    assert p.wrench(T, "F1") is None  # the wrench first this time
    assert p.joint(T, "q1") == (T, "q1", "F1", 0)
    assert p.pending() == 0


def test_a_joint_state_ahead_of_its_wrench_does_not_replace_the_waiting_one():
    p = Pairing(T)
    p.joint(0, "q0")
    p.joint(T, "q1")  # joint state k+1 before wrench k
    assert p.wrench(0, "F0") == (0, "q0", "F0", 0)
    assert p.wrench(T, "F1") == (T, "q1", "F1", 0)


def test_a_gap_counts_skipped_samples_and_drops_the_older_halves():
    p = Pairing(T)
    p.joint(0, "q0")
    p.wrench(0, "F0")
    p.joint(T, "q1")  # its wrench is lost
    p.wrench(2 * T, "F2")  # and this one's joint state
    got = p.wrench(3 * T, "F3") or p.joint(3 * T, "q3")
    assert got == (3 * T, "q3", "F3", 2)
    assert p.skipped == 2
    assert p.pending() == 0  # the halves of samples 1 and 2 can never be used


def test_a_sample_older_than_the_last_one_taken_is_not_run():
    p = Pairing(T)
    p.joint(5 * T, "q5")
    p.wrench(5 * T, "F5")
    p.joint(4 * T, "q4")
    assert p.wrench(4 * T, "F4") is None


def test_a_topic_that_stopped_cannot_grow_the_buffer():
    p = Pairing(T, max_pending=100, keep=50)
    for k in range(10_000):  # wrenches never come
        p.joint(k * T, k)
    assert p.pending() <= 101
    assert p.wrench(9_999 * T, "F") == (9_999 * T, 9_999, "F", 0)


def test_stamps_on_a_wall_clock_epoch_pair_as_well():
    E = 1_797_853_891_123_456_789  # ns: realtime stamps are E + k T
    p = Pairing(T)
    p.joint(E, "a")
    p.wrench(E, "b")
    p.joint(E + 3 * T, "c")
    assert p.wrench(E + 3 * T, "d").skipped == 2
