"""One dynamic run of a pair or a train on the chosen engine, with the options of both engines in one place.

:class:`RunOptions` is the one options object of the time-domain engines: the lumped engine (shooting, time
integration, the He Ch. 7 closed form) and MuJoCo take the same names for the same things (``dof``, ``cycles``,
``steps_per_cycle``, ``harmonics``); a field one engine does not use is refused by the other rather than ignored.
"""

from __future__ import annotations

from dataclasses import dataclass

from gearmj import budget
from gearmj.analysis.result import RunResult
from gearmj.errors import ModelError
from gearmj.lumped.assembly import as_train
from gearmj.lumped.contact import contact_start, has_contact_law
from gearmj.nonlinear.gear import contact_model_available
from gearmj.lumped.orbit import steady_state
from gearmj.model.planetary import at_helical_dof
from gearmj.model.schema import GearPair
from gearmj.model.train import GearTrain
from gearmj.system import StartState, TrainSystem, compile_system
from gearmj.system.timestep import check_rk4_stability, highest_natural_frequency, mujoco_steps

ENGINES = ("lumped", "mujoco")
#: MuJoCo start states: the lumped periodic steady state, the static deflection, the unloaded nominal motion
INITIAL_STATES = ("shooting", "static", "rest")
#: how the pinion is driven: constant torques (He) or a speed-holding motor through a compliant coupling
DRIVES = ("torque", "motor")


@dataclass(frozen=True)
class RunOptions:
    """Options of a run on either engine; ``None`` takes the model's ``solver`` value.

    ``dof`` (1, 6, 12), ``cycles`` (cycles of the first mesh integrated: time method, MuJoCo), ``steps_per_cycle``
    (RK4 steps per cycle of the first mesh), ``harmonics`` (mesh orders reported) and ``drive`` (``"torque"`` or
    ``"motor"``) mean the same for both engines. ``method`` (``"shooting"``, ``"time"``, ``"closed-form"``) and
    ``integrator`` (``"rk4"``, ``"scipy"``) are the lumped engine's; ``phase`` (``"nominal"``, ``"actual"``),
    ``initial`` (``"shooting"``, ``"static"``, ``"rest"``), ``tolerance`` (steady-state test), ``compiled`` (the
    numba mesh callback) and ``view`` MuJoCo's. ``progress`` shows a bar on stderr.
    """

    dof: int | None = None
    method: str | None = None
    cycles: int | None = None
    steps_per_cycle: int | None = None
    harmonics: int | None = None
    integrator: str | None = None
    phase: str = "nominal"
    initial: str = "shooting"
    tolerance: float = 1e-6
    compiled: bool = True
    progress: bool = False
    view: bool = False
    drive: str = "torque"

    def unused_by(self, engine: str) -> list[str]:
        """The options given (not at their defaults) that ``engine`` does not use."""
        others = {"lumped": ("phase", "initial", "tolerance", "compiled", "view"),
                  "mujoco": ("method", "integrator")}[engine]
        defaults = RunOptions()
        return [name for name in others if getattr(self, name) != getattr(defaults, name)]


def refuse(names: list[str], target: str) -> None:
    """Raise :class:`ModelError` naming the options ``names`` (as the CLI spells them) that ``target`` does not use."""
    if names:
        flags = ", ".join(f"--{name.replace('_', '-')}" for name in names)
        raise ModelError(f"{flags}: not used by {target}; leave {'them' if len(names) > 1 else 'it'} out.")


def lumped_start(system: TrainSystem, steps: int) -> tuple[StartState | None, float | None]:
    """The lumped periodic steady state at t = 0 with ``steps`` RK4 steps per first-mesh cycle and its largest
    Floquet multiplier; (None, None) when the meshes have no common period. With a contact law
    (``mesh.contact``): the event-located periodic attractor of a pair (:func:`gearmj.lumped.contact.contact_start`),
    (None, None) for other systems."""
    if system.period.period is None:
        return None, None
    if has_contact_law(system):
        return contact_start(system, steps)
    steady = steady_state(system, steps * system.period.cycles[0])
    return StartState(steady.trajectory.q[0], steady.trajectory.q_rate[0]), steady.max_multiplier


