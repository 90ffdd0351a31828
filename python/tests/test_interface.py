"""Validation of interface data, with the messages of InterfaceData.cpp."""
import math
import unittest

import numpy as np

from sphdem_coupling import CouplingError
from sphdem_coupling import interface as itf


def state(**over):
    a = dict(ids=[7, 3, 11], x=[0.1, 0.2, 0.3], y=[0, 0, 0], vx=[0, 0, 0], vy=[0, 0, 0],
             radius=[0.005] * 3)
    a.update(over)
    return itf.make_state(source="solid", **a)


def forces(**over):
    a = dict(ids=[7, 3, 11], fx=[1.0, 2.0, 3.0], fy=[0, 0, 0], reaction_x=-6.0, reaction_y=0.0)
    a.update(over)
    return itf.make_forces(source="fluid", **a)


class StateValidationTest(unittest.TestCase):
    def test_a_valid_state_passes_and_is_copied_to_float64_and_int64(self):
        x = np.array([0.1, 0.2, 0.3], dtype=np.float32)
        s = state(x=x)
        itf.validate_state(s, "solid")
        self.assertEqual(s.x.dtype, np.float64)
        self.assertEqual(s.ids.dtype, np.int64)
        x[0] = 9.0
        self.assertNotEqual(s.x[0], 9.0)  # a copy: the caller may reuse its buffer

    def test_lengths_must_agree(self):
        with self.assertRaisesRegex(CouplingError, "InterfaceState from the solid: field 'vy' has 2 "
                                                   "values but 'ids' has 3; all arrays must be of "
                                                   "equal length"):
            itf.validate_state(state(vy=[0, 0]), "solid")

    def test_non_finite_values_are_named_by_id_and_index(self):
        with self.assertRaisesRegex(CouplingError, "field 'y' of particle id 3 \\(index 1\\) is nan; "
                                                   "values must be finite"):
            itf.validate_state(state(y=[0, math.nan, 0]), "solid")
        with self.assertRaisesRegex(CouplingError, "field 'vx' of particle id 11 \\(index 2\\) is inf"):
            itf.validate_state(state(vx=[0, 0, math.inf]), "solid")

    def test_radius_must_be_positive(self):
        with self.assertRaisesRegex(CouplingError, "'radius' of particle id 7 is 0.0; radii must be > 0"):
            itf.validate_state(state(radius=[0, 1, 1]), "solid")

    def test_ids_must_be_unique_integers(self):
        with self.assertRaisesRegex(CouplingError, "particle id 3 appears more than once in 'ids'"):
            itf.validate_state(state(ids=[3, 5, 3]), "solid")
        with self.assertRaisesRegex(CouplingError, "field 'ids' must hold integers"):
            state(ids=[1.5, 2, 3])
        self.assertEqual(state(ids=[1.0, 2.0, 3.0]).ids.tolist(), [1, 2, 3])
        with self.assertRaisesRegex(CouplingError, "field 'x' must be a 1-D array"):
            state(x=[[0.1, 0.2, 0.3]])

    def test_empty_state_is_valid(self):
        itf.validate_state(state(ids=[], x=[], y=[], vx=[], vy=[], radius=[]), "solid")


class ForcesValidationTest(unittest.TestCase):
    expected = np.array([7, 3, 11])

    def test_valid_forces_pass(self):
        itf.validate_forces(forces(), self.expected, "fluid")

    def test_ids_must_be_the_states_in_its_order(self):
        with self.assertRaisesRegex(CouplingError, "'ids' index 2 is 12 but the state sent id 11 "
                                                   "there; forces must use the state's ids"):
            itf.validate_forces(forces(ids=[7, 3, 12]), self.expected, "fluid")
        with self.assertRaisesRegex(CouplingError, "'ids' index 0 is 3 but the state sent id 7"):
            itf.validate_forces(forces(ids=[3, 7, 11]), self.expected, "fluid")
        with self.assertRaisesRegex(CouplingError, "InterfaceForces from the fluid: 2 ids, but the "
                                                   "InterfaceState of window 0 had 3"):
            itf.validate_forces(forces(ids=[7, 3], fx=[0, 0], fy=[0, 0]), self.expected, "fluid")

    def test_lengths_and_finite(self):
        with self.assertRaisesRegex(CouplingError, "field 'fy' has 1 values but 'ids' has 3"):
            itf.validate_forces(forces(fy=[0]), self.expected, "fluid")
        with self.assertRaisesRegex(CouplingError, "field 'fx' of particle id 3 \\(index 1\\) is nan"):
            itf.validate_forces(forces(fx=[0, math.nan, 0]), self.expected, "fluid")
        with self.assertRaisesRegex(CouplingError, "'reaction_x'/'reaction_y' must be finite"):
            itf.validate_forces(forces(reaction_y=math.inf), self.expected, "fluid")
        with self.assertRaisesRegex(CouplingError, "'reaction_x'/'reaction_y' must be numbers"):
            forces(reaction_x="a lot")


if __name__ == "__main__":
    unittest.main()
