"""Is the stack quasi-static? Its first axial modes, with a consistent mass matrix.

The paper treats the stack as a massless spring (no inertia inside the stack, Sec. 2).
That holds if its first axial natural frequency is far above the forcing (21.5 Hz).
Two models, both with the stack fixed at z = 0 and its tip free (the lowest, fixed-free
modes: the mechanism only adds stiffness or large end masses that pin the tip):

- :func:`axial_frequencies_1d`: the paper's 1D elements (:mod:`piezoavc.fem`) with the
  consistent mass of the same quadratic shape functions,
  ``M = rho A int N N^T dz = rho A L / 30 [[4, 2, -1], [2, 16, 2], [-1, 2, 4]]``
  (derived in :func:`consistent_mass_symbolic`);
- :func:`axial_frequencies_axisymmetric`: the axisymmetric model of
  :mod:`piezoavc.axisymmetric` with the mass ``int rho u . v 2 pi r dr dz``.

Electrically, ``"short"`` grounds every electrode (the actuator at zero voltage) and
``"open"`` leaves the hot electrodes floating (the sensor); the potentials carry no
inertia and are condensed statically. Densities: ``Stack.material.density`` and
``Stack.rho_metal`` (kg/m^3).
"""

from __future__ import annotations

from functools import cache

import numpy as np

from . import _validate
from ._lambdify import derived_function
from .stack import Stack

__all__ = [
    "ELECTRICAL_CONDITIONS",
    "axial_frequencies_1d",
    "axial_frequencies_axisymmetric",
    "consistent_mass_symbolic",
    "rod_frequencies",
]

ELECTRICAL_CONDITIONS = ("short", "open")


@cache
def consistent_mass_symbolic():
    """Consistent mass matrix of the 3-node element per ``rho A``: ``int_0^L N N^T dz`` (SymPy)."""
    import sympy as sp

    from .element import element_symbols, shape_functions

    z, L, _ = element_symbols()
    N = sp.Matrix(shape_functions())
    return sp.simplify((N * N.T).applyfunc(lambda f: sp.integrate(f, (z, 0, L))))


@derived_function(modules="numpy")
def _mass_numeric():
    from .element import element_symbols

    _, L, _ = element_symbols()
    return L, consistent_mass_symbolic()


def _density(stack: Stack) -> float:
    if stack.material.density is None:
        raise ValueError(
            f"stack.material.density must be set (kg/m^3) for modes; material {stack.material.name!r} has none"
        )
    return stack.material.density


def rod_frequencies(length: float, modulus: float, density: float, n_modes: int = 3) -> np.ndarray:
    """Fixed-free uniform rod: ``f_n = (2n - 1) / (4 L) sqrt(E / rho)`` in Hz (SI inputs).

    See Also
    --------
    axial_frequencies_1d : the layered stack, by finite elements.

    Examples
    --------
    >>> from piezoavc.modes import rod_frequencies
    >>> [round(f) for f in rod_frequencies(0.1, 70e9, 2700.0)]  # Hz
    [12729, 38188, 63647]
    """
    length = _validate.positive("length", length, "m")
    speed = np.sqrt(_validate.positive("modulus", modulus, "Pa") / _validate.positive("density", density, "kg/m^3"))
    n = np.arange(1, _validate.integer_at_least("n_modes", n_modes, 1) + 1)
    return (2 * n - 1) * speed / (4.0 * length)


def _lowest(K, M, n_modes):
    """Lowest ``n_modes`` frequencies (Hz) of ``K x = w^2 M x`` with singular M (massless potentials)."""
    import scipy.sparse as sps
    import scipy.sparse.linalg as spla

    K, M = sps.csc_matrix(K), sps.csc_matrix(M)
    lu = spla.splu(K)
    operator = spla.LinearOperator(K.shape, matvec=lambda x: lu.solve(M @ x), dtype=float)
    k = min(n_modes, K.shape[0] - 2)
    values = spla.eigs(operator, k=k, which="LM", return_eigenvectors=False, tol=1e-12)
    inverse_w2 = np.sort(np.real(values))[::-1]
    return np.sqrt(1.0 / inverse_w2) / (2.0 * np.pi)


