"""MJCF of the simple hand, generated from a :class:`SimpleHandSpec`.

The hand is written as parts (default classes, the body tree, tendons, actuators,
sensors) that a scene (``simplehands.sim.scene``) puts into one ``<mujoco>`` model,
menagerie-style: a ``simple_hand`` default class with ``collision`` and ``visual``
children, and an XML comment beside every tuned contact or actuator parameter.

Frames (docs/conventions.md): the ``palm`` body's frame is the hand frame H: origin at
the palm centre on its surface, z along the palm normal, x toward finger 0's pivot.
Finger i's hinge sits at the rim (R cos phi_i, R sin phi_i, 0) with its axis tangent to
the rim, so theta = 0 points along z and theta grows as the finger closes toward the
centre. The finger axis passes through the pivot on the palm plane, as in the paper's
finger-angle formula (Sec. 2.2), so a finger of radius rho touches a sphere where a
line finger touches a sphere of radius r + rho.

The wrist (approach z, position x-y, yaw about z) is four joints in the *world* frame
above the palm body, each driven by an integrated-velocity servo: the controller sets
a speed and MuJoCo integrates the target inside the step, so episodes step many times
per Python call. The approach servo's force is limited (``wrist_force``): a compliant
wrist that the floor can push up while the fingers sweep down (a stiff one jams them).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from simplehands.hands.simple_hand import Coupling, SimpleHandSpec

#: Names the simulation layer looks up.
PALM_BODY = "palm"
WRIST_JOINTS = ("wrist_x", "wrist_y", "wrist_z", "wrist_yaw")
SHAFT_JOINT = "shaft"

# Contact softness of the hand's surfaces: a time constant of twice the default 2 ms
# step (the smallest MuJoCo recommends) and impedance 0.99 keep penetrations in the
# tens of micrometres, which is what lets the settled encoders match the analytic
# contact angle within 1 mrad (tests/sim/test_agreement.py). (tuned)
HAND_SOLREF = "0.004 1"
HAND_SOLIMP = "0.99 0.999 0.001"
#: The time constant of every contact in steps: 2, the stiffest MuJoCo accepts.
SOLREF_STEPS = 2.0


def contact_solref(timestep: float) -> str:
    """Contact ``solref`` for a MuJoCo step: time constant ``SOLREF_STEPS`` steps,
    critically damped (``HAND_SOLREF`` at the default 2 ms step).

    A fixed 4 ms constant kept contacts as soft at a shorter step as at 2 ms; following
    the step, a finer step is also a harder contact: at 0.5 ms the deepest hand-part
    penetration in bin grasps fell from 7.7 mm to 0.12 mm (docs/derivations/contacts.md).
    """
    return f"{_f(SOLREF_STEPS * timestep)} 1"


# Joint limits: the default solreflimit let a strong actuator overshoot by 0.06 rad;
# 5 ms held it within 0.01 rad (measured on this hand). (tuned)
LIMIT_SOLREF = "0.005 1"
#: The pivot hub's axis along the hinge (finger frame y).
HUB_QUAT = "0.7071067811865476 0.7071067811865476 0 0"


@dataclass(frozen=True, slots=True)
class HandMJCF:
    """The hand's MJCF, in the pieces a scene assembles.

    Attributes
    ----------
    defaults, body, tendons, actuators, sensors : str
        XML fragments for ``<default>``, ``<worldbody>``, ``<tendon>``,
        ``<actuator>`` and ``<sensor>``.
    """

    defaults: str
    body: str
    tendons: str
    actuators: str
    sensors: str
    contacts: str


def mjcf_num(x: float) -> str:
    """A float as MJCF text, round-trip exact (every generated model uses it, so a spec
    value reaches MuJoCo unrounded)."""
    return repr(float(x))


def mjcf_vec(*xs: float) -> str:
    """Floats as one space-separated MJCF attribute, each round-trip exact."""
    return " ".join(mjcf_num(x) for x in xs)


_f, _vec = mjcf_num, mjcf_vec


def hand_mjcf(
    spec: SimpleHandSpec,
    *,
    mount: tuple[float, float, float] = (0.0, 0.0, 0.0),
    palm_quat: tuple[float, float, float, float] = (1.0, 0.0, 0.0, 0.0),
    timestep: float = 0.002,
) -> HandMJCF:
    """Generate the hand's MJCF pieces.

    Parameters
    ----------
    spec : SimpleHandSpec
    mount : (3,) float, m
        World position of the wrist (the palm centre when the wrist joints are 0).
    palm_quat : (4,) float, wxyz
        Orientation of the hand frame in the world: identity is palm-up,
        ``(0, 1, 0, 0)`` palm-down (reaching from above).
    timestep : float, s
        The scene's MuJoCo step: the contacts' time constant follows it
        (:func:`contact_solref`).

    Returns
    -------
    HandMJCF
    """
    s = spec
    solref = contact_solref(timestep)
    contact = (
        f'condim="1" friction="{_f(s.friction)} 0 0"'
        if s.friction == 0.0
        else f'condim="3" friction="{_f(s.friction)} 0.005 0.0001"'
    )
    defaults = f"""
    <default class="simple_hand">
      <!-- The wrist and palm float at gravity compensation: the wrist servos then carry
           no weight, so the approach force limit is exactly how hard the hand pushes;
           finger weight would bias the springs, which the paper's model omits. -->
      <joint damping="{_f(s.finger_damping)}" armature="2e-5"/>
      <!-- armature: reflected inertia of a small geared drive (real); it also keeps the
           light fingers stable at the 2 ms step. (tuned) -->
      <default class="collision">
        <!-- priority 1: the hand's friction/condim decide every hand-object contact,
             whatever the objects' own surfaces are. solref {solref}: a time
             constant of twice the step, the stiffest MuJoCo recommends; solimp impedance
             0.99: together ~10 um penetrations, so the settled encoders match the
             analytic contact angle within 1 mrad. (tuned) -->
        <geom group="3" priority="1" {contact} solref="{solref}" solimp="{HAND_SOLIMP}"
              rgba="0.75 0.75 0.8 1"/>
      </default>
      <default class="visual">
        <geom group="2" contype="0" conaffinity="0" density="0" rgba="0.3 0.3 0.35 1"/>
      </default>
    </default>"""

    fingers = []
    hub = _vec(1.3 * s.finger_radius, s.finger_radius)
    for i, phi in enumerate(s.finger_azimuths):
        px, py = s.palm_radius * math.cos(phi), s.palm_radius * math.sin(phi)
        q = (math.cos(0.5 * phi), 0.0, 0.0, math.sin(0.5 * phi))
        fingers.append(f"""
          <body name="finger_{i}" pos="{_vec(px, py, 0.0)}" quat="{_vec(*q)}" gravcomp="1">
            <!-- solreflimit 5 ms: the default let the closing torque overshoot the limit
                 by 0.06 rad; 5 ms held it within 0.01 rad (measured). (tuned) -->
            <joint name="finger_{i}" type="hinge" axis="0 -1 0"
                   range="{_vec(s.open_angle, s.close_limit)}" solreflimit="{LIMIT_SOLREF}"/>
            <geom name="finger_{i}" class="collision" type="capsule" size="{_f(s.finger_radius)}"
                  fromto="0 0 0 0 0 {_f(s.finger_length)}" mass="{_f(s.finger_mass)}"/>
            <geom class="visual" type="cylinder" size="{hub}" quat="{HUB_QUAT}"/>
          </body>""")

    shaft = ""
    if s.coupling != Coupling.THREE_SPRING:
        shaft = f"""
          <!-- The single actuator coordinate of Sec. 2.2: a motor shaft the finger springs
               pull against. -->
          <body name="shaft" pos="0 0 {_f(-0.5 * s.palm_thickness)}" gravcomp="1">
            <joint name="{SHAFT_JOINT}" type="hinge" axis="0 0 1"
                   damping="{_f(s.shaft_damping)}" armature="1e-4"/>
            <!-- damping shaft_damping (0.03 N m s/rad by default: closes the free fingers
                 in about close_time) (tuned); armature: a small motor's rotor through its
                 gearbox (real) -->
            <inertial pos="0 0 0" mass="0.01" diaginertia="1e-6 1e-6 1e-6"/>
          </body>"""

    finger_xml = "".join(fingers)
    body = f"""
    <body name="wrist" pos="{_vec(*mount)}" childclass="simple_hand" gravcomp="1">
      <joint name="wrist_x" type="slide" axis="1 0 0" damping="0" armature="0"/>
      <joint name="wrist_y" type="slide" axis="0 1 0" damping="0" armature="0"/>
      <joint name="wrist_z" type="slide" axis="0 0 1" damping="0" armature="0"/>
      <joint name="wrist_yaw" type="hinge" axis="0 0 1" damping="0" armature="0"/>
      <inertial pos="0 0 0" mass="0.2" diaginertia="2e-4 2e-4 2e-4"/>
      <body name="{PALM_BODY}" quat="{_vec(*palm_quat)}" gravcomp="1">
        <site name="hand_frame" pos="0 0 0" size="0.002" group="4"/>
        <geom name="palm" class="collision" type="cylinder"
              size="{_f(s.palm_radius)} {_f(0.5 * s.palm_thickness)}"
              pos="0 0 {_f(-0.5 * s.palm_thickness)}" mass="{_f(s.palm_mass)}"/>{shaft}{finger_xml}
      </body>
    </body>"""

    tendons = ""
    if s.coupling != Coupling.THREE_SPRING:
        # A fixed tendon of length theta_i - shaft with a zero-length spring is the
        # finger spring between finger i and the shared actuator coordinate.
        tendons = "".join(
            f"""
    <fixed name="spring_{i}" stiffness="{_f(s.finger_stiffness)}" springlength="0">
      <joint joint="finger_{i}" coef="1"/>
      <joint joint="{SHAFT_JOINT}" coef="-1"/>
    </fixed>"""
            for i in range(s.n_fingers)
        )

    wrist = f"""
    <!-- Wrist servos: stiff in x, y and yaw (tuned: 2000 N/m, critically damped for the
         0.6 kg hand); the approach z is force-limited at wrist_force (compliant wrist). -->
    <intvelocity name="wrist_x" joint="wrist_x" kp="2000" kv="70" actrange="-10 10"
                 forcerange="-50 50"/>
    <intvelocity name="wrist_y" joint="wrist_y" kp="2000" kv="70" actrange="-10 10"
                 forcerange="-50 50"/>
    <intvelocity name="wrist_z" joint="wrist_z" kp="1000" kv="50" actrange="-10 10"
                 forcerange="{_vec(-s.wrist_force, s.wrist_force)}"/>
    <intvelocity name="wrist_yaw" joint="wrist_yaw" kp="20" kv="0.5" actrange="-100 100"
                 forcerange="-5 5"/>"""
    if s.coupling == Coupling.FOUR_SPRING:
        close = f"""
    <!-- Sec. 2.2's soft actuator spring k_m; its offset ramps to the very large
         motor_offset, so the shaft torque barely changes over the fingers' travel. -->
    <intvelocity name="close" joint="{SHAFT_JOINT}" kp="{_f(s.motor_stiffness)}"
                 actrange="{_vec(s.open_angle, s.motor_offset)}"/>"""
    elif s.coupling == Coupling.STALL:
        close = f"""
    <!-- A stiff shaft servo (kp 5 N m/rad, tuned for the 2 ms step) whose torque saturates
         at stall_torque: it stalls there once the fingers are blocked. -->
    <intvelocity name="close" joint="{SHAFT_JOINT}" kp="5" kv="0.02"
                 actrange="{_vec(s.open_angle, s.open_angle + 4.0 * math.pi)}"
                 forcerange="{_vec(-s.stall_torque, s.stall_torque)}"/>"""
    else:
        close = "".join(
            f"""
    <!-- finger spring k_f whose offset ramps to finger_offset (three-spring, Sec. 2) -->
    <intvelocity name="close_{i}" joint="finger_{i}" kp="{_f(s.finger_stiffness)}"
                 actrange="{_vec(s.open_angle, s.finger_offset)}"/>"""
            for i in range(s.n_fingers)
        )
    sensors = "".join(
        f"""
    <jointpos name="encoder_{i}" joint="finger_{i}"/>"""
        for i in range(s.n_fingers)
    )
    # Fingers pass through each other: the paper's line fingers meet at the palm centre
    # when nothing is between them, and a finger-finger contact would stop them above a
    # small sphere, which the analysis of Sec. 2 does not model.
    contacts = "".join(
        f"""
    <exclude body1="finger_{i}" body2="finger_{j}"/>"""
        for i in range(s.n_fingers)
        for j in range(i + 1, s.n_fingers)
    )
    return HandMJCF(defaults, body, tendons, wrist + close, sensors, contacts)


def close_actuators(spec: SimpleHandSpec) -> tuple[str, ...]:
    """Names of the actuators whose integrated command closes the hand."""
    if spec.coupling == Coupling.THREE_SPRING:
        return tuple(f"close_{i}" for i in range(spec.n_fingers))
    return ("close",)


def close_target(spec: SimpleHandSpec) -> float:
    """Final command of the closing actuators (rad)."""
    if spec.coupling == Coupling.FOUR_SPRING:
        return spec.motor_offset
    if spec.coupling == Coupling.STALL:
        return spec.open_angle + 4.0 * math.pi
    return spec.finger_offset
