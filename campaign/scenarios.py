"""Seeded fault scenarios in the soak run's distributions (root README, "Soak run").

A scenario is one fault set held over the whole run (the faults are present from t = 0; the
observer starts from zero estimates, so it still has to find the offsets), a start (x0, y0, z0,
psi0, at rest), a target (x_c, y_c, z_c, psi_c) and a steady wind. Scenario `k` of a campaign
with seed `S` is drawn from its own seed, the first 8 bytes (big-endian) of
sha256("aerostat-campaign:S:k"), with Python's `random.Random` (Mersenne Twister, whose
`random()` sequence for a given integer seed Python keeps stable across versions and
platforms), so a scenario can be redrawn on its own from the seed recorded in its rows:
`draw(seed)`.

Draws, in this order (uniform unless said):

- for each propeller i = 1..4: `fault.df[i]` in [-5, 5] N, `fault.dmu[i]` in [-0.3, 0.3] rad;
  stuck with probability 0.1, at `fault.mu_stuck[i]` in [-pi, pi]; an efficiency loss with
  probability 0.1, `fault.e[i]` in [0, 0.5] (the angle and the loss are drawn whether or not
  they are used, so every scenario consumes the same count of numbers);
- start: `x0`, `y0` in [-30, 30] m, `z0` in [0, 40] m (z down), `psi0` in [-pi, pi];
- target: `x_c`, `y_c` in [-30, 30] m, `z_c` in [0, 40] m, `psi_c` in [-pi, pi];
- wind: horizontal speed in [0, 3] m/s from a direction in [-pi, pi], `wind_z` in
  [-0.3, 0.3] m/s (the soak's amplitudes, held steady).
"""

import hashlib
import math
import random

N_PROPELLERS = 4
IDX = range(1, N_PROPELLERS + 1)

# The soak run's distributions (root README, "Soak run").
DF_MAX = 5.0  # N
DMU_MAX = 0.3  # rad
P_STUCK = 0.1
P_LOSS = 0.1
E_MAX = 0.5
XY_BOX = (-30.0, 30.0)  # m
Z_BOX = (0.0, 40.0)  # m, down
WIND_MAX = 3.0  # m/s horizontally
WIND_Z_MAX = 0.3  # m/s

# The variables a scenario sets; a configuration may not set them (campaign.configurations).
SCENARIO_VARIABLES = frozenset(
    [f"fault.{k}[{i}]" for k in ("df", "dmu", "e", "stuck", "mu_stuck") for i in IDX]
    + ["x0", "y0", "z0", "psi0", "u0", "v0", "w0", "r0"]
    + ["x_c", "y_c", "z_c", "psi_c", "wind_x", "wind_y", "wind_z"]
)


def scenario_seed(campaign_seed, index):
    """The seed of scenario `index` of the campaign `campaign_seed` (a 64-bit integer)."""
    digest = hashlib.sha256(f"aerostat-campaign:{campaign_seed}:{index}".encode()).digest()
    return int.from_bytes(digest[:8], "big")


def draw(seed):
    """The scenario of `seed`: {'start_values': {FMU variable: value}, 'target': (x, y, z, psi),
    'wind_speed': m/s}, every value a plain float or bool."""
    rng = random.Random(seed)

    def uniform(lo, hi):
        return lo + (hi - lo) * rng.random()

    values = {}
    for i in IDX:
        values[f"fault.df[{i}]"] = uniform(-DF_MAX, DF_MAX)
        values[f"fault.dmu[{i}]"] = uniform(-DMU_MAX, DMU_MAX)
        stuck = rng.random() < P_STUCK
        mu_stuck = uniform(-math.pi, math.pi)
        values[f"fault.stuck[{i}]"] = stuck
        values[f"fault.mu_stuck[{i}]"] = mu_stuck if stuck else 0.0
        lossy = rng.random() < P_LOSS
        e = uniform(0.0, E_MAX)
        values[f"fault.e[{i}]"] = e if lossy else 0.0
    values.update(
        x0=uniform(*XY_BOX),
        y0=uniform(*XY_BOX),
        z0=uniform(*Z_BOX),
        psi0=uniform(-math.pi, math.pi),
        u0=0.0,
        v0=0.0,
        w0=0.0,
        r0=0.0,
    )
    target = (uniform(*XY_BOX), uniform(*XY_BOX), uniform(*Z_BOX), uniform(-math.pi, math.pi))
    values.update(x_c=target[0], y_c=target[1], z_c=target[2], psi_c=target[3])
    speed = uniform(0.0, WIND_MAX)
    direction = uniform(-math.pi, math.pi)
    values.update(
        wind_x=speed * math.cos(direction),
        wind_y=speed * math.sin(direction),
        wind_z=uniform(-WIND_Z_MAX, WIND_Z_MAX),
    )
    return dict(start_values=values, target=target, wind_speed=speed)


def describe(scenario, plant):
    """Columns that characterise a scenario in its rows and in the summary.

    `plant` holds the FMU's start values of `rho`, `cd_h`, `area_h` and `f_max`. The severity
    is a ranking, in propellers' worth of lost authority, not a prediction: each stuck
    propeller counts 1 (its force is confined to one line), an efficiency loss e counts e (the
    fraction of its thrust lost), a thrust offset |df| / f_max, an angle offset |dmu| / pi, and
    the wind its steady drag 0.5 rho cd_h area_h v^2 over f_max (the force the loop must hold
    against; 1.2 at 3 m/s with the FMU's defaults).
    """
    v = scenario["start_values"]
    stuck = sum(bool(v[f"fault.stuck[{i}]"]) for i in IDX)
    loss = sum(v[f"fault.e[{i}]"] > 0.0 for i in IDX)
    drag = 0.5 * plant["rho"] * plant["cd_h"] * plant["area_h"] * scenario["wind_speed"] ** 2
    severity = (
        stuck
        + sum(v[f"fault.e[{i}]"] for i in IDX)
        + sum(abs(v[f"fault.df[{i}]"]) for i in IDX) / plant["f_max"]
        + sum(abs(v[f"fault.dmu[{i}]"]) for i in IDX) / math.pi
        + drag / plant["f_max"]
    )
    start = (v["x0"], v["y0"], v["z0"])
    distance = math.dist(start, scenario["target"][:3])
    return dict(
        n_stuck=stuck,
        n_loss=int(loss),
        wind_speed_m_s=scenario["wind_speed"],
        distance_m=distance,
        severity=severity,
    )
