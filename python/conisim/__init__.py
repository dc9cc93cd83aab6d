"""conisim from Python: scenarios, trials stepped or run over the same C++ loop as `conisim run`,
campaigns, a planner written in Python, and a Gymnasium-shaped environment (docs/python.md).

    import conisim
    sc = conisim.load_scenario("scenarios/default.yaml", overrides={"sim.seed": 3})
    sim = conisim.Simulation(sc)
    sim.run()
    print(sim.outcome, sim.metrics["min_clearance_m"])
"""
import os as _os
import sys as _sys


def _nothing_preloaded():
    """True when no library is preloaded (LD_PRELOAD, /etc/ld.so.preload): allocators come that way."""
    if _os.environ.get("LD_PRELOAD", "").strip():
        return False
    try:
        with open("/etc/ld.so.preload") as f:
            return not f.read().strip()
    except OSError:
        return True


# The native module defines `getrusage` for Ipopt 3.11, which times every step with that system
# call (docs/mpc.md, "Process-wide tunings": fast_ipopt_clock). In the executable its definition
# wins by symbol order; a Python extension is loaded with RTLD_LOCAL behind libc, so libipopt would
# bind to libc's (about 15 % of a trial's wall time in system calls). RTLD_DEEPBIND makes the
# module's own group (itself, then libipopt and the rest it needs) resolve its symbols first: the
# same clock as `conisim run`. Not when another allocator is preloaded: the group would then free
# with glibc what the process allocated with it; the trials are the same, only slower.
FAST_IPOPT_CLOCK = _nothing_preloaded()
_flags = _sys.getdlopenflags()
if FAST_IPOPT_CLOCK:
    _sys.setdlopenflags(_os.RTLD_NOW | _os.RTLD_DEEPBIND)
try:
    from ._conisim import (ConfigError, InputError, Scenario, Simulation, load_scenario,  # noqa: F401
                           run_campaign)
finally:
    _sys.setdlopenflags(_flags)
from .records import read_campaign  # noqa: F401

__all__ = ["ConfigError", "InputError", "Scenario", "Simulation", "load_scenario", "run_campaign", "read_campaign"]
