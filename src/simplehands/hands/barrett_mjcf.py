"""MJCF of the Barrett BH8-280, generated from a :class:`BarrettHandSpec`.

Frames (docs/conventions.md): the ``bh_palm`` body is the hand frame H, origin at the
palm centre on its face, z along the palm normal (toward the fingers), finger 3 on +y.
Fingers 1 and 2 sit on knuckles that turn about the palm normal at x = +Aw and x = -Aw
(joints ``spread_1``/``spread_2``, kept equal by an equality: one DOF); at spread 0
their knuckles point to -y, opposite finger 3, and at 180 degrees beside it. Each
finger's proximal hinge is A1 from its spread axis; theta = 0 points along z (open) and
theta grows as the finger closes toward the palm axis.

Drive (the TorqueSwitch, module docstring of :mod:`simplehands.hands.barrett`): finger
k's motor is a stiff position servo on the fixed tendon ``drive_k = prox_k + dist_k``;
the equality ``couple_k`` (dist = ratio * prox) is the engaged clutch, so the motor
moves both links together. The episode (:mod:`simplehands.sim.barrett_episode`) ramps
each motor's command but never lets it lead the tendon by more than
``motor_torque / motor_kp``: the motor pushes with at most ``motor_torque`` and stalls
there, while a load that tries to open the finger meets the servo's full stiffness (up
to ``HOLD_TORQUE``), as a worm drive cannot be back-driven. When the proximal link is
stopped by contact and the clutch carries more than ``breakaway_torque`` the episode
switches ``couple_k`` off and ``hold_k`` on (the worm holds the proximal link where it
stopped); from then on the motor closes the distal link alone.

The palm hangs from the arm: a free joint welded to the mocap body ``bh_mount``, so the
arm is stiff but moving it gives the hand real velocities (a mocap body moved directly
would teleport the fingers, and contacts would not carry friction through the lift).
The model's joints are the hand's 8 hinges, the palm's and the object's free joints.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from simplehands.hands.barrett import BarrettHandSpec
from simplehands.hands.mjcf import mjcf_num as _f
from simplehands.hands.mjcf import mjcf_vec as _vec

#: Names the simulation layer looks up.
BARRETT_PALM = "bh_palm"
FINGERS = (1, 2, 3)

# Contacts as stiff as the simple hand's (hands/mjcf.py): 4 ms time constant at a 1 ms
# step, impedance 0.99. (tuned)
BH_SOLREF = "0.004 1"
BH_SOLIMP = "0.99 0.999 0.001"
LIMIT_SOLREF = "0.005 1"
#: The most a finger servo resists being opened (N m): the worm drive's holding
#: torque, many times the motor's driving torque. (tuned)
HOLD_TORQUE = 20.0
#: Body the arm moves (a mocap body) and the palm's free joint welded to it.
BARRETT_MOUNT = "bh_mount"


@dataclass(frozen=True, slots=True)
class BarrettMJCF:
    """The hand's MJCF pieces a scene assembles (as :class:`~simplehands.hands.HandMJCF`)."""

    defaults: str
    body: str
    tendons: str
    equalities: str
    actuators: str
    sensors: str
    contacts: str


def _axis_angle_quat(axis: tuple[float, float, float], angle: float) -> tuple[float, ...]:
    s = math.sin(0.5 * angle)
    return (math.cos(0.5 * angle), axis[0] * s, axis[1] * s, axis[2] * s)


