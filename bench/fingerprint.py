"""The bits that a refactor must leave alone: the paper scenario's fuel and steps
under each integrator, a 200-craft scaled run, and ga seed 1's best after 200
simulations, printed as exact hex floats.

    python3 bench/fingerprint.py > before.txt   # on one install
    python3 bench/fingerprint.py | diff before.txt -   # on the other: no output
"""
import swarmc


def main() -> None:
    paper = swarmc.Scenario.paper()
    for integrator in ("adams", "bdf"):
        r = swarmc.simulate(paper, integrator=integrator)
        print(f"{integrator} {r.total_fuel.hex()} {r.stats['steps']} steps "
              f"sep {r.min_separation.hex()} clear {r.min_clearance.hex()} form {r.formation_error.hex()}")
    scaled = swarmc.Scenario(swarm={"count": 200})
    r = swarmc.simulate(scaled)
    print(f"scaled200 {r.total_fuel.hex()} {r.stats['steps']} steps")
    o = swarmc.optimize(paper, "ga", seed=1, max_evaluations=200, progress=False)
    print(f"ga seed 1 at 200 simulations {o.fun.hex()} nfev {o.nfev}")


if __name__ == "__main__":
    main()
