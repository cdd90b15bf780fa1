"""The obstacle field the tests fly the swarm through (docs/model.md#model-obstacle-fields): a
power-law field of particles across the path of the default 20-craft swarm,
as a scenario file's text and as a Scenario."""

import swarmc

FIELD = """
[simulation]
t_final = 20.0
outputs = {outputs}
[[obstacle_fields]]
count = {count}
box_min = {box_min}
box_max = {box_max}
radius_min = 0.05
radius_max = 1.0
q = 3.0
C = 2.0
L = 1.0
velocity = {velocity}
velocity_sigma = {sigma}
seed = 2
"""


def field_toml(count=400, velocity="[0.0, 0.0, 0.0]", sigma=0.0, outputs=5, box_min="[4.0, -12.0, -12.0]",
               box_max="[24.0, 12.0, 12.0]") -> str:
    return FIELD.format(count=count, velocity=velocity, sigma=sigma, outputs=outputs, box_min=box_min, box_max=box_max)


def field(count=400, velocity="[0.0, 0.0, 0.0]", sigma=0.0, outputs=5, **box) -> swarmc.Scenario:
    return swarmc.Scenario.from_toml(field_toml(count, velocity, sigma, outputs, **box))


def obstacle_case(**constraints) -> swarmc.Scenario:
    """Three craft on the paper's field, weak obstacles on the paths of craft 0 and 1 (two losses)."""
    return swarmc.Scenario(
        swarm={"positions": [[0.0, 4.0, 0.0], [0.0, -2.0, 3.5], [0.0, -2.0, -3.5]], "radius": 0.5},
        obstacles=[{"position": [8.0, 8.5, 0.0], "C": 0.2, "L": 1.0, "radius": 1.0},
                   {"position": [12.0, -5.0, 8.66], "C": 0.2, "L": 1.0, "radius": 1.0}],
        simulation={"t_final": 20.0, "outputs": 41},
        collisions={"model": "lose"},
        constraints=constraints,
    )
