"""The planar biped as a MuJoCo model: an MJCF generated from :class:`BipedParams`.

Kept free of the ``mujoco`` import: this module writes the XML text and holds the settings
of the MuJoCo plant (:class:`MujocoParams`); :mod:`runlab.biped.mujoco_plant` loads it.

The model (MuJoCo's x-z plane is runlab's x-y plane; z up):

- **Root:** the trunk body carries three joints, slide ``x``, slide ``z`` and hinge
  ``pitch`` about ``-y`` (so that a positive angle turns +x towards +z, counter-clockwise as
  runlab's ``th``). The trunk COM sits ``d_b`` above the hip along the trunk axis.
- **Legs:** the kinematic tree of :mod:`runlab.biped.model` (the URDF's): upper links A
  and B hinge on the hip (``a_i``, ``b_i``, relative to the trunk), a lower link hinges on
  each knee (``knee_a_i``, ``knee_b_i``). The parallelogram is closed by a MuJoCo
  ``connect`` equality constraint between the ends of the two lower links (sites
  ``foot_a_i`` and ``foot_b_i``), a soft constraint solved with the contacts. Every joint
  turns about ``-y``, every link lies along its body's +x: runlab's tree coordinates
  ``q_tree = G q`` are MuJoCo's ``qpos`` in its joint order.
- **Feet:** a sphere of radius ``foot_radius`` centred on the end of lower link A (the
  foot point of runlab). The floor is a plane ``foot_radius`` below ``z = 0``, so that a
  foot touches where runlab's touches, at height 0. Contact is MuJoCo's soft contact
  (``contact_timeconst``, critically damped) with Coulomb friction ``friction``; only
  feet and ground collide.
- **Motors:** one ``motor`` per hip joint (``a1, b1, a2, b2``), gear 1, unlimited (the
  limits of :mod:`runlab.biped.actuators` are applied by the simulator, as on runlab's
  plant).
- **Ground step:** an optional box whose top is ``height`` from ``x = step_x`` on.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass

from runlab.biped.params import BipedParams
from runlab.parameters import bool_param, choice_param, int_param, param, validate

#: MuJoCo's joint names, in ``qpos`` order (the URDF tree's order).
JOINTS = ("x", "z", "pitch", "a1", "knee_a1", "b1", "knee_b1", "a2", "knee_a2", "b2", "knee_b2")
#: The integrators MuJoCo offers.
INTEGRATORS = ("RK4", "Euler", "implicit", "implicitfast")


@dataclass(frozen=True)
class MujocoParams:
    """Settings of the MuJoCo plant.

    Attributes
    ----------
    timestep : float
        MuJoCo's time step [s]; a control tick runs ``dt / timestep`` of them (an integer).
    integrator : str
        MuJoCo's integrator.
    foot_radius : float
        Radius of the spherical feet [m] (small: the paper's feet are points).
    contact_timeconst : float
        Time constant of the soft contact (MuJoCo ``solref[0]``, damping ratio 1) [s]; a
        shorter one penetrates less. At least twice ``timestep``.
    closure_timeconst : float
        The same for the parallelogram's loop-closure constraint [s].
    closure_impedance : float
        MuJoCo's ``solimp`` impedance ``d`` of the loop closure (closer to 1 is harder; the
        constraint force falls short of the rigid one by about ``1 - d``, so a leg's
        accelerations differ by ~0.1% at 0.999: the default is MuJoCo's hardest) [-].
    contact_impedance : float
        The same for the foot contacts (MuJoCo's default 0.9 to 0.95) [-].
    impratio : float
        MuJoCo's ratio of frictional to normal constraint impedance; above 1 the friction
        is harder than the normal contact, so a loaded foot creeps less [-].
    landing_window, liftoff_ticks, liftoff_clearance, liftoff_load : float, int, float, float
        The foot switch's debounce. A stance foot has lifted off when it carries no load
        and is ``liftoff_clearance`` [m] above where it landed, or, after the first
        ``landing_window`` [s] of stance, when it has carried no load for
        ``liftoff_ticks`` ticks in a row, having carried ``liftoff_load`` [N] since that
        window. A soft contact lets a foot skip off the ground for a few milliseconds
        while landing, and chatter for a tick under load; and a SLIP stance starts at no
        leg force, so a foot that has landed can hover a fraction of a millimetre above
        the ground until the leg loads (the designed gaits' stances, 20 to 30 ms). A
        robot's contact estimate (a leg spring's deflection, with hysteresis) would call
        none of these a liftoff.
    noslip_iterations : int
        Iterations of MuJoCo's no-slip post-solver, which removes the creep of the soft
        friction constraint (0: off) [-].
    contact_aided : bool
        In stance, give the controller the measured velocity projected onto the stance
        constraint (the foot taken as fixed), as a robot's leg odometry would
        (:mod:`runlab.biped.mujoco_plant`).
    solver_iterations : int
        Iterations of MuJoCo's constraint solver (Newton).
    """

    timestep: float = param(1e-4, unit="s", lo=1e-6, hi=1e-2, source="design choice")
    integrator: str = choice_param("implicitfast", INTEGRATORS)
    foot_radius: float = param(0.002, unit="m", lo=1e-4, hi=0.1, source="design choice")
    contact_timeconst: float = param(0.002, unit="s", lo=1e-5, hi=0.5, source="design choice")
    closure_timeconst: float = param(0.002, unit="s", lo=1e-5, hi=0.5, source="design choice")
    closure_impedance: float = param(0.9999, unit="-", lo=0.5, hi=0.9999,
                                     source="MuJoCo's largest")  # fmt: skip
    contact_impedance: float = param(0.9, unit="-", lo=0.5, hi=0.9999, source="MuJoCo's default")
    impratio: float = param(10.0, unit="-", lo=1.0, hi=1000.0,
                            source="MuJoCo's advice for elliptic cones")  # fmt: skip
    landing_window: float = param(0.02, unit="s", lo=0.0, hi=0.2, source="design choice")
    liftoff_ticks: int = int_param(3, lo=1, hi=100)
    liftoff_clearance: float = param(0.002, unit="m", lo=0.0, hi=0.1, source="design choice")
    liftoff_load: float = param(100.0, unit="N", lo=0.0, hi=1e5, source="design choice")
    noslip_iterations: int = int_param(10, lo=0, hi=1000)
    contact_aided: bool = bool_param(True)
    solver_iterations: int = int_param(100, lo=1, hi=10000)

    def __post_init__(self) -> None:
        validate(self)
        from runlab.errors import InvalidParameter

        for name in ("contact_timeconst", "closure_timeconst"):
            if getattr(self, name) < 2 * self.timestep:
                raise InvalidParameter(f"MujocoParams.{name}", getattr(self, name),
                                       f">= 2 timestep = {2 * self.timestep:g} [s]")  # fmt: skip


def _v(*xs: float) -> str:
    return " ".join(repr(float(x)) for x in xs)


def _terrain(edges: tuple[tuple[float, float], ...], r: float, contact: str) -> tuple[float, str]:
    """The floor plane's height and the boxes of the ground over ``edges`` (a foot centre
    of radius ``r`` touches a level ``h`` at ``h``): the plane lies at the lowest level, a
    box runs from each higher stretch's edge to the next (the last 100 m long)."""
    if not edges:
        return -r, ""
    xs = [e[0] for e in edges]
    # Each stretch's centre and half length; the outer two are 100 m long.
    spans = [(xs[0] - 50.0, 50.0)]
    spans += [((a + b) / 2, (b - a) / 2) for a, b in itertools.pairwise(xs)]
    spans.append((xs[-1] + 50.0, 50.0))
    levels = [0.0] + [e[1] for e in edges]
    low = min(levels)
    bottom = low - 1.0
    boxes = []
    for (x, half), h in zip(spans, levels, strict=True):
        if h == low:
            continue
        top = h - r
        boxes.append(f'<geom name="step{len(boxes)}" type="box" '
                     f'pos="{_v(x, 0, (top + bottom) / 2)}" '
                     f'size="{_v(half, 1.0, (top - bottom) / 2)}" contype="0" '
                     f'conaffinity="1" {contact}/>')  # fmt: skip
    return low - r, "".join(boxes)


def mjcf_xml(params: BipedParams | None = None, settings: MujocoParams | None = None, *,
             friction: float = 1.0,
             ground_step: tuple[float, float] = (0.0, 0.0),
             ground_profile: tuple[tuple[float, float], ...] = ()) -> str:  # fmt: skip
    """The MJCF text of the biped (see the module docstring for the model).

    Parameters
    ----------
    params
        Masses and lengths (default the paper's).
    settings
        Time step, contact and constraint settings.
    friction
        Coulomb friction coefficient of the foot-ground contact [-].
    ground_step
        ``(x_step, height)``: the ground is ``height`` from ``x_step`` on [m]; (0, 0): flat.
    ground_profile
        A ground of many steps instead, ``(x_k, h_k)`` edges as
        :attr:`~runlab.biped.options.SimOptions.ground_profile`: the floor plane lies at
        the lowest level, and a box ``step<i>`` carries each higher stretch.

    Returns
    -------
    str
        A complete MJCF document.
    """
    p = params or BipedParams()
    s = settings or MujocoParams()
    d, r = p.link_length, s.foot_radius
    solimp = _v(s.contact_impedance, s.contact_impedance, 0.001)
    closure_solimp = _v(s.closure_impedance, s.closure_impedance, 0.001)
    link_inertia = _v(p.link_inertia, p.link_inertia, p.link_inertia)
    hinge = 'type="hinge" axis="0 -1 0"'

    def link(name: str, body: str) -> str:
        return (f'<joint name="{name}" {hinge}/>'
                f'<inertial pos="{_v(d / 2, 0, 0)}" mass="{p.link_mass!r}" '
                f'diaginertia="{link_inertia}"/>'
                f'<geom class="visual" type="capsule" fromto="0 0 0 {_v(d, 0, 0)}"/>'
                f'<site name="{body}" pos="{_v(d, 0, 0)}" size="0.005"/>')  # fmt: skip

    # Both sides of a contact carry the same settings: MuJoCo mixes the two geoms' own.
    contact = (f'friction="{_v(friction, 0.005, 0.0001)}" '
               f'solref="{_v(s.contact_timeconst, 1.0)}" solimp="{solimp}"')  # fmt: skip
    legs = []
    for i in (1, 2):
        foot = (f'<geom name="foot{i}" type="sphere" pos="{_v(d, 0, 0)}" size="{r!r}" '
                f'contype="1" conaffinity="0" {contact}/>')  # fmt: skip
        legs.append(
            f'<body name="upper_a{i}">{link(f"a{i}", f"knee_a{i}")}'
            f'<body name="lower_a{i}" pos="{_v(d, 0, 0)}">{link(f"knee_a{i}", f"foot_a{i}")}'
            f"{foot}</body></body>"
            f'<body name="upper_b{i}">{link(f"b{i}", f"knee_b{i}")}'
            f'<body name="lower_b{i}" pos="{_v(d, 0, 0)}">{link(f"knee_b{i}", f"foot_b{i}")}'
            f"</body></body>"
        )  # fmt: skip
    edges = tuple(ground_profile) or ((ground_step,) if ground_step[1] != 0.0 else ())
    floor, step = _terrain(edges, r, contact)
    closures = "".join(
        f'<connect site1="foot_a{i}" site2="foot_b{i}" solref="{_v(s.closure_timeconst, 1.0)}" '
        f'solimp="{closure_solimp}"/>'
        for i in (1, 2)
    )  # fmt: skip
    motors = "".join(f'<motor name="{j}" joint="{j}" gear="1"/>' for j in ("a1", "b1", "a2", "b2"))
    return f"""<mujoco model="runlab_planar_biped">
  <!-- Generated by runlab.biped.mjcf from BipedParams: {p} -->
  <compiler angle="radian" inertiafromgeom="false" autolimits="true"/>
  <option timestep="{s.timestep!r}" gravity="{_v(0, 0, -p.gravity)}" integrator="{s.integrator}"
          iterations="{s.solver_iterations}" noslip_iterations="{s.noslip_iterations}"
          cone="elliptic" impratio="{s.impratio!r}"/>
  <default>
    <default class="visual"><geom contype="0" conaffinity="0" size="0.02" rgba="0.5 0.5 0.6 1"/>
    </default>
  </default>
  <worldbody>
    <geom name="floor" type="plane" pos="{_v(0, 0, floor)}" size="0 0 1" contype="0" conaffinity="1"
          {contact}/>
    {step}
    <body name="trunk">
      <joint name="x" type="slide" axis="1 0 0"/>
      <joint name="z" type="slide" axis="0 0 1"/>
      <joint name="pitch" {hinge}/>
      <inertial pos="{_v(0, 0, p.trunk_com_offset)}" mass="{p.trunk_mass!r}"
                diaginertia="{_v(p.trunk_inertia, p.trunk_inertia, p.trunk_inertia)}"/>
      <geom class="visual" type="capsule" fromto="0 0 0 {_v(0, 0, 2 * p.trunk_com_offset)}"
            size="0.05"/>
      {"".join(legs)}
    </body>
  </worldbody>
  <equality>{closures}</equality>
  <actuator>{motors}</actuator>
</mujoco>
"""
