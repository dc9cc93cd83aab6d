"""conisim from Python: scenarios, trials stepped or run over the same C++ loop as `conisim run`,
campaigns, a planner written in Python, and a Gymnasium-shaped environment (docs/python.md).

    import conisim
    sc = conisim.load_scenario("scenarios/default.yaml", overrides={"sim.seed": 3})
    sim = conisim.Simulation(sc)
    sim.run()
    print(sim.outcome, sim.metrics["min_clearance_m"])
"""
from ._conisim import (ConfigError, InputError, Scenario, Simulation, load_scenario,  # noqa: F401
                       run_campaign)
from .records import read_campaign  # noqa: F401

__all__ = ["ConfigError", "InputError", "Scenario", "Simulation", "load_scenario", "run_campaign", "read_campaign"]
