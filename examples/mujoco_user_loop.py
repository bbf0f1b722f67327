"""runlab's momentum controller in a MuJoCo loop of one's own, through the public API only.

The loop steps MuJoCo with its own ``mj_step`` and gives the controller, at each 1 ms tick,
what runlab's MuJoCo plant gives it: the state in runlab's coordinates
(:class:`~runlab.biped.MujocoMap`), the touchdowns and liftoffs of the debounced foot switch
(:class:`~runlab.biped.FootSwitch`), the apexes seen at ticks
(:class:`~runlab.biped.ApexDetector`) and, in stance and at a touchdown, the contact-aided
velocity (:class:`~runlab.biped.ContactAidedVelocity`). It is ``runlab biped run --plant mujoco``
without the failure checks and the logging, and gives the same numbers, bit for bit
(``tests/biped/test_user_loop.py``).

Run with ``.venv/bin/python examples/mujoco_user_loop.py``.
"""

from __future__ import annotations

import mujoco
import numpy as np

from runlab.biped import (
    FLIGHT,
    ApexDetector,
    ContactAidedVelocity,
    FootSwitch,
    MujocoMap,
    MujocoParams,
    PlanarBiped,
    default_controller,
    initial_state,
    mjcf_xml,
)
from runlab.slip import ApexState

DT = 1e-3  # control period [s]: the torque is held for DT / timestep MuJoCo steps


def main(strides: int = 3, height: float = 1.0, speed: float = 2.0) -> dict:
    """Run ``strides`` strides towards the apex ``(height [m], speed [m/s])``.

    Returns
    -------
    dict
        Per tick: ``t`` [s], ``q``, ``v`` (runlab's state), ``tau`` [N m] and ``mode``
        (``FLIGHT`` or the stance leg); and ``events``, ``(t, name, leg)``.
    """
    robot = PlanarBiped()
    settings = MujocoParams()
    model = mujoco.MjModel.from_xml_string(mjcf_xml(robot.params, settings))
    data = mujoco.MjData(model)
    read = MujocoMap(model)
    targets = [ApexState(height, speed)] * strides
    controller = default_controller(robot, targets)
    switch, apexes, aided = FootSwitch(settings), ApexDetector(), ContactAidedVelocity(robot)

    q, v = initial_state(robot, targets[0])  # an apex in flight
    data.qpos[:], data.qvel[:] = read.to_mujoco(q, v)  # the knees close the parallelograms
    mujoco.mj_forward(model, data)
    controller.start(0.0, q, v, lambda kind, value: None)
    n_sub = round(DT / model.opt.timestep)
    t, lifted, events, log = 0.0, 0, [], []

    def notify(name: str, tt: float, leg: int) -> None:
        events.append((tt, name, leg))
        # A touchdown is told with the velocity its stance's control calls will see.
        seen = aided.velocity(q, v, leg) if name == "touchdown" else v
        controller.notify(name, tt, q, seen, leg)

    while lifted < strides:
        q, v = read.state(data)
        forces, _ = read.foot_forces(data)  # (horizontal, vertical) [N] per foot
        stance = switch.mode
        contact = switch.update(t, forces[:, 1], read.feet(data))
        mode = switch.mode
        apex = apexes.update(t, q, v, robot.com_velocity(q, v)[1], mode == FLIGHT)
        if apex is not None:
            notify("apex", apex[0], FLIGHT)  # at the apex's time, with this tick's state
        if contact == "touchdown":
            notify(contact, t, mode)
        elif contact == "liftoff":
            notify(contact, t, stance)
            lifted += 1
        tau = controller.control(t, q, aided.velocity(q, v, mode), mode)
        log.append((t, q, v, tau, mode))
        data.ctrl[:] = tau  # the four hip motors, held over the tick
        mujoco.mj_step(model, data, n_sub)
        t += DT
    t_, q_, v_, tau_, mode_ = zip(*log, strict=True)
    return {"t": np.array(t_), "q": np.array(q_), "v": np.array(v_), "tau": np.array(tau_),
            "mode": np.array(mode_), "events": events}  # fmt: skip


if __name__ == "__main__":
    out = main()
    apex = [round(float(t), 3) for t, name, _ in out["events"] if name == "apex"]
    print(f"{len(out['t'])} ticks, {out['t'][-1]:.3f} s; apexes at {apex} s")
