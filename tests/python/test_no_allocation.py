"""Repeated calls with a workspace allocate nothing on the C++ side: the module counts its own
heap calls (malloc and operator new of its C++ code, nanobind's included; spart._spart._heap_calls)
and the count does not move over many calls. (The algorithms themselves are checked the same way
in C++: tests/no_allocation.)"""

import numpy as np
import pytest

import spart
from conftest import load, random_state

heap_calls = getattr(spart._spart, "_heap_calls", None)
pytestmark = pytest.mark.skipif(heap_calls is None, reason="the heap-call count is built on Linux only")


def test_the_counter_counts():
    before = heap_calls()
    spart.Data(spart.nps_arm())  # a workspace allocates when it is made
    assert heap_calls() > before


@pytest.mark.parametrize("name", ["kuka_iiwa", "ManiSat_2Arm_2_2"])
def test_calls_with_a_workspace_allocate_nothing(name, rng):
    model = load(name)
    data = spart.Data(model)
    plant_x = spart.state_vector(model, *random_state(model, rng))
    R0, r0, qm, u0, um = random_state(model, rng)
    n = model.num_coordinates
    tau0, taum, a0, am = np.ones(6), np.ones(n), np.zeros(6), np.zeros(n)
    wFm = np.ones((6, model.num_links))
    fortran_R0 = np.asfortranarray(R0)
    last = model.num_bodies - 1
    tip = np.zeros(3)

    def calls():
        spart.forward_kinematics(model, data, R0, r0, qm)
        spart.update_kinematics(model, data, fortran_R0, r0, qm, u0, um)
        spart.accelerations(model, data, a0, am)
        spart.jacobian(model, data, last, tip)
        spart.jacobian_derivative(model, data, last, tip)
        spart.natural_orthogonal_complement(model, data)
        spart.natural_orthogonal_complement_derivative(model, data)
        spart.generalized_inertia(model, data)
        spart.convective_inertia(model, data)
        spart.inverse_dynamics(model, data, a0, am, tau0, wFm)
        spart.forward_dynamics(model, data, tau0, taum, None, wFm)
        spart.floating_inverse_dynamics(model, data, am)
        spart.inverse_generalized_inertia(model, data)
        spart.inverse_dynamics_derivatives(model, data, a0, am)
        spart.forward_dynamics_derivatives(model, data, tau0, taum)
        spart.linearize_step(model, data, plant_x, 1e-3, taum)
        spart.kinetic_energy(model, data)
        spart.center_of_mass(model, data)
        spart.point_on_body(model, data, last, tip)
        spart.linear_momentum(model, data)
        spart.angular_momentum(model, data, r0)

    calls()  # first calls may set up what nanobind caches
    before = heap_calls()
    for _ in range(50):
        calls()
    assert heap_calls() == before
