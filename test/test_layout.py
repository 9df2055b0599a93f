"""The kernel's declared layouts (kernel/layout.py) and the numba-free scenario layer."""

from __future__ import annotations

import subprocess
import sys

import pytest

from sliding_force.core import schema
from sliding_force.core.kernel import layout
from sliding_force.core.kernel.slots import Columns, Slots


def test_slots_follow_each_other_in_declaration_order() -> None:
    s = Slots(10)
    a, b, c = s(4), s(), s(2)
    assert (a, b, c, s.size) == (10, 14, 15, 17)
    with pytest.raises(ValueError):
        s(0)
    r = Columns()
    assert (r.column("t"), r.column("F", ("x", "y")), r.size) == (0, 1, 3)
    assert r.names == ["t", "F_x", "F_y"]


def test_codes_name_the_choices_the_schema_offers() -> None:
    pairs = {
        "controller.type": (layout.CONTROLLER_TYPES, {"sliding": layout.SLIDING,
                                                      "pi": layout.PI,
                                                      "admittance": layout.ADMITTANCE}),
        "controller.switching": (layout.SWITCHINGS, {"sign": layout.SWITCH_SIGN,
                                                     "saturation": layout.SWITCH_SATURATION}),
        "controller.bound": (layout.BOUNDS, {"elementwise": layout.BOUND_ELEMENTWISE,
                                             "paper": layout.BOUND_PAPER}),
        "controller.absorption": (layout.ABSORPTIONS, {"squared": layout.ABSORB_SQUARED,
                                                       "paper": layout.ABSORB_PAPER,
                                                       "off": layout.ABSORB_OFF}),
        "estimator.structure": (layout.STRUCTURES, {"diagonal": layout.DIAGONAL,
                                                    "symmetric": layout.SYMMETRIC}),
        "environment.stiffness_model": (layout.STIFFNESS_MODELS, {"linear": layout.LINEAR,
                                                                  "saturating":
                                                                  layout.SATURATING}),
        "reference.kind": (layout.REFERENCE_KINDS, {"constant": layout.REF_CONSTANT,
                                                    "step": layout.REF_STEP,
                                                    "ramp": layout.REF_RAMP,
                                                    "sine": layout.REF_SINE}),
    }
    for name, (choices, named) in pairs.items():
        assert schema.BY_NAME[name].choices is choices  # one list, not a copy
        assert {choices[code]: code for code in named.values()} == named


def test_the_row_is_the_columns_list() -> None:
    from sliding_force.core.simulation import COLUMNS

    assert COLUMNS is layout.COLUMNS and len(COLUMNS) == layout.N_COLUMNS
    assert len(set(COLUMNS)) == len(COLUMNS)
    for offset, name in ((layout.R_T, "t"), (layout.R_F, "F_x"), (layout.R_TAU + 1, "tau_2"),
                         (layout.R_KHAT + 2, "Khat_21"), (layout.R_K + 3, "K_22")):
        assert COLUMNS[offset] == name


def test_blocks_repeated_per_axis_are_strided_by_their_own_size() -> None:
    assert layout.S_OBS_HAS - layout.S_OBS == 2 * layout.OBS_SIZE
    assert layout.S_REF - layout.S_CLS == 2 * layout.CLS_SIZE  # the slot after the block
    assert layout.S_DOB - layout.S_HLS == 2 * layout.HLS_SIZE
    assert layout.S_CONTACT_DF - layout.S_TH == 2 * layout.UH_ROWS
    assert layout.S_FIT_V - layout.S_FIT == 2 * layout.FIT_SIZE
    assert layout.S_DIFF_V - layout.S_DIFF_F == layout.DIFF_SIZE
    assert layout.FIFO_F - layout.FIFO_JOINT == 6


def test_a_scenario_and_its_summary_load_without_numba() -> None:
    code = ("import sys\n"
            "from sliding_force.core.scenario import load_scenario\n"
            "from sliding_force.core.summary import SummaryStream\n"
            "sc = load_scenario('config/scenarios/example1_real_sensor.yaml')\n"
            "SummaryStream(sc)\n"
            "print('numba' in sys.modules)\n")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True, cwd=schema.__file__.rsplit("/sliding_force/", 1)[0])
    assert out.stdout.strip() == "False"
