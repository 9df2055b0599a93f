"""The closed loop's maths, written once and compiled with numba.

Every path runs these functions: ``simulate`` and the sweeps call :func:`loop.run_loop`
(the whole loop compiled), the ROS nodes call the per-sample pieces (``plant.advance``,
``sensor.measure``, ``faults.apply``, ``law.controller_step``), the continuous mode calls
``law.sliding_law`` and ``law.estimator_rates``, and the readable classes of ``core``
(``Plant``, ``SlidingForceController``, ...) are thin layers over them.

Parameters travel as float64 arrays packed once from a :class:`~sliding_force.core.scenario.
Scenario` (core/pack.py: ``pack_plant``, ``pack_controller``), state as preallocated float64
arrays; every slot is declared in :mod:`.layout`. The kernel imports nothing from the rest
of the package. ``NUMBA_DISABLE_JIT=1`` runs the same source interpreted (for debugging, and
for the test that the two agree).
"""
