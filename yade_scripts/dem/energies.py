"""Energies of a run and its balance: external work = kinetic + elastic (bonds, contacts, walls) + dissipated + released.

YADE tracks the kinetic energy, local damping (nonviscDamp) and frictional sliding (shearDissip);
the work of moving walls, the elastic energy of wall contacts and the energy released by broken
bonds are computed here (WallWork, wall_contact_energy) and in bond_book.BondBook.
"""
from yade import *  # noqa: F401,F403  (O, CohFrictPhys, engines... live in yade's namespace)
from yade.minieigenHP import Vector3

# plain Python, shared with analysis/energy_balance.py
from energy_imbalance import relative_imbalance  # noqa: E402


ENERGY_TERMS = ("Ek_linear", "Ek_rotational", "E_normal", "E_shear", "E_bending", "E_bending_unreported", "E_twisting",
                "E_contacts", "E_walls", "E_damping", "E_friction", "E_released", "E_gravity")
# E_gravity is YADE's gravWork: minus the work gravity has done (0 without gravity). E_bending_unreported: the half
# of the bending energy ESyS's e_pot_bend leaves out (engine_model esys; dem.esys_model), 0 otherwise.


def kinetic_energies():
    """Translational and rotational kinetic energy of the particles (J), from YADE's energy tracker."""
    return {"Ek_linear": O.energy["kinTrans"], "Ek_rotational": O.energy["kinRot"]}


def gravity_energy():
    """YADE's gravWork (J): minus the work of gravity so far, so that it sums with the other terms."""
    try:
        return O.energy["gravWork"]
    except Exception:
        return 0.0


class WallWork:
    """Work done on the sample by kinematic walls: W -= f_wall . dx_wall, trapezoidal between calls.

    `O.forces.f(wall)` is the force of the particles on the wall, so the wall's work on them is
    -f . dx. Call `update()` often (every record; the watchdog's quick checks call it too): the
    trapezoid's error falls with the interval.
    """

    def __init__(self, walls):
        self.walls = list(walls)
        self.W = 0.0
        self.f = {w: Vector3(O.forces.f(w)) for w in self.walls}
        self.x = {w: Vector3(O.bodies[w].state.pos) for w in self.walls}
        self.step = O.iter

    def update(self):
        if O.iter != self.step:
            for w in self.walls:
                f, x = Vector3(O.forces.f(w)), Vector3(O.bodies[w].state.pos)
                self.W -= 0.5 * (f + self.f[w]).dot(x - self.x[w])
                self.f[w], self.x[w] = f, x
            self.step = O.iter
        return self.W


def wall_contact_energy(walls):
    """Elastic energy (J) of the particle-wall contacts (FrictPhys): 0.5 (Fn^2/kn + Fs^2/ks)."""
    energy = 0.0
    for w in walls:
        for i in O.interactions.withBody(w):
            if i.isReal:
                p = i.phys
                energy += 0.5 * p.normalForce.squaredNorm() / p.kn
                if p.ks > 0:
                    energy += 0.5 * p.shearForce.squaredNorm() / p.ks
    return energy


def energy_balance(record, terms=ENERGY_TERMS, work="W_external"):
    """Relative energy imbalance of a record: (W - sum of terms) / scale at each row.

    scale = the run's largest |W| or sum of terms. Returns the attributes stored with the record:
    the imbalance at the last row, the largest |imbalance| over the run and the scale (J).
    analysis/energy_balance.py computes the same from a record file.
    """
    if not record.rows:
        return relative_imbalance([], [])[0]
    return relative_imbalance(record.column(work), sum(record.column(t) for t in terms))[0]
