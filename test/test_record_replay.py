"""Recording with real processes over DDS: nothing lost at 1 kHz, replay → record keeps
counts and order, a SIGKILLed recorder leaves a readable bag that `bag repair` mends."""

from __future__ import annotations

import signal
import time
import warnings
from collections import defaultdict
from pathlib import Path

import pytest

from ros_helpers import DDS_TIMING, ROOT, cli, next_domain, start_cli
from sliding_force.bag import BagTruncatedWarning, bag_info, read_messages
from sliding_force.bag.headless import write_result_bag
from sliding_force.core.scenario import load_scenario
from sliding_force.core.simulation import simulate

pytestmark = DDS_TIMING

FIXTURE = ROOT / "test" / "fixtures" / "example1_short"


def _by_topic(path: Path) -> dict[str, list[bytes]]:
    out: dict[str, list[bytes]] = defaultdict(list)
    for m in read_messages(path, decode=False):
        out[m.topic].append(m.data)
    return out


@pytest.fixture(scope="module")
def three_seconds(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A 3 s headless run: 12 topics at 1 kHz."""
    path = tmp_path_factory.mktemp("src") / "ex1_3s"
    write_result_bag(simulate(load_scenario(ROOT / "config/scenarios/example1.yaml"),
                              duration=3.0), path)
    return path


def _record(domain: int, bag: Path, *extra: str):
    """The recorder discovers topics as they appear: the replay started next waits (its
    --wait, WAIT_S) until the recorder has subscribed to every topic."""
    return start_cli(domain, "record", str(bag), *extra)


WAIT_S = "10"  # s the replay waits for the recorder's subscriptions (its own start-up)


def _stop(proc, sig=signal.SIGINT, timeout: float = 20.0) -> tuple[str, str]:
    proc.send_signal(sig)
    out, err = proc.communicate(timeout=timeout)
    return out, err


def test_recorder_keeps_up_with_every_topic_at_1khz(tmp_path: Path, three_seconds: Path) -> None:
    domain = next_domain()
    bag = tmp_path / "rec"
    rec = _record(domain, bag)
    play = cli(domain, "replay", str(three_seconds), "--wait", WAIT_S, timeout=60)
    assert play.returncode == 0, play.stderr
    time.sleep(1.0)
    out, err = _stop(rec)
    assert rec.returncode == 0, err
    sent, got = _by_topic(three_seconds), _by_topic(bag)
    assert {t: len(v) for t, v in got.items()} == {t: len(v) for t, v in sent.items()}
    assert len(sent["/joint_states"]) == 3001
    # 14 suite topics x 3001 samples, the scenario, the epoch, 91 marker arrays (30 Hz) and
    # the URDF
    assert sum(len(v) for v in sent.values()) == 42108
    assert "recorded 42108 messages" in out


@pytest.mark.slow  # replay and record are in the default run (keeps_up_with_every_topic)
def test_replay_then_record_keeps_counts_order_and_bytes(tmp_path: Path) -> None:
    domain = next_domain()
    bag = tmp_path / "again"
    rec = _record(domain, bag, "--topics", "/joint_states", "/ft_sensor/wrench",
                  "/sliding_force_controller/state/stiffness_estimate")
    play = cli(domain, "replay", str(FIXTURE), "--wait", WAIT_S, timeout=60)
    assert play.returncode == 0, play.stderr
    time.sleep(1.0)
    _stop(rec)
    sent, got = _by_topic(FIXTURE), _by_topic(bag)
    assert set(got) == {"/joint_states", "/ft_sensor/wrench",
                        "/sliding_force_controller/state/stiffness_estimate"}
    for topic, data in got.items():
        assert data == sent[topic]  # same messages, same order
    info = bag_info(bag)
    assert info["message_count"] == sum(len(v) for v in got.values())


@pytest.mark.slow  # default run: test_bag_repair's killed writer, keeps_up_with_every_topic
def test_sigkilled_recorder_leaves_a_readable_bag_that_repair_mends(
        tmp_path: Path, three_seconds: Path) -> None:
    from rosbags.rosbag2 import Reader

    domain = next_domain()
    bag = tmp_path / "killed"
    rec = _record(domain, bag)
    play = start_cli(domain, "replay", str(three_seconds), "--wait", WAIT_S, "--rate", "0.5")
    mcap = bag / "killed_0.mcap"
    deadline = time.monotonic() + 30.0
    # Kill once the recorder has flushed some chunks (it flushes every second), mid-replay.
    while time.monotonic() < deadline and (not mcap.exists() or mcap.stat().st_size < 200_000):
        time.sleep(0.1)
    assert play.poll() is None, "the replay ended before the recorder was killed"
    rec.send_signal(signal.SIGKILL)
    rec.communicate(timeout=10)
    play.communicate(timeout=60)
    with warnings.catch_warnings(record=True):
        warnings.simplefilter("always", BagTruncatedWarning)
        readable = list(read_messages(bag, decode=False))
    assert readable, "no complete chunk survived"
    assert len(readable) < 36013  # killed mid-run: the tail is lost, the rest is kept
    r = cli(domain, "bag", "repair", str(bag))
    assert r.returncode == 0, r.stderr
    assert f"{len(readable)} messages" in r.stdout
    with Reader(bag) as reader:
        assert reader.message_count == len(readable)
    assert cli(domain, "bag", "info", str(bag)).returncode == 0
