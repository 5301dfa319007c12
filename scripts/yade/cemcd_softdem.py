"""YADE's own soft-contact cohesive DEM set up as the paper's model, for the
comparisons with contact dynamics (soft_dem_shear.py, tests/yade/).

Law: CohFrictMat + Ip2_CohFrictMat_CohFrictMat_CohFrictPhys +
Law2_ScGeom6D_CohFrictPhys_CohesionMoment(useIncrementalForm=True), YADE
2025.2.0 (pkg/dem/CohesiveFrictionalContactLaw.cpp). NewtonIntegrator with
Cundall's non-viscous damping (NewtonIntegrator.damping, 0.2 by default here:
the YADE documentation's usual value for quasi-static loading; 0 for the
dynamic checks). Periodic cell in x (InsertionSortCollider with
allowBiggerThanPeriod=True and sortAxis=1: with the default sort axis x the
wall boxes, wider than the period, miss most of their contacts); flat walls
are Box bodies; the top wall's stress control is CemcdStressWall (C++, in
libcemcd_yade.so: the wall's mass, imposed stress and horizontal velocity, the
disks attached to it at the shear start). Time step 0.3 min_i sqrt(m_i/(E r_i)).

Mapping of the paper's 2D model (per unit thickness) onto YADE's 3D spheres
-----------------------------------------------------------------------------
* Unit thickness: a disk is a slice of thickness 1 m. Each sphere gets the
  disk's mass m = rho pi r^2 (kg for the 1 m slice) and inertia m r^2 / 2
  (YADE's sphere values 4/3 pi r^3 rho and 2/5 m r^2 are overwritten), so that
  a YADE force in N is the 2D force in N/m and a YADE moment in N m the 2D
  couple in N. Stresses are force / (length x 1 m) = Pa.
* Stiffness (no counterpart in the rigid model, chosen stiff): CohFrictPhys
  kn = 2 E1 r1 E2 r2 / (E1 r1 + E2 r2) (sphere-sphere: 2 E r1 r2/(r1+r2);
  Box-sphere: E r), ks = poisson * kn, kr = r1 r2 ks alphaKr. E is set from a
  target kn at <d>/2: E = kn / (<d>/2). The default kn = f_a(<d>) / (1e-3 <d>)
  = 3e6 N/m (f_a(<d>) = h sigma_a <d> = 30 N/m, also for the cohesionless
  reference) makes a bond at full tension stretch by 1e-3 <d>, and the mean
  overlap under the confining stresses of the tests far below 1e-3 <d>
  (measured, printed).
* Tensile threshold, paper f_a = h l sigma_a (l = r1 + r2, disk-wall l = 2r).
  YADE sets normalAdhesion = normalCohesion * min(r1, r2)^2 when a contact
  becomes cohesive (setCohesion(): NOT pi*Rmin^2 - in 2025.2.0 the factor is
  Rmin^2 alone). The equivalent material value, normalCohesion =
  h sigma_a (r1 + r2) / Rmin^2 (e.g. 2 h sigma_a / r for equal radii), depends
  on the pair, so the bonded interactions get normalAdhesion = f_a directly
  (bond_pairs() below); the material's normalCohesion is only a placeholder.
* Sliding threshold, paper |f_t| <= mu_s (f_n + f_a): YADE (with
  cohesionDisablesFriction=False) |F_s| <= shearAdhesion + F_n tan(phi):
  frictionAngle = atan(mu_s) and shearAdhesion = mu_s f_a (YADE's default,
  shearCohesion * Rmin^2, replaced per interaction).
* Rolling threshold, paper |M| <= mu_r l (f_n + f_a): YADE
  |M_bending| <= rollingAdhesion + maxRollPl F_n with maxRollPl =
  min(etaRoll1 r1, etaRoll2 r2) (= etaRoll Rmin): maxRollPl = mu_r l and
  rollingAdhesion = mu_r l f_a (YADE's default 0.25 rollingCohesion Rmin^3
  replaced per interaction); the equivalent etaRoll = mu_r (r1+r2)/Rmin.
  Twisting: blocked in 2D (blockedDOFs='zXY'), maxTwistPl = 0.
* Residual law (broken bonds, new contacts): mu_s only. YADE: a broken or
  never-bonded contact has no adhesion, and with always_use_moment_law=False
  no moment at all (mu_r = 0); new contacts get no cohesion
  (setCohesionOnNewContacts=False after bonding).
* Rupture. YADE's own bonds (fragile=True, Scene(bonds='fragile')) break the
  first time one of the three thresholds is exceeded (brittle). The paper's
  bond carries its thresholds plastically and breaks once the relative
  displacement of its material points exceeds Omega = 0.005 l (opening,
  sliding and rolling all count); YADE has no such rule (fragile=False is
  plastic, and its unpMax >= 0 makes the tension brittle again: see
  checkPlasticity()). Scene(bonds='omega'), the default: fragile=False with
  unpMax = -1 (plastic in tension, shear and rolling at the thresholds above),
  and the paper's rupture rule evaluated by check_bonds() on the YADE bodies
  every 100 steps (cemcd's bond_displacement(): the material point of the
  other body, fixed at bonding in its frame, seen from the anchor disk's
  frame; the displacement per 100 steps is below 2 % of Omega l in the tests);
  a broken bond gets no adhesion, maxRollPl = 0 (the residual law) and
  unp = 0, unpMax = 0 (YADE's law then drops it at the next tension).
* Bond creation at the test start: every pair with gap < delta_c l is bonded
  (as cemcd's bond_close_pairs): Ig2 interactionDetectionFactor = 1 + delta_c
  for spheres (gap < (f-1)(r1+r2)) and 1 + 2 delta_c for the walls
  (gap < (f-1) r, Ig2_Box_Sphere_ScGeom6D), for one step with dt = 0, then 1;
  a bonded pair with a gap keeps it (unp = penetrationDepth: the cement holds
  the present gap, as in the rigid model).
"""
import math