def _finger(s: BarrettHandSpec, k: int) -> str:
    """Proximal and distal links of finger ``k``, in a frame whose +y faces the palm axis."""
    ht, hw = s.link_half_thickness, s.link_half_width
    bend = _axis_angle_quat((-1.0, 0.0, 0.0), s.distal_bend)
    return f"""
            <body name="prox_{k}" gravcomp="1">
              <joint name="prox_{k}" axis="-1 0 0" range="0 {_f(s.proximal_max)}"
                     solreflimit="{LIMIT_SOLREF}"/>
              <geom name="prox_{k}" class="bh_collision" type="box"
                    size="{_vec(hw, ht, 0.5 * s.proximal_length)}"
                    pos="0 0 {_f(0.5 * s.proximal_length)}" mass="{_f(s.link_mass)}"/>
              <body name="dist_{k}" pos="0 0 {_f(s.proximal_length)}" quat="{_vec(*bend)}"
                    gravcomp="1">
                <joint name="dist_{k}" axis="-1 0 0" range="0 {_f(s.distal_max)}"
                       solreflimit="{LIMIT_SOLREF}"/>
                <geom name="dist_{k}" class="bh_collision" type="box"
                      size="{_vec(0.9 * hw, ht, 0.5 * s.distal_length)}"
                      pos="0 0 {_f(0.5 * s.distal_length)}" mass="{_f(0.6 * s.link_mass)}"/>
              </body>
            </body>"""


