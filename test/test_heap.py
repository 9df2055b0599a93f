"""nodes.heap: what is alive at start-up leaves the collector's reach; pauses are counted."""

from __future__ import annotations

import gc

from sliding_force.nodes import heap


def test_freeze_exempts_the_start_up_objects_and_counts_later_collections():
    keep = [[i] for i in range(1000)]  # long-lived containers, as a node's modules hold
    try:
        frozen = heap.freeze()
        assert frozen == gc.get_freeze_count() >= len(keep)
        before = heap.PAUSES.hist.n
        gc.collect()
        gc.collect(0)
        assert heap.PAUSES.hist.n == before + 2 and heap.PAUSES.hist.max >= 0.0
        # the frozen objects are no longer among those a collection walks
        tracked = {id(o) for o in gc.get_objects()}
        assert not any(id(o) in tracked for o in keep)
    finally:
        heap.PAUSES.stop()
        gc.unfreeze()
    assert any(o is keep[0] for o in gc.get_objects())