import yade
from yade import O, utils
from yade import (Bo1_Box_Aabb, Bo1_Sphere_Aabb, CohFrictMat, CohFrictPhys, ForceResetter, Ig2_Box_Sphere_ScGeom6D,
                  Ig2_Sphere_Sphere_ScGeom6D, InsertionSortCollider, InteractionLoop,
                  Ip2_CohFrictMat_CohFrictMat_CohFrictPhys, Law2_ScGeom6D_CohFrictPhys_CohesionMoment,
                  NewtonIntegrator, PyRunner)
from yade import CemcdStressWall  # libcemcd_yade.so: the top wall's stress control (C++, no Python per step)

# series.csv: the standalone columns (series_csv.SERIES_COLUMNS), then these.
EXTRA_COLUMNS = ['syx', 'coordination', 'kinetic_energy', 'sigma_star', 'v_wall', 'wall_force_y', 'mean_overlap_d',
                 'max_overlap_d']


class Law:
    """The paper's parameters (initial law; residual: mu_s only)."""

    def __init__(self, h=0.1, sigma_a=30e3, mu_s=0.3, mu_r=0.0167, delta_c=0.005):
        self.h, self.sigma_a, self.mu_s, self.mu_r, self.delta_c = h, sigma_a, mu_s, mu_r, delta_c

    def f_a(self, l):
        return self.h * l * self.sigma_a


CEMENTED = dict(h=0.1, sigma_a=30e3, mu_s=0.3, mu_r=0.0167)
COHESIONLESS = dict(h=0.0, sigma_a=0.0, mu_s=0.3, mu_r=0.0)