def run(model: GearPair | GearTrain, engine: str | None = None, options: RunOptions = RunOptions()) -> RunResult:
    """Run ``model`` on ``engine`` (``"lumped"`` or ``"mujoco"``; default ``solver.engine``).

    Raises :class:`ModelError` for an unknown engine, drive or option value, and for options the engine does not
    use (e.g. ``phase`` on the lumped engine).
    """
    if options.method == "closed-form":
        return closed_form(model, engine, options)
    train = as_train(model)
    engine = train.solver.engine if engine is None else engine
    if engine not in ENGINES:
        raise ModelError(f"engine = {engine!r} is not one of {', '.join(ENGINES)}.")
    if train.planetary:  # a helical set: the six-DOF members of the train system at dof 12 (docs/planetary.md)
        train = at_helical_dof(train, options.dof)
    if options.drive not in DRIVES:
        raise ModelError(f"drive = {options.drive!r} is not one of {', '.join(DRIVES)}.")
    refuse(options.unused_by(engine), f"the {engine} engine")
    train = train.with_solver(dof=options.dof, method=options.method, cycles=options.cycles,
                              integrator=options.integrator)
    if options.drive == "motor":
        from gearmj.model.resolve import speed_driven

        train = speed_driven(train)
    if engine == "lumped":
        from gearmj.lumped.run import run_lumped

        require_run_cost(train, engine, options)
        return run_lumped(train, options.dof, options.method, options.cycles, options.steps_per_cycle,
                          options.harmonics, train.solver.integrator, progress=options.progress)
    return run_on_mujoco(train, options)


def require_run_cost(train: GearTrain, engine: str, options: RunOptions) -> None:
    """Refuse ``steps_per_cycle`` and ``cycles`` beyond what the machine can do (:func:`gearmj.budget.require`):
    the steps of the cycles kept (the time method and MuJoCo keep every cycle, shooting one)."""
    if options.steps_per_cycle is None and options.cycles is None:
        return
    from gearmj.model.cost import train_coordinates

    steps = options.steps_per_cycle or train.solver.steps_per_cycle
    method = options.method or train.solver.method
    stored = (options.cycles or train.solver.cycles) if engine == "mujoco" or method == "time" else 1
    cost = budget.lumped_cost if engine == "lumped" else budget.mujoco_cost
    budget.require(f"{steps} steps per mesh cycle over {stored} cycles", cost(train_coordinates(train), steps, stored),
                   "use fewer steps_per_cycle (--steps-per-cycle) or cycles (--cycles)")


def closed_form(model: GearPair | GearTrain, engine: str | None, options: RunOptions) -> RunResult:
    """``method = "closed-form"``: the periodic DTE of He's SDOF helical model of a pair (He 7.3.2)."""
    from gearmj.sdof.response import closed_form_run

    pair = model.pair if isinstance(model, GearTrain) else model
    if options.dof != 1 or engine == "mujoco" or pair is None:
        raise ModelError("--method closed-form: the closed form is He's SDOF model of a gear pair; use --dof 1 "
                         "(lumped engine).")
    given = [name for name in ("cycles", "integrator") if getattr(options, name) is not None]
    refuse(given + options.unused_by("lumped") + (["drive"] if options.drive != "torque" else []), "the closed form")
    return closed_form_run(pair, steps_per_cycle=options.steps_per_cycle, harmonics=options.harmonics)


def run_on_mujoco(train: GearTrain, options: RunOptions, steps: int | None = None,
                  system: TrainSystem | None = None) -> RunResult:
    """MuJoCo from the start of ``options.initial`` (``shooting``: the lumped orbit, else the static deflection or
    rest; without a common period the static deflection, with a warning). ``system``: the compiled train."""
    from gearmj.mj import run_mujoco
    from gearmj.mj.runner import check_actual_phase

    if options.initial not in INITIAL_STATES:
        raise ModelError(f"initial = {options.initial!r} is not one of {', '.join(INITIAL_STATES)}.")
    if (options.dof or train.solver.dof) == 1:
        raise ModelError("--dof 1: the MuJoCo engine models the shafts on their bearings (dof 6 or 12; use --engine "
                         "lumped for the torsional model).")
    require_run_cost(train, "mujoco", options)
    system = compile_system(train, options.dof) if system is None else system
    check_actual_phase(system, options.phase)
    f_max = highest_natural_frequency(system)
    steps = steps or options.steps_per_cycle or mujoco_steps(system, train.solver.steps_per_cycle, f_max,
                                                             train.solver.timestep)
    check_rk4_stability(system.reference.period / steps, f_max)
    start, multiplier, notes = None, None, []
    initial = options.initial
    if initial == "shooting":
        start, multiplier = lumped_start(system, steps)
        if start is None:
            why = (system.period.reason or (f"mesh.contact: {contact_model_available(system)}"
                                            if contact_model_available(system) else "no converged lumped orbit"))
            notes.append(f"{why}: MuJoCo starts from the static deflection, not the periodic state.")
        initial = "static"
    result = run_mujoco(system, phase=options.phase, start=start, initial=initial, multiplier=multiplier,
                        cycles=options.cycles, steps=steps, harmonics=options.harmonics, tolerance=options.tolerance,
                        compiled=options.compiled, progress=options.progress, view=options.view)
    result.warnings[:0] = notes
    result.extra["initial"] = options.initial
    return result
