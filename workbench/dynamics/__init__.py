"""Stage: dynamics.

Public surface: ``BearingModel`` (model), ``CageBody`` / ``cage_body_from_reduced``
(flexible), ``SimulationResult``
(workbench.dynamics.results), ``load_distribution`` / ``load_distribution_from_config``
(workbench.dynamics.quasistatic), ``characteristic_frequencies``
(workbench.dynamics.frequencies), ``IntegrationResult`` (integrate), loaded at first use;
the functions named as their modules are taken from them: ``workbench.dynamics.simulate.simulate``
(also ``workbench.simulate``), ``workbench.dynamics.integrate.integrate``. The force laws live
in ``workbench.dynamics.laws``.

Modules: ``model`` (the equations), ``parameters`` (ContactLaws, guide lands),
``equilibrium`` (quasi-static start state), ``tolerances`` (Jacobian pattern, atol),
``invariants`` (energy), ``compiled`` (numba kernel), ``flexible`` (floating-frame cage),
``start`` (quasi-static modes, rigid warm-up), ``root_stress`` (the crack-root stress at
every accepted step), ``integrate``, ``simulate``, ``schema`` / ``results`` / ``signals`` /
``plots`` (the dataset and what is derived from it).
"""

from workbench.lazy import lazy_attributes


def _flexible():
    from workbench.dynamics import flexible

    return flexible


def _frequencies():
    from workbench.dynamics import frequencies

    return frequencies


def _integrate():
    from workbench.dynamics import integrate

    return integrate


def _model():
    from workbench.dynamics import model

    return model


def _quasistatic():
    from workbench.dynamics import quasistatic

    return quasistatic


def _results():
    from workbench.dynamics import results

    return results


_LAZY = {
    "CageBody": _flexible,
    "cage_body_from_reduced": _flexible,
    "characteristic_frequencies": _frequencies,
    "IntegrationResult": _integrate,
    "BearingModel": _model,
    "load_distribution": _quasistatic,
    "load_distribution_from_config": _quasistatic,
    "SimulationResult": _results,
}

__all__ = [
    "BearingModel",
    "CageBody",
    "IntegrationResult",
    "SimulationResult",
    "cage_body_from_reduced",
    "characteristic_frequencies",
    "load_distribution",
    "load_distribution_from_config",
]


# the public names load their module at first use (plain imports, one function per module),
# so that a command of this stage starts without importing the whole stage
__getattr__, __dir__ = lazy_attributes(__name__, _LAZY, globals())
