"""The stiff integrators of the bearing model, one subclass of ``base.Integrator`` each:

* ``"cvode"`` (``cvode.CVODE``): SUNDIALS CVODE through scikit-sundae, stepped from Python;
* ``"bdf"`` (``scipy_bdf.ScipyBDF``): scipy's BDF, stepped from Python;
* ``"bdf_compiled"`` (``compiled_bdf.CompiledBDF``): scipy's BDF algorithm ported to numba
  (``bdf_kernel``), the loop and the model's kernels in compiled code, back in Python once
  per batch of accepted steps.

All three are variable-order (1-5), variable-step BDF methods with a modified Newton
iteration and a dense LU of I - c J, J the model's compiled forward-difference Jacobian
(``workbench.dynamics.compiled.jac_kernel``).
"""

from workbench.dynamics.integrators.base import IntegrationResult, Integrator, Progress, failure
from workbench.dynamics.integrators.compiled_bdf import CompiledBDF
from workbench.dynamics.integrators.cvode import CVODE
from workbench.dynamics.integrators.scipy_bdf import ScipyBDF

#: method name -> integrator class
INTEGRATORS = {cls.name: cls for cls in (CVODE, ScipyBDF, CompiledBDF)}
METHODS = tuple(INTEGRATORS)

__all__ = [
    "CVODE",
    "INTEGRATORS",
    "METHODS",
    "CompiledBDF",
    "IntegrationResult",
    "Integrator",
    "Progress",
    "ScipyBDF",
    "failure",
]
