"""Axial modes of the stack (consistent mass) against closed forms."""

import dataclasses

import numpy as np
import pytest
import sympy as sp

import piezoavc
from piezoavc import modes
from piezoavc.element import element_symbols


def test_consistent_mass_is_the_textbook_matrix():
    _, L, _ = element_symbols()
    expected = L / 30 * sp.Matrix([[4, 2, -1], [2, 16, 2], [-1, 2, 4]])
    assert sp.simplify(modes.consistent_mass_symbolic() - expected) == sp.zeros(3, 3)


def test_numeric_consistent_mass_is_the_textbook_matrix_and_a_derived_function():
    """The element mass of the modal solve (a derived function: from the disk cache, no SymPy)."""
    assert callable(getattr(modes._mass_numeric, "builder", None))
    for length in (1e-4, 0.37e-3, 2.0):
        expected = length / 30 * np.array([[4.0, 2.0, -1.0], [2.0, 16.0, 2.0], [-1.0, 2.0, 4.0]])
        assert np.allclose(np.asarray(modes._mass_numeric()(length), dtype=float), expected, rtol=1e-14, atol=0)


def test_aluminium_rod_fixed_free():
    rod = piezoavc.Stack(n_layers=1, first_layer="metal", t_metal=0.1)
    got = modes.axial_frequencies_1d(rod, elements_per_layer=20)
    assert np.allclose(got, modes.rod_frequencies(0.1, rod.E_metal, rod.rho_metal), rtol=1e-4)


@pytest.mark.parametrize("electrical, compliance", [("short", "c1"), ("open", "a1")])
def test_many_thin_layers_are_a_homogenised_rod(electrical, compliance):
    """Layers much thinner than the wavelength: a uniform rod with the stack's static stiffness
    L / (A c1) (short) or L / (A a1) (open) and the mean density."""
    stack = piezoavc.Stack()
    static = getattr(piezoavc.stack_constants(stack), compliance)
    mass = stack.area * (
        stack.n_metal * stack.t_metal * stack.rho_metal + stack.n_piezo * stack.t_piezo * stack.material.density
    )
    modulus = stack.length / (stack.area * static)
    expected = modes.rod_frequencies(stack.length, modulus, mass / (stack.area * stack.length), 1)[0]
    got = modes.axial_frequencies_1d(stack, electrical=electrical, n_modes=1)[0]
    assert abs(got / expected - 1) < 2e-3


def test_open_circuit_is_stiffer_and_axisymmetric_agrees_with_1d():
    stack = piezoavc.Stack(n_layers=21)
    short = modes.axial_frequencies_1d(stack, n_modes=1)[0]
    assert modes.axial_frequencies_1d(stack, electrical="open", n_modes=1)[0] > short
    axi = modes.axial_frequencies_axisymmetric(stack, n_modes=1)[0]
    assert abs(axi / short - 1) < 0.02


def test_density_is_required():
    stack = piezoavc.Stack(material=dataclasses.replace(piezoavc.PZT5H, density=None))
    with pytest.raises(ValueError, match="density"):
        modes.axial_frequencies_1d(stack)


def test_bad_electrical_option():
    with pytest.raises(ValueError, match="electrical"):
        modes.axial_frequencies_1d(electrical="closed")
