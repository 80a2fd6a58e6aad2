"""gearmj: spur and helical gear dynamics with time-varying mesh stiffness and sliding friction.

The reference is Song He, *Effect of Sliding Friction on Spur and Helical Gear Dynamics and
Vibro-Acoustics*, PhD dissertation, The Ohio State University, 2008 (cited as "He", equations as
"He 2.9").

The public API (docs/api.md)::

    import gearmj
    model = gearmj.load("nasa_art_spur", operating__speed="3000 rpm")
    result = gearmj.run(model, "lumped", gearmj.RunOptions(dof=6))
    result.plot(); result.to_dataframe(); result.save("run.nc")

``load``, ``info``, ``run``, ``compare``, ``sweep``, ``stability``, ``stiffness``, ``friction``, ``noise``, ``campbell`` and ``run_up`` (from
:mod:`gearmj.api`), ``study`` (design studies, :func:`gearmj.studies.study.study`), the options ``RunOptions`` and
``SweepOptions``, the result classes and the errors. They are imported on first
use, so ``import gearmj`` stays light.
"""

from gearmj.errors import AssumptionWarning, ModelError, SimulationError

__version__ = "0.1.0"

#: public name -> module defining it (imported on first access)
_EXPORTS = {**{name: "gearmj.api" for name in ("load", "info", "run", "compare", "sweep", "stability", "noise",
                                                  "campbell", "run_up")},
            "study": "gearmj.studies.study", "RunOptions": "gearmj.studies.run",
            "SweepOptions": "gearmj.studies.steady_sweep",
            "RunResult": "gearmj.analysis.result", "SweepResult": "gearmj.analysis.sweeps",
            "CompareResult": "gearmj.studies.compare", "StabilityResult": "gearmj.studies.stability",
            "StiffnessResult": "gearmj.studies.stiffness", "FrictionResult": "gearmj.studies.friction",
            "NoiseResult": "gearmj.studies.noise", "InfoResult": "gearmj.studies.info",
            "CampbellResult": "gearmj.studies.campbell", "RunUpOptions": "gearmj.studies.ramp"}

__all__ = ["ModelError", "SimulationError", "AssumptionWarning", "__version__", *_EXPORTS, "stiffness", "friction"]


#: subpackages that are API functions too: the package module is callable (gearmj.callable_module)
_CALLABLE_PACKAGES = ("stiffness", "friction")


def __getattr__(name: str):
    if name in _CALLABLE_PACKAGES:
        import importlib

        return importlib.import_module(f"gearmj.{name}")
    if name in _EXPORTS:
        import importlib

        value = getattr(importlib.import_module(_EXPORTS[name]), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module 'gearmj' has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(__all__))
