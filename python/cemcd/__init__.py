"""cemcd from Python: build, run and read cemented 2D granular simulations.

    import cemcd
    case = cemcd.Case()                       # or cemcd.Case.from_file("case.toml")
    case["sample.n"] = 400                    # the case file's keys and units (cemcd.keys())
    case.add_stage("aggregate", max_time=2.0)
    sim = cemcd.Simulation(case)
    sim.run(callback=lambda s: print(s.time), every=100)
    x = sim.disks()["x"]                      # numpy, m

- Case: a case file's content, checked key by key against the one registry
  of the case file (cemcd.keys(), cemcd.help_text()); errors raise
  InputError with the message `cemcd run` prints.
- Simulation: the world run stage by stage or step by step, with a callback
  every N steps; bodies, contacts, impulses, bonds and stress as numpy arrays
  (SI units: m, s, rad, Pa; forces per unit thickness, N/m).
- run_case: the whole `cemcd run` (the same output files, byte for byte).
- read_run: a finished run folder (series, profile, summary) as numpy arrays.

docs/python.md has a worked example.
"""
from ._core import (Case, InputError, Simulation, __version__, help_text, keys,  # noqa: F401
                    run_case)
from .run_folder import RunFolder, read_run  # noqa: F401

__all__ = ["Case", "InputError", "Simulation", "RunFolder", "help_text", "keys", "read_run", "run_case",
           "__version__"]


def bonds(self) -> dict:
    """The intact cemented bonds (a copy of those contacts of state()): id_i, id_j (case ids; -1 bottom,
    -2 top wall), anchor (0: the zone is fixed to i, 1: to j), point_b, ref_a (k x 2, m: the bond's material
    point of the other body in its frame, and where it was in the anchor's frame: the bond breaks once it is
    more than Omega from there), gap0 (m), creep_t (m), creep_r (rad), impulse (k x 3: N s/m, N s/m, N s)."""
    c = self.state()["contacts"]
    keep = c["bonded"] == 1
    return {k: c[k][keep] for k in ("id_i", "id_j", "anchor", "point_b", "ref_a", "gap0", "creep_t", "creep_r",
                                    "impulse")}


Simulation.bonds = bonds
del bonds