class Scene:
    """A soft-DEM scene of 2D disks between two walls, periodic in x."""

    def __init__(self, disks, width, bottom, top, law, density=2600.0, d_mean=0.01, kn=None, poisson=0.5,
                 alpha_kr=2.0, damping=0.2, dt_safety=0.3, wall_mass=None, periodic=True, walls='both',
                 dt=None, bonds='omega', omega=0.005, check_every=100, stress_scale=3000.0):
        # walls: 'both' (default), 'bottom' or 'none'; periodic: in x over width.
        # bonds: 'omega' (plastic at the thresholds, rupture after Omega l of
        # relative displacement, as the paper) or 'fragile' (YADE's brittle bonds).
        O.reset()
        self.law, self.density, self.d_mean = law, density, d_mean
        if bonds not in ('omega', 'fragile'):
            raise ValueError("bonds must be 'omega' or 'fragile'")
        self.bond_model, self.omega = bonds, omega
        self.bonds = {}  # (id1, id2) -> (A, B, point_b in B's frame, ref_a in A's frame, l): intact bonds
        self.width, self.periodic = width, periodic
        # Default stiffness: a force stress_scale * <d> (= f_a(<d>) of the
        # paper's bond, 30 N/m) compresses a contact by 1e-3 <d>; the same for
        # the cohesionless reference.
        self.kn = kn if kn is not None else stress_scale * d_mean / (1e-3 * d_mean)
        young = self.kn / (0.5 * d_mean)
        self.mat = O.materials.append(CohFrictMat(
            young=young, poisson=poisson, frictionAngle=math.atan(law.mu_s), density=density, isCohesive=True,
            momentRotationLaw=True, alphaKr=alpha_kr, alphaKtw=0.0, etaRoll=0.0, etaTwist=0.0,
            normalCohesion=1e30, shearCohesion=1e30, fragile=(bonds == 'fragile'), label='softMat'))
        self.disk_ids = []
        # YADE's periodic collider handles the big wall boxes only while every
        # body lies inside the (0,0,0) period: the scene is shifted up by y_off
        # (the walls' boxes then have y > 0) and lies in the middle of the
        # cell in z. Measurements use differences only.
        self.lz = 0.1
        self.y_off = 4.0 * d_mean - bottom if periodic else 0.0
        z0 = 0.5 * self.lz if periodic else 0.0
        bottom, top = bottom + self.y_off, top + self.y_off
        for d in disks:
            b = utils.sphere((d[0], d[1] + self.y_off, z0), d[2], material=self.mat)
            b.state.blockedDOFs = 'zXY'
            m = density * math.pi * d[2] ** 2
            b.state.mass = m
            b.state.inertia = (0.5 * m * d[2] ** 2,) * 3
            if len(d) >= 5:
                b.state.vel = (d[3], d[4], 0.0)
            self.disk_ids.append(O.bodies.append(b))
        self.radius = {i: O.bodies[i].shape.radius for i in self.disk_ids}
        half = 0.5 * d_mean
        self.top_half = half
        self.bottom_id = self.top_id = None
        if walls in (True, 'both', 'bottom'):
            self.bottom_id = O.bodies.append(utils.box((0.5 * width, bottom - half, z0), (1000.0 * width, half, half),
                                                       fixed=True, material=self.mat))
        if walls in (True, 'both'):
            self.top_id = O.bodies.append(utils.box((0.5 * width, top + half, z0), (1000.0 * width, half, half),
                                                    fixed=True, material=self.mat))
        if periodic:
            O.periodic = True
            O.cell.setBox((width, 3.0 * top + 1.0, self.lz))
        self.wall_mass = wall_mass if wall_mass is not None else density * width * d_mean
        self.attached_bottom = []
        self.wall = CemcdStressWall(wallId=self.top_id if self.top_id is not None else -1, width=width,
                                    mass=self.wall_mass, label='stressWall')
        self.ip2 = Ip2_CohFrictMat_CohFrictMat_CohFrictPhys(setCohesionNow=False, setCohesionOnNewContacts=False,
                                                            label='ip2')
        self.ig2s = Ig2_Sphere_Sphere_ScGeom6D(label='ig2ss')
        self.ig2b = Ig2_Box_Sphere_ScGeom6D(label='ig2bs')
        self.bo1 = Bo1_Sphere_Aabb(label='bo1s')
        self.law2 = Law2_ScGeom6D_CohFrictPhys_CohesionMoment(useIncrementalForm=True, always_use_moment_law=False,
                                                              label='law2')
        self.newton = NewtonIntegrator(damping=damping, label='newton')
        O.engines = [
            ForceResetter(),
            InsertionSortCollider([self.bo1, Bo1_Box_Aabb()], allowBiggerThanPeriod=True, sortAxis=1, label='collider'),
            InteractionLoop([self.ig2s, self.ig2b], [self.ip2], [self.law2]),
            self.wall,
            self.newton,
            PyRunner(command='_cemcd_softdem_scene.check_bonds()', iterPeriod=check_every, label='bondCheck'),
        ]
        import builtins
        builtins._cemcd_softdem_scene = self
        # Time step: a fraction of the shortest contact period, min over the
        # disks of sqrt(m_i / k_i) with k_i = E r_i (disk i on an equal disk or
        # on a wall); dt_safety = 0.3 (stable in all the checks; the period of
        # the rotational modes is sqrt(1/(2 alphaKr poisson)) of it).
        self.dt = dt if dt is not None else dt_safety * min(
            math.sqrt(O.bodies[i].state.mass / (young * self.radius[i])) for i in self.disk_ids)
        O.dt = self.dt

    # --- the top wall's control (CemcdStressWall does it every step)
    @property
    def sigma_wall(self):
        return None if math.isnan(self.wall.sigma) else self.wall.sigma

    @sigma_wall.setter
    def sigma_wall(self, v):
        self.wall.sigma = float('nan') if v is None else v

    @property
    def v_wall(self):
        return self.wall.vx

    @v_wall.setter
    def v_wall(self, v):
        self.wall.vx = v

    @property
    def x_wall(self):
        return self.wall.xShift

    @x_wall.setter
    def x_wall(self, v):
        self.wall.xShift = v

    @property
    def attached_top(self):
        return list(self.wall.attached)

    def wall_y(self):
        b = O.bodies[self.bottom_id].state.pos[1] + self.top_half
        t = O.bodies[self.top_id].state.pos[1] - self.top_half
        return b, t

    # --- the start of a test: bond every pair within delta_c (paper: all contacts bonded)
    def bond_pairs(self):
        """Bonds every pair with gap < delta_c l (walls: delta_c 2r) with the
        paper's thresholds (the start of a test); returns the number of bonds.
        The cohesionless material makes no bond (nothing to do)."""
        self.n_bonds0 = 0
        if not self.law.h * self.law.sigma_a > 0.0:
            return 0
        dc = self.law.delta_c
        self.ig2s.interactionDetectionFactor = 1.0 + dc
        self.bo1.aabbEnlargeFactor = 1.0 + 2.0 * dc
        self.ig2b.interactionDetectionFactor = 1.0 + 2.0 * dc
        self.ip2.setCohesionNow = True
        dt, O.dt = O.dt, 0.0
        O.step()  # makes the interactions within the margins, cohesive; dt = 0: nothing moves
        O.dt = dt
        self.ip2.setCohesionNow = False
        self.ip2.setCohesionOnNewContacts = False
        self.ig2s.interactionDetectionFactor = 1.0
        self.ig2b.interactionDetectionFactor = 1.0
        self.bo1.aabbEnlargeFactor = 1.0
        n = 0
        for I in O.interactions:
            if not I.isReal:
                continue
            g, p = I.geom, I.phys
            l = self.pair_l(I)
            fa = self.law.f_a(l)
            p.normalAdhesion = fa
            p.shearAdhesion = self.law.mu_s * fa
            p.rollingAdhesion = self.law.mu_r * l * fa
            p.maxRollPl = self.law.mu_r * l
            p.maxTwistPl = 0.0
            p.twistingAdhesion = 0.0
            p.unp = min(g.penetrationDepth, 0.0)  # the cement holds the present gap
            if self.bond_model == 'omega':
                # Plastic at the thresholds (fragile=False, unpMax < 0: with
                # unpMax >= 0 YADE's law breaks at the first tensile
                # exceedance); the rupture is check_bonds()'s.
                p.unpMax = -1.0
                self.bonds[(I.id1, I.id2)] = self.anchor(I, l)
            else:
                self.bonds[(I.id1, I.id2)] = None
            n += 1
        self.n_bonds0 = n
        return n

    # --- the paper's rupture rule (cemcd's bonds.cpp, re-done on YADE's bodies)
    def frame(self, i, shift=0.0):
        b = O.bodies[i]
        if i in self.radius:
            axis, ang = b.state.ori.toAxisAngle()
            th = ang if axis[2] >= 0 else -ang
            return (b.state.pos[0] + shift, b.state.pos[1], math.cos(th), math.sin(th))
        return (b.state.pos[0] + shift, b.state.pos[1], 1.0, 0.0)  # a wall: translates only

    @staticmethod
    def to_body(f, x, y):
        dx, dy = x - f[0], y - f[1]
        return (f[2] * dx + f[3] * dy, -f[3] * dx + f[2] * dy)

    @staticmethod
    def to_world(f, p):
        return (f[0] + f[2] * p[0] - f[3] * p[1], f[1] + f[3] * p[0] + f[2] * p[1])

    def frames(self, I):
        # A = the disk id1 (or the disk of a disk-wall pair), B = the other,
        # at its periodic image for this interaction (pos2 + cellDist * width).
        shift2 = I.cellDist[0] * self.width if self.periodic else 0.0
        a, b = I.id1, I.id2
        fa, fb = self.frame(a), self.frame(b, shift2)
        if a not in self.radius:  # id1 is the wall: swap (the wall's x image does not matter)
            a, b, fa, fb = b, a, self.frame(b, shift2), self.frame(a)
        return a, b, fa, fb

    def anchor(self, I, l):
        a, b, fa, fb = self.frames(I)
        n = I.geom.normal if a == I.id1 else -I.geom.normal  # from A to B
        if b in self.radius:
            pb = (fb[0] - self.radius[b] * n[0], fb[1] - self.radius[b] * n[1])   # B's surface point facing A
        else:
            pb = (fa[0], fa[1] + (self.radius[a] - I.geom.penetrationDepth) * n[1])  # foot of A on the wall
        return (a, b, self.to_body(fb, *pb), self.to_body(fa, *pb), l)

    def check_bonds(self):
        if self.bond_model != 'omega' or not self.bonds:
            return
        gone = []
        for key, (a, b, pb, ref, l) in self.bonds.items():
            I = O.interactions[key[0], key[1]] if O.interactions.has(key[0], key[1]) else None
            if I is None or not I.isReal:
                gone.append(key)
                continue
            _, _, fa, fb = self.frames(I)
            now = self.to_body(fa, *self.to_world(fb, pb))
            if math.hypot(now[0] - ref[0], now[1] - ref[1]) > self.omega * l:
                # Broken for good: the residual law (mu_s only). unp = 0 (contact
                # at touching again) and unpMax = 0: the next tension makes
                # YADE's law mark it broken and drop it once apart.
                p = I.phys
                p.normalAdhesion = p.shearAdhesion = p.rollingAdhesion = 0.0
                p.maxRollPl = 0.0
                p.unp = 0.0
                p.unpMax = 0.0
                gone.append(key)
        for key in gone:
            del self.bonds[key]

    def pair_l(self, I):
        r1 = self.radius.get(I.id1)
        r2 = self.radius.get(I.id2)
        if r1 is None:
            return 2.0 * r2
        if r2 is None:
            return 2.0 * r1
        return r1 + r2

    def is_bonded(self, I):
        if (I.id1, I.id2) not in self.bonds:
            return False
        return self.bond_model == 'omega' or ((not I.phys.cohesionBroken) and I.phys.normalAdhesion > 0.0)

    # --- measurements, with the definitions of the standalone program
    def observe(self, stage, y0, stress_scale=3000.0):
        b, t = self.wall_y()
        H = t - b
        V = self.width * H
        sxx = sxy = syx = syy = 0.0
        n_contacts = n_bonded = 0
        overl = []
        touched = set()
        n_dd = 0
        rigid_top = set(self.wall.attached) | {self.top_id}
        rigid_bot = set(self.attached_bottom) | {self.bottom_id}
        for I in O.interactions:
            if not I.isReal:
                continue
            g, p = I.geom, I.phys
            bonded = self.is_bonded(I)
            if not (bonded or g.penetrationDepth >= 0.0):
                continue
            # As the core: contacts inside one rigid body (a wall and the disks
            # attached to it) are not contacts of the solve and not counted.
            if {I.id1, I.id2} <= rigid_top or {I.id1, I.id2} <= rigid_bot:
                continue
            n_contacts += 1
            n_bonded += bonded
            F = p.normalForce + p.shearForce   # on body 2
            l = self.pair_l(I)
            if g.penetrationDepth > 0.0:
                overl.append(g.penetrationDepth / l)
            if I.id1 in self.radius and I.id2 in self.radius:
                x1 = O.bodies[I.id1].state.pos
                x2 = O.bodies[I.id2].state.pos
                bx = x2[0] - x1[0] + (I.cellDist[0] * self.width if self.periodic else 0.0)
                by = x2[1] - x1[1]
                # sigma = (1/V) F2 (x) (x2 - x1): compression positive
                sxx += F[0] * bx; sxy += F[0] * by; syx += F[1] * bx; syy += F[1] * by
                touched.update((I.id1, I.id2))
                n_dd += 1
            else:
                disk = I.id1 if I.id1 in self.radius else I.id2
                fd = -F if disk == I.id1 else F  # force on the disk
                rc = g.contactPoint - O.bodies[disk].state.pos
                sxx -= fd[0] * rc[0]; sxy -= fd[0] * rc[1]; syx -= fd[1] * rc[0]; syy -= fd[1] * rc[1]
        sxx /= V; sxy /= V; syx /= V; syy /= V
        c = 0.5 * (sxx + syy)
        rad = math.hypot(0.5 * (sxx - syy), 0.5 * (sxy + syx))
        solid = sum(math.pi * r * r for r in self.radius.values())
        eps_yy = -(H - y0) / y0
        gamma = self.x_wall / H
        cen = 0.5 * eps_yy
        rr = math.hypot(0.5 * eps_yy, 0.5 * gamma)
        ke = sum(0.5 * O.bodies[i].state.mass * O.bodies[i].state.vel.squaredNorm()
                 + 0.5 * O.bodies[i].state.inertia[2] * O.bodies[i].state.angVel[2] ** 2 for i in self.disk_ids)
        nan = float('nan')
        return dict(step=O.iter, time=O.time, stage=stage, gamma=gamma, p_star=c / stress_scale,
                    q_star=rad / stress_scale, sxx=sxx, syy=syy, sxy=sxy, syx=syx, eps_p=(cen + rr) + (cen - rr),
                    eps_q=(cen + rr) - (cen - rr), void_ratio=V / solid - 1.0, y_wall=H, x_wall=self.x_wall,
                    n_contacts=n_contacts, n_bonded=n_bonded, kappa=(n_bonded / n_contacts) if n_contacts else nan,
                    iterations=nan, coordination=(2.0 * n_dd / len(touched)) if touched else 0.0,
                    kinetic_energy=ke, sigma_star=(self.sigma_wall / stress_scale) if self.sigma_wall is not None else nan,
                    v_wall=self.v_wall, wall_force_y=self.wall.forceY,
                    mean_overlap_d=(sum(overl) / len(overl)) if overl else 0.0,
                    max_overlap_d=max(overl) if overl else 0.0)

    def rms_speed(self):
        m = sum(O.bodies[i].state.mass for i in self.disk_ids if O.bodies[i].dynamic)
        e = sum(O.bodies[i].state.mass * O.bodies[i].state.vel.squaredNorm() for i in self.disk_ids
                if O.bodies[i].dynamic)
        return math.sqrt(e / m) if m > 0 else 0.0

    def attach_touching(self):
        """Disks touching a wall now move rigidly with it (as cemcd's
        attach_disks_touching_walls: bonded to it, within delta_c 2r, or pressed)."""
        bot, top = [], []
        for I in O.interactions:
            if not I.isReal:
                continue
            ids = (I.id1, I.id2)
            if self.bottom_id in ids or self.top_id in ids:
                disk = I.id1 if I.id1 in self.radius else I.id2
                gap = -I.geom.penetrationDepth
                if self.is_bonded(I) or gap < self.law.delta_c * 2 * self.radius[disk] or I.phys.normalForce.norm() > 0:
                    (bot if self.bottom_id in ids else top).append(disk)
        self.attached_bottom = sorted(set(bot))
        for i in bot:
            O.bodies[i].dynamic = False
            O.bodies[i].state.vel = (0, 0, 0)
            O.bodies[i].state.angVel = (0, 0, 0)
        for i in top:
            O.bodies[i].dynamic = False
        self.wall.attached = sorted(set(top) - set(bot))
        return len(set(bot)) + len(self.wall.attached)