def axial_frequencies_1d(
    stack: Stack = Stack(), elements_per_layer: int = 2, electrical: str = "short", n_modes: int = 3
) -> np.ndarray:
    """Lowest axial natural frequencies (Hz) of the 1D stack with consistent mass, fixed-free.

    Raises ``ValueError`` for an unknown ``electrical`` or a material without density.

    See Also
    --------
    rod_frequencies : the uniform rod (f_n = (2n - 1) c / 4L).
    axial_frequencies_axisymmetric : with lateral inertia and Poisson coupling.

    Examples
    --------
    >>> import piezoavc
    >>> from piezoavc.modes import axial_frequencies_1d
    >>> f = axial_frequencies_1d(piezoavc.Stack(), n_modes=2)
    >>> [round(float(x)) for x in f]  # Hz: close to the odd quarter waves f1, 3 f1
    [7469, 22407]
    """
    from .fem import assemble

    _validate.choice("electrical", electrical, ELECTRICAL_CONDITIONS)
    n_e = _validate.integer_at_least("elements_per_layer", elements_per_layer, 1)
    n_modes = _validate.integer_at_least("n_modes", n_modes, 1)
    rho_p = _density(stack)
    mesh = assemble(stack, n_e)
    n = mesh.matrix.shape[0]
    M = np.zeros((n, n))
    for layer, (kind, thickness, _, rho) in enumerate(stack.layers()):
        rho = rho_p if kind == "piezo" else rho
        if rho is None:  # an end cap of the piezo material, which has no density
            rho = _density(stack)
        m_el = rho * stack.area * np.asarray(_mass_numeric()(thickness / n_e), dtype=float)
        for e in range(n_e):
            first = 2 * (layer * n_e + e)
            dofs = [first, first + 1, first + 2]
            M[np.ix_(dofs, dofs)] += m_el
    fixed = {0, *mesh.ground}
    if electrical == "short":
        fixed |= set(mesh.top)
    free = np.setdiff1d(np.arange(n), sorted(fixed))
    return _lowest(mesh.matrix[np.ix_(free, free)], M[np.ix_(free, free)], n_modes)


def axial_frequencies_axisymmetric(
    stack: Stack = Stack(),
    *,
    elements_per_layer: int = 2,
    radial_elements: int = 4,
    electrical: str = "short",
    n_modes: int = 3,
) -> np.ndarray:
    """Lowest natural frequencies (Hz) of the axisymmetric stack model, bottom fixed axially, top free.

    Includes every axisymmetric mode (axial and radial); the first is the axial one.
    Mesh arguments as in :func:`piezoavc.axisymmetric.build`.

    See Also
    --------
    axial_frequencies_1d : the 1D model.
    piezoavc.axisymmetric.build : the mesh it uses.

    Examples
    --------
    >>> import piezoavc
    >>> from piezoavc.modes import axial_frequencies_1d, axial_frequencies_axisymmetric
    >>> stack = piezoavc.Stack(n_layers=5)
    >>> axi = axial_frequencies_axisymmetric(stack, radial_elements=2, n_modes=1)
    >>> one_d = axial_frequencies_1d(stack, n_modes=1)
    >>> bool(abs(axi[0] / one_d[0] - 1) < 0.1)
    True
    """
    import scipy.sparse as sps
    from skfem import BilinearForm, asm

    from .axisymmetric import build

    _validate.choice("electrical", electrical, ELECTRICAL_CONDITIONS)
    n_modes = _validate.integer_at_least("n_modes", n_modes, 1)
    rho_p = _density(stack)
    model = build(stack, elements_per_layer=elements_per_layer, radial_elements=radial_elements)
    rho_layer = np.array([stack.rho_metal if kind == "metal" else rho_p for kind, _ in model.layers])
    rho_element = rho_layer[model.element_layer]

    @BilinearForm
    def mass(u, v, w):
        return 2.0 * np.pi * w.x[0] * w.rho * (u[0] * v[0] + u[1] * v[1])

    nqp = model.ub.X.shape[1]
    M_u = asm(mass, model.ub, rho=np.repeat(rho_element[:, None], nqp, axis=1))
    M_full = sps.block_diag([M_u, sps.csr_matrix((model.pb.N, model.pb.N))], format="csr")
    T = model.transform
    M_red = (T.T @ M_full @ T).tocsr()
    grounded = np.setdiff1d(np.arange(len(model.electrodes)), model.hot)
    fixed = [model.fixed, model.electrodes[grounded]]
    if electrical == "short":
        fixed.append(model.electrodes[model.hot])
    fixed = np.unique(np.concatenate(fixed))
    free = np.setdiff1d(np.arange(model.n_reduced), fixed)
    K = model.matrix[free][:, free]
    M = M_red[free][:, free]
    d = 1.0 / np.sqrt(np.abs(K.diagonal()))
    S = sps.diags(d)
    return _lowest(S @ K @ S, S @ M @ S, n_modes)