def barrett_mjcf(
    spec: BarrettHandSpec,
    *,
    mount: tuple[float, float, float] = (0.0, 0.0, 0.5),
    palm_quat: tuple[float, float, float, float] = (0.0, 1.0, 0.0, 0.0),
) -> BarrettMJCF:
    """Generate the Barrett hand's MJCF pieces.

    Parameters
    ----------
    spec : BarrettHandSpec
    mount : (3,) float, m
        World position of the palm centre (the mocap body's start).
    palm_quat : (4,) float, wxyz
        Orientation of the hand frame in the world; the default is palm-down.

    Returns
    -------
    BarrettMJCF
    """
    s = spec
    contact = (
        f'condim="1" friction="{_f(s.friction)} 0 0"'
        if s.friction == 0.0
        else f'condim="3" friction="{_f(s.friction)} 0.005 0.0001"'
    )
    defaults = f"""
    <default class="barrett">
      <!-- damping and armature: the 125:1 worm drive's reflected inertia and losses,
           which also keep the stiff servos stable at a 1 ms step. (tuned) -->
      <joint type="hinge" damping="0.05" armature="0.002"/>
      <default class="bh_collision">
        <!-- priority 1: the hand's moderate friction decides every hand-object contact.
             solref/solimp as stiff as the simple hand's. (tuned) -->
        <geom group="3" priority="1" {contact} solref="{BH_SOLREF}" solimp="{BH_SOLIMP}"
              rgba="0.55 0.55 0.6 1"/>
      </default>
      <default class="bh_visual">
        <geom group="2" contype="0" conaffinity="0" density="0" rgba="0.25 0.25 0.3 1"/>
      </default>
    </default>"""
    z0 = s.link_half_thickness  # the proximal hinges sit a link thickness off the face
    knuckles = []
    for k, (x, axis) in ((1, (s.spread_offset, "0 0 1")), (2, (-s.spread_offset, "0 0 -1"))):
        knuckles.append(f"""
        <body name="knuckle_{k}" pos="{_vec(x, 0.0, 0.0)}" gravcomp="1">
          <joint name="spread_{k}" axis="{axis}" range="0 {_f(s.spread_max)}"
                 solreflimit="{LIMIT_SOLREF}"/>
          <inertial pos="0 {_f(-0.5 * s.knuckle_length)} {_f(z0)}" mass="{_f(s.link_mass)}"
                    diaginertia="2e-5 2e-5 2e-5"/>
          <geom class="bh_visual" type="box"
                size="{_vec(0.8 * s.link_half_width, 0.5 * s.knuckle_length, 0.5 * z0)}"
                pos="0 {_f(-0.5 * s.knuckle_length)} {_f(0.5 * z0)}"/>
          <body name="finger_{k}" pos="{_vec(0.0, -s.knuckle_length, z0)}">{_finger(s, k)}
          </body>
        </body>""")
    # Finger 3 is fixed on +y; its frame turned half a turn so its +y faces the axis.
    knuckles.append(f"""
        <body name="finger_3" pos="{_vec(0.0, s.knuckle_length, z0)}" quat="0 0 0 1">{_finger(s, 3)}
        </body>""")
    body = f"""
    <body name="{BARRETT_MOUNT}" mocap="true" pos="{_vec(*mount)}" quat="{_vec(*palm_quat)}"/>
    <body name="{BARRETT_PALM}" pos="{_vec(*mount)}" quat="{_vec(*palm_quat)}"
          childclass="barrett" gravcomp="1">
      <freejoint name="bh_base"/>
      <site name="hand_frame" pos="0 0 0" size="0.002" group="4"/>
      <geom name="bh_palm" class="bh_collision" type="cylinder"
            size="{_vec(s.palm_radius, 0.5 * s.palm_thickness)}"
            pos="0 0 {_f(-0.5 * s.palm_thickness)}" mass="{_f(s.palm_mass)}"/>{"".join(knuckles)}
    </body>"""
    tendons = "".join(
        f"""
    <fixed name="drive_{k}">
      <joint joint="prox_{k}" coef="1"/>
      <joint joint="dist_{k}" coef="1"/>
    </fixed>"""
        for k in FINGERS
    )
    equalities = f"""
    <!-- the arm: the palm welded to the mount; a 10 ms time constant (tuned: stiff, and
         stable with the 0.9 kg hand at the 1 ms step) -->
    <weld name="arm" body1="{BARRETT_MOUNT}" body2="{BARRETT_PALM}" solref="0.01 1"/>
    <!-- fingers 1 and 2 spread synchronously and symmetrically: one DOF -->
    <joint name="spread_sync" joint1="spread_2" joint2="spread_1" polycoef="0 1 0 0 0"/>"""
    equalities += "".join(
        f"""
    <!-- the engaged TorqueSwitch: dist = coupling_ratio * prox (48/140 of the ranges) -->
    <joint name="couple_{k}" joint1="dist_{k}" joint2="prox_{k}"
           polycoef="0 {_f(s.coupling_ratio)} 0 0 0"/>
    <!-- the worm holding the proximal link after a breakaway (its angle set then) -->
    <joint name="hold_{k}" joint1="prox_{k}" polycoef="0 0 0 0 0" active="false"/>"""
        for k in FINGERS
    )
    actuators = f"""
    <!-- spread: a stiff position servo (tuned: 10 N m/rad), torque-limited (real) -->
    <position name="spread" joint="spread_1" kp="10" kv="0.5" ctrlrange="0 {_f(s.spread_max)}"
              forcerange="-2 2"/>"""
    actuators += "".join(
        f"""
    <!-- finger motor {k}: a stiff position servo on the drive tendon (motor_kp); the
         episode keeps its command within motor_torque / motor_kp of the tendon, and the
         force range is the worm's holding torque. -->
    <position name="finger_{k}" tendon="drive_{k}" kp="{_f(s.motor_kp)}" kv="0.3"
              ctrlrange="0 {_f(s.motor_max)}" forcerange="{_vec(-HOLD_TORQUE, HOLD_TORQUE)}"/>"""
        for k in FINGERS
    )
    sensors = """
    <jointpos name="enc_spread" joint="spread_1"/>"""
    sensors += "".join(
        f"""
    <jointpos name="enc_prox_{k}" joint="prox_{k}"/>
    <jointpos name="enc_dist_{k}" joint="dist_{k}"/>"""
        for k in FINGERS
    )
    # The fingers pass through each other when they meet over an empty palm: a
    # finger-finger jam would stop them where the paper's analysis has no contact.
    links = [f"{p}_{k}" for k in FINGERS for p in ("prox", "dist")]
    contacts = "".join(
        f"""
    <exclude body1="{a}" body2="{b}"/>"""
        for i, a in enumerate(links)
        for b in links[i + 1 :]
        if a[-1] != b[-1]
    )
    return BarrettMJCF(defaults, body, tendons, equalities, actuators, sensors, contacts)
