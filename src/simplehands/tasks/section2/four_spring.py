"""Fig. 8: the medium sphere in the four-spring hand (Sec. 2.2).

The "medium sphere" is the crossover size of Fig. 5, where the three-spring grasp with
large offsets is marginal (zero stiffness). Fig. 8 gives it radius one, so the palm
radius is R = 1 / crossover_ratio(); the finger springs are ten times the motor spring.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from simplehands.stability.four_spring import FourSpringHand

#: Grid points per side of the Fig. 8 surface.
GRID = 121
#: Half-width of the plotted square of sphere positions, in sphere radii.
EXTENT = 0.9


def reproduce(
    out_dir: Path,
    *,
    finger_stiffness: float = 10.0,
    motor_stiffness: float = 1.0,
    motor_offset: float = 0.5 * math.pi,
    fmt: str = "png",
) -> dict[str, Any]:
    """Write ``fig8.png`` into ``out_dir`` and return the numbers behind it.

    Returns
    -------
    dict
        ``palm_radius``, the four-spring centred grasp (``potential_center``,
        ``eigenvalues``, ``stable``, ``contact_subset``, ``phi``), the escape barrier
        along the ray between two fingers, and the three-spring large-offset
        eigenvalues of the same sphere (marginal: ~0).
    """
    import numpy as np

    from simplehands.stability.four_spring import FourSpringHand, center_stability, potential
    from simplehands.stability.sphere import SphereGrasp, center_eigenvalues, crossover_ratio

    out = Path(out_dir)
    ratio = crossover_ratio()
    assert ratio is not None  # three equally spaced fingers always cross over (Fig. 5)
    palm_radius = 1.0 / ratio
    hand = FourSpringHand.equally_spaced(
        1.0,
        palm_radius,
        3,
        finger_stiffness=finger_stiffness,
        motor_stiffness=motor_stiffness,
        motor_offset=motor_offset,
    )
    centre = center_stability(hand)
    # The escape route by mirror symmetry: the ray midway between fingers 0 and 1.
    mid = math.pi / hand.layout.n_fingers
    rho = np.linspace(0.0, palm_radius - hand.radius, 2001)
    ray = potential(hand, rho[:, None] * np.array([math.cos(mid), math.sin(mid)]))
    i_top = int(np.argmax(ray))
    three = SphereGrasp.large_offsets(1.0, hand.layout, stiffness=finger_stiffness)
    lam3 = center_eigenvalues(three)

    top = float(ray[i_top])
    _write_fig8(
        hand, out / f"fig8.{fmt}", centre.potential_center, top, finger_stiffness, motor_stiffness
    )
    return {
        "radius": 1.0,
        "palm_radius": palm_radius,
        "crossover_ratio": ratio,
        "finger_stiffness": finger_stiffness,
        "motor_stiffness": motor_stiffness,
        "motor_offset": motor_offset,
        **centre.to_dict(),
        "escape_barrier": top - centre.potential_center,
        "escape_saddle_distance": float(rho[i_top]),
        "three_spring_large_offset_eigenvalues": lam3.tolist(),
        "three_spring_marginal": bool(np.max(np.abs(lam3)) < 1e-9 * finger_stiffness),
        "figure": str(out / f"fig8.{fmt}"),
    }


def _write_fig8(
    hand: FourSpringHand,
    path: Path,
    u_centre: float,
    top: float,
    finger_stiffness: float,
    motor_stiffness: float,
) -> None:
    """Draw Fig. 8 of ``hand`` into ``path``: contours from the centre's potential
    ``u_centre`` up to the escape saddle's ``top``, then on to the plot's maximum."""
    import matplotlib.pyplot as plt
    import numpy as np

    from simplehands._atomic import save_figure_atomic
    from simplehands.plots.four_spring import plot_fig8
    from simplehands.stability.four_spring import potential

    palm_radius = hand.layout.palm_radius
    t = np.linspace(-EXTENT, EXTENT, GRID)
    x, y = np.meshgrid(t, t)
    v = potential(hand, np.stack([x, y], axis=-1))
    levels = np.unique(
        np.concatenate(
            [
                np.linspace(u_centre, top, 6)[1:],
                np.linspace(top, float(np.max(v)), 6)[1:],
            ]
        )
    )
    fig = plot_fig8(
        x,
        y,
        v,
        levels=levels.tolist(),
        pivots=hand.layout.pivots,
        title=(
            f"Fig. 8: sphere r = 1 on palm R = {palm_radius:.4g}, "
            f"k_f = {finger_stiffness:g}, k_m = {motor_stiffness:g}"
        ),
    )
    save_figure_atomic(fig, path)
    plt.close(fig)
