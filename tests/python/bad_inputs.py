"""Invalid scenario texts with the fragment their error must contain (key and value).
Shared by the Python and CLI tests so that both front ends reject the same list."""

BAD_INPUTS = [
    ("[swarm]\nmass = -1.0\n", "swarm.mass = -1.0"),
    ("[potential]\nL_e = 0.0\n", "potential.L_e = 0.0"),
    ("[potential]\nL_r = -2.0\n", "potential.L_r = -2.0"),
    ("[[obstacles]]\nposition = [1.0, 2.0, 3.0]\nL = 0.0\n", "obstacles[0].L = 0.0"),
    ("[simulation]\nt_final = 0.0\n", "simulation.t_final = 0.0"),
    ("[simulation]\nrtol = -1e-6\n", "simulation.rtol = -1e-06"),
    ("[simulation]\natol = 0.0\n", "simulation.atol = 0.0"),
    ("[potential]\nC_h = nan\n", "potential.C_h = nan"),
    ("[potential]\nC_e = inf\n", "potential.C_e = inf"),
    ("[potential]\nfoo = 1.0\n", "potential.foo = 1.0: unknown key"),
    ("[potential]\nC_h = \"big\"\n", "potential.C_h = \"big\": expected a number"),
    ("[swarm]\ncount = 2.5\n", "swarm.count = 2.5: expected an integer"),
    ("[swarm]\npositions = [[0.0, 0.0, 0.0], [0.0, 0.0, 0.0]]\n", "swarm.positions[1] = [0.0, 0.0, 0.0]"),
    ("[swarm]\npositions = [[1.0, 2.0, 3.0]]\n[[obstacles]]\nposition = [1.0, 2.0, 3.0]\n",
     "obstacles[0].position = [1.0, 2.0, 3.0]"),
    ("[optimizer.bounds]\nr = [5.0, 1.0]\n", "optimizer.bounds.r = [5.0, 1.0]: empty"),
    ("[swarm]\npositions = [[1.0, 2.0]]\n", "swarm.positions[0] = [1.0, 2.0]"),
    ("[simulation]\noutputs = [0.0, 2.0, 1.0]\n", "simulation.outputs[2] = 1.0"),
    ("[simulation]\noutputs = [0.0, 61.0]\n", "simulation.outputs[1] = 61.0"),
    ("[simulation]\nfuel_metric = \"joules\"\n", "simulation.fuel_metric = \"joules\""),
    ("[optimizer]\nmethod = \"annealing\"\n", "optimizer.method = \"annealing\""),
    ("[swarm]\nmass = 1.0\nmass = 2.0\n", ":3:"),
    ("[swarm\n", ":1:"),
]
