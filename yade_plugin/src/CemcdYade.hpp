// cemcd in YADE: the cemented-disk contact dynamics core (standalone/) driven
// from a YADE scene. Classes (registered with YADE_PLUGIN in CemcdYade.cpp):
//   CemcdMat     material of the disks (the paper's contact parameters)
//   CemcdPhys    interaction physics: the last forces of a core contact
//   Ip2_CemcdMat_CemcdMat_CemcdPhys   creates CemcdPhys
//   CemcdEngine  GlobalEngine owning a cemcd::World: one non-smooth contact
//                dynamics step per O.step, written back to the scene
// The engine does all the physics of its bodies: it replaces the collider,
// the InteractionLoop (Ig2/Ip2/Law2) and NewtonIntegrator for them. A script
// must NOT add NewtonIntegrator (nor a collider / InteractionLoop) acting on
// the engine's bodies. See yade_plugin/README.md.
#pragma once

#include <core/Dispatching.hpp>
#include <core/GlobalEngine.hpp>
#include <core/Material.hpp>
#include <core/Scene.hpp>
#include <pkg/common/NormShearPhys.hpp>

#include <limits>
#include <memory>

#include "cemcd/protocol.hpp" // the core's defaults (plain C++)
#include "cemcd/types.hpp"
#include <string>
#include <vector>

namespace yade { // YADE's convention: plugin classes live in namespace yade.

struct CemcdEngineImpl; // the cemcd::World and the protocol stage (CemcdYade.cpp)

class CemcdMat : public Material {
public:
	virtual ~CemcdMat() {};
	// clang-format off
	YADE_CLASS_BASE_DOC_ATTRS_CTOR(CemcdMat,Material,
		"Material of cemcd disks (spheres with blockedDOFs='zXY' moved by :yref:`CemcdEngine`). The contact law of "
		"the paper (Table I): a bonded contact carries f_a = h*l*sigma_a (l: mean diameter of the pair, per unit "
		"thickness); friction |f_t| <= mu_s (f_n + f_a); rolling |M| <= mu_r l (f_n + f_a). 'initial' parameters "
		"(h, sigma_a, mu_s, mu_r) go to every contact at the start of a test, 'residual_*' ones to broken bonds and "
		"new contacts; the construction law is (h, sigma_a, mu_s, construction_mu_r). Density (Material.density, "
		"kg/m^3) gives the disk masses rho*pi*r^2 per unit thickness. All disks of one engine must share one "
		"parameter set. Defaults: the core's (cemcd::ProtocolLaws, BondKinetics).",
		((Real,h,cemcd::ProtocolLaws{}.initial.h,,"bond width / l, dimensionless (initial law)"))
		((Real,sigma_a,cemcd::ProtocolLaws{}.initial.sigma_a,,"tensile strength of the cement, Pa (initial law)"))
		((Real,mu_s,cemcd::ProtocolLaws{}.initial.mu_s,,"sliding friction coefficient (initial and construction law)"))
		((Real,mu_r,cemcd::ProtocolLaws{}.initial.mu_r,,"rolling friction coefficient (initial law)"))
		((Real,delta_c,cemcd::BondKinetics{}.delta_c,,"bond creation gap / l"))
		((Real,omega,cemcd::BondKinetics{}.omega,,"radius of the bond rupture zone / l"))
		((Real,residual_h,cemcd::ProtocolLaws{}.residual.h,,"h of the residual law"))
		((Real,residual_sigma_a,cemcd::ProtocolLaws{}.residual.sigma_a,,"sigma_a of the residual law, Pa"))
		((Real,residual_mu_s,cemcd::ProtocolLaws{}.residual.mu_s,,"mu_s of the residual law"))
		((Real,residual_mu_r,cemcd::ProtocolLaws{}.residual.mu_r,,"mu_r of the residual law"))
		((Real,construction_mu_r,cemcd::ProtocolLaws{}.construction.mu_r,,"mu_r of the construction law (paper: 0)")),
		/*ctor*/ createIndex(); density = 2600;
	);
	// clang-format on
	REGISTER_CLASS_INDEX(CemcdMat, Material);
};
REGISTER_SERIALIZABLE(CemcdMat);

class CemcdPhys : public NormShearPhys {
public:
	virtual ~CemcdPhys() {};
	// clang-format off
	YADE_CLASS_BASE_DOC_ATTRS_CTOR(CemcdPhys,NormShearPhys,
		"The last forces of a cemcd contact (average over the last step), written by :yref:`CemcdEngine`. "
		"normalForce/shearForce (inherited) are the force on body 2 in global coordinates, so that "
		"utils.getStress() works (it then misses the disk-wall contacts, see the README). Per unit thickness: "
		"N/m; with the unit-thickness convention they read as N.",
		((bool,bonded,false,,"intact cemented bond"))
		((Real,fn,0.0,,"normal force, N/m, compression positive (tension down to -f_a on a bond)"))
		((Real,ft,0.0,,"tangential force on body 2 along perp(normal) = (-ny, nx), N/m"))
		((Real,torque,0.0,,"rolling couple on body 1 (and -torque on body 2), N (N m/m), counterclockwise positive"))
		((Real,gap,0.0,,"gap of the pair, m (negative: overlap)"))
		((Real,l,0.0,,"mean diameter of the pair (disk-wall: the disk's diameter), m"))
		((long,lastIter,-1,Attr::readonly,"scene iteration at which the engine last wrote this contact")),
		/*ctor*/ createIndex();
	);
	// clang-format on
	REGISTER_CLASS_INDEX(CemcdPhys, NormShearPhys);
};
REGISTER_SERIALIZABLE(CemcdPhys);

class Ip2_CemcdMat_CemcdMat_CemcdPhys : public IPhysFunctor {
public:
	void go(const shared_ptr<Material>& m1, const shared_ptr<Material>& m2, const shared_ptr<Interaction>& I) override;
	FUNCTOR2D(CemcdMat, CemcdMat);
	// clang-format off
	YADE_CLASS_BASE_DOC_ATTRS(Ip2_CemcdMat_CemcdMat_CemcdPhys,IPhysFunctor,
		"Creates a :yref:`CemcdPhys` for two :yref:`CemcdMat` bodies (l from the geometry's reference radii). "
		":yref:`CemcdEngine` uses it for the interactions it makes; it has no Law2: the forces come from the engine.",
	);
	// clang-format on
};
REGISTER_SERIALIZABLE(Ip2_CemcdMat_CemcdMat_CemcdPhys);

class CemcdEngine : public GlobalEngine {
public:
	virtual ~CemcdEngine();
	void action() override;

	// Python methods (see the docstrings in the _PY block below).
	void                    build();
	void                    pullFromScene();
	::boost::python::dict   observe();
	::boost::python::list   contactList();
	::boost::python::list   diskList();
	::boost::python::tuple  stress(Real volume);
	int                     bondClosePairs();
	void                    breakAllBonds();
	int                     attachToWalls();
	void                    detachFromWalls();
	void                    zeroVelocities();
	void                    assignInitial();
	::boost::python::dict   beginStage(const std::string& kind, Real sigmaStar, Real gammaMax, Real maxTime, Real dt, Real stepFraction,
	                                   Real keRatio, Real speedTol, Real forceTol, int windowSteps, Real rate,
	                                   Real maxHeightRatio);
	void                    endStage();
	Real                    kineticEnergy();
	Real                    topWallForce();
	::boost::python::dict   counters();
	static ::boost::python::dict generateSample(int n, unsigned long long seed, Real dMean, Real dMin, Real dMax, Real spacing, Real vMax);

	// YADE serialization hooks: the World's state travels in worldBlob.
	void preSave(CemcdEngine&);
	void postSave(CemcdEngine&);
	void postLoad(CemcdEngine&);

	// clang-format off
	YADE_CLASS_BASE_DOC_ATTRS_CTOR_PY(CemcdEngine,GlobalEngine,
		"Non-smooth contact dynamics (Moreau-Jean, NLGS) of cemented 2D disks with the cemcd core. Owns the "
		"spheres whose material is a :yref:`CemcdMat` (2D: blockedDOFs='zXY'; z is ignored) and two flat walls "
		"(Box bodies: the lowest is the bottom wall, its top face the surface; the highest is the top wall, its "
		"bottom face; or bottomWall/topWall y values), periodic in x over O.cell's x size (or periodicWidth). "
		"Each O.step does one core step with dt = O.dt and writes back positions, rotations, velocities, "
		"O.forces (contact forces and torques; the walls get the reactions) and the interactions (ScGeom + "
		":yref:`CemcdPhys`). It replaces the collider, InteractionLoop and NewtonIntegrator for its bodies: do "
		"NOT add NewtonIntegrator for them. After build() the engine's World is authoritative: changes made to "
		"the bodies from Python are ignored unless pullFromScene() is called. Survives O.save/O.load (the "
		"World's whole state, bonds and stage included, is saved in a hidden attribute).",
		((Real,sigmaWall,NaN,,"stress imposed on the top wall, Pa, compression positive (negative pulls); NaN: the top wall is held in y"))
		((Real,wallVx,0.0,,"horizontal velocity of the top wall, m/s"))
		((Real,topWallMass,NaN,,"mass of the stress-controlled top wall, kg/m; NaN: rho*width*<d> (one layer of disks)"))
		((std::string,bondCreation,"touching",,"'never', 'touching' (contacts within delta_c when the World is built, or on bondClosePairs(), are bonded) or 'always' (also every new contact within delta_c)"))
		((std::string,bondRupture,"displacement",,"what breaks a bond: 'displacement' (its point's motion out of Omega, the paper's rule; docs/model.md) or 'plastic' (only the motion in steps at a threshold: a sticking bond's NLGS creep does not count; the standalone key contact.rupture)"))
		((std::string,lawSet,"single",,"which laws of the CemcdMat apply: 'single' (the initial parameters h, sigma_a, mu_s, mu_r for bonded and unbonded contacts; f_a only on bonds), 'construction' (h, sigma_a, mu_s, construction_mu_r for all contacts), 'test' (initial law on bonds, residual law on the others)"))
		((Vector3r,gravity,Vector3r::Zero(),,"gravity, m/s^2 (x and y used)"))
		((Real,tol,cemcd::SolverSettings{}.tol,,"NLGS tolerance: quadratic mean of impulse changes / mean impulse"))
		((Real,tolMax,cemcd::SolverSettings{}.tol_max,,"NLGS tolerance: largest impulse change / mean impulse"))
		((int,maxIter,cemcd::SolverSettings{}.max_iter,,"NLGS sweeps per step at most"))
		((int,checkEvery,cemcd::SolverSettings{}.check_every,,"NLGS sweeps between two convergence checks"))
		((Real,relax,cemcd::SolverSettings{}.relax,,"NLGS over-relaxation factor in (0, 2)"))
		((Real,extrapolate,cemcd::SolverSettings{}.extrapolate,,"largest move along a steady NLGS drift, in sweeps of the drift; 0: plain NLGS (the studies use 200)"))
		((Real,warmStart,cemcd::SolverSettings{}.warm_start,,"fraction of the last step's impulses the NLGS starts from, in [0, 1] (solver.warm_start); 1: full warm start"))
		((int,threads,cemcd::SolverSettings{}.threads,,"NLGS parts (solver.threads): n >= 2 sweeps n slabs, then the contacts between them (another Gauss-Seidel order; the plugin is built without OpenMP, so the parts run one after the other, with the standalone program's bits)"))
		((Real,verletMargin,cemcd::StepSettings{}.verlet_margin,,"neighbour-list margin / smallest diameter"))
		((std::string,solverSettings,"",,"any further solver settings as 'key=value key=value', with the [solver] keys, units and bounds of the standalone case file (cemcd run --help), e.g. 'method=nlgs_proximal proximal_stiffness=1e6'; applied after the attributes above"))
		((Real,stressScale,cemcd::ProtocolLaws{}.stress_scale,,"scale of sigma*, p*, q*, Pa (the paper's h*sigma_a = 3 kPa, also for the cohesionless reference)"))
		((Real,dMean,cemcd::ProtocolLaws{}.d_mean,,"mean diameter <d>, m (time-step rule of the stages, inertia number)"))
		((Real,bottomWall,NaN,,"y of the bottom wall surface, m; NaN: from the bottom Box body"))
		((Real,topWall,NaN,,"y of the top wall surface, m; NaN: from the top Box body"))
		((Real,periodicWidth,NaN,,"periodic width in x, m; NaN: O.cell's x size if O.periodic, else not periodic"))
		((int,bottomWallId,-1,,"id of the bottom wall body (receives the reaction forces); -1: auto (the lowest Box)"))
		((int,topWallId,-1,,"id of the top wall body (moved by the engine); -1: auto (the highest Box)"))
		((int,mask,0,,"if not 0, only spheres with (groupMask & mask) != 0 are disks of this engine"))
		((int,interactionsEvery,1,,"update O.interactions every this many steps (0: never; O.forces is always updated)"))
		((bool,wallInteractions,false,,"also make interactions for disk-wall contacts (utils.getStress() is then wrong: it takes the branch to the wall body's centre)"))
		((bool,resetForces,true,,"reset O.forces before writing the contact forces (as ForceResetter would); False: add to them"))
		((std::vector<int>,diskBodies,,Attr::readonly,"body id of each cemcd disk (index = the core's disk id)"))
		((Real,topWallX0,0.0,Attr::readonly,"x of the top wall body when the World was built, m"))
		((std::string,stage,"",Attr::readonly,"kind of the protocol stage begun by beginStage(), '' if none"))
		((bool,stageDone,false,Attr::readonly,"the stage's criterion was met (or its max_time reached)"))
		((bool,stageTimedOut,false,Attr::readonly,"the stage stopped at its max_time"))
		((bool,stageTorn,false,Attr::readonly,"the stage stopped at its height bound (maxHeightRatio; by default 1.5 for confine and shear under tension): the sample tore"))
		((long,stageSteps,0,Attr::readonly,"steps done in the present stage"))
		((Real,stageGamma,0.0,Attr::readonly,"shear strain of the present stage so far: (x shift of the top wall since the stage start) / wall height"))
		((int,iterations,0,Attr::readonly,"NLGS sweeps of the last step"))
		((bool,converged,true,Attr::readonly,"the last step's NLGS converged"))
		((std::string,loadWarning,"",Attr::readonly,"always '': a save whose cemcd state does not decode is refused by O.load (RuntimeError naming why); kept so that saves holding it still load"))
		((std::string,worldBlob,"",Attr::hidden,"the World's state while saving (empty otherwise)")),
		/*ctor*/,
		/*py*/
		.def("build",&CemcdEngine::build,"(Re)build the World from the scene now (the first step does it if needed): positions, radii, velocities, fixed bodies (not dynamic, or x y and Z blocked), permanent forces (O.forces.setPermF/T: constant external loads). Bonds form per bondCreation. Sets each disk's state.mass = rho*pi*r^2 and inertia = m r^2/2 (unit thickness).")
		.def("pullFromScene",&CemcdEngine::pullFromScene,"Copy positions, rotations, velocities and permanent forces of the disks from the YADE bodies into the World, keeping its contacts and bonds (use after changing bodies from Python).")
		.def("observe",&CemcdEngine::observe,"One row of the standalone series.csv as a dict: step, time, stage, gamma, p_star, q_star, sxx, syy, sxy, eps_p, eps_q, void_ratio, y_wall, x_wall, n_contacts, n_bonded, kappa, iterations, and syx, coordination, kinetic_energy, sigma_star, v_wall, wall_force_y, inertia_number (NaN where undefined). Stress from the contact forces (Eqs. 12-13), compression positive; strains from the stage start (or the build).")
		.def("contactList",&CemcdEngine::contactList,"Contacts as World::contacts(): list of (idBody1, idBody2 or -1 bottom / -2 top wall, nx, ny, fn, ft, m, bonded, gap, l); ordered by the core's disk ids.")
		.def("diskList",&CemcdEngine::diskList,"Disks by core id: list of (bodyId, x wrapped into [0,width), y, theta, vx, vy, w, r).")
		.def("stress",&CemcdEngine::stress,(::boost::python::arg("volume")=0.0),"Stress tensor from the contact forces (sxx, sxy, syx, syy), Pa, compression positive; volume 0: the sample between the walls.")
		.def("bondClosePairs",&CemcdEngine::bondClosePairs,"Bond every pair with gap < delta_c l now (re-anchor the bonded ones). Returns the number of new bonds.")
		.def("breakAllBonds",&CemcdEngine::breakAllBonds,"Break every bond (they take the unbonded law).")
		.def("attachToWalls",&CemcdEngine::attachToWalls,"Disks touching a wall now move rigidly with it from now on. Returns how many.")
		.def("detachFromWalls",&CemcdEngine::detachFromWalls,"Undo attachToWalls().")
		.def("zeroVelocities",&CemcdEngine::zeroVelocities,"Set the velocities of all free disks to zero.")
		.def("assignInitial",&CemcdEngine::assignInitial,"Start of a test (paper Table I): every contact within delta_c gets an intact bond with the initial law, the others the residual law (lawSet='test'), and no bond forms afterwards (bondCreation='never').")
		.def("beginStage",&CemcdEngine::beginStage,(::boost::python::arg("kind"),::boost::python::arg("sigmaStar")=0.0,::boost::python::arg("gammaMax")=2.5,::boost::python::arg("maxTime")=std::numeric_limits<double>::infinity(),::boost::python::arg("dt")=0.0,::boost::python::arg("stepFraction")=0.0,::boost::python::arg("keRatio")=1e-3,::boost::python::arg("speedTol")=1e-3,::boost::python::arg("forceTol")=1e-2,::boost::python::arg("windowSteps")=50,::boost::python::arg("rate")=0.01,::boost::python::arg("maxHeightRatio")=std::numeric_limits<double>::infinity()),
			"Begin a protocol stage of the core (cemcd::begin_stage): kind 'aggregate', 'densify', 'confine' or 'shear', with the standalone program's keys and their defaults (infinite maxTime: aggregate, densify and confine stop after 100000 steps, stageTimedOut; infinite maxHeightRatio: 1.5 for confine and shear under tension, stageTorn). Sets O.dt to the stage's step, the laws, the bond creation, the wall control (and syncs sigmaWall, wallVx, lawSet, bondCreation, gravity). Each O.step then advances the stage; stageDone tells when its criterion holds. Returns the stage's dt, v_ref, sigma_wall, v_wall, attached.")
		.def("endStage",&CemcdEngine::endStage,"Forget the present stage (the World keeps its settings; steps go on plainly).")
		.def("kineticEnergy",&CemcdEngine::kineticEnergy,"Kinetic energy of the free disks, J/m.")
		.def("topWallForce",&CemcdEngine::topWallForce,"Average force of the disks on the top wall over the last step, N/m (upward +).")
		.def("counters",&CemcdEngine::counters,"The core's counters: step, time, rebuilds, bonds_formed, bonds_broken, unconverged_steps, n_disks.")
		.def("generateSample",&CemcdEngine::generateSample,(::boost::python::arg("n"),::boost::python::arg("seed")=1,::boost::python::arg("dMean")=0.01,::boost::python::arg("dMin")=0.4,::boost::python::arg("dMax")=1.6,::boost::python::arg("spacing")=1.6,::boost::python::arg("vMax")=0.01),
			"The standalone program's sample (cemcd::generate_sample, same seed same disks): dict with width, bottom, top (m) and disks = list of (x, y, r, vx, vy).")
		.staticmethod("generateSample")
	);
	// clang-format on

private:
	std::shared_ptr<CemcdEngineImpl> impl_;
	void ensureScene();
	void ensureWorld();
	void applyControls();
	void writeBack();
	void syncFromStage();
	void mirrorReport();
};
REGISTER_SERIALIZABLE(CemcdEngine);

// Not contact dynamics: a boundary controller for YADE's own soft-DEM runs
// that mirror the paper's protocol (scripts/yade/soft_dem_shear.py): the top
// wall (a non-dynamic body) moves vertically under a constant stress with its
// own mass, and horizontally at an imposed velocity; attached disks (those
// touching it when the shear starts) move rigidly with it. Place it after the
// InteractionLoop and before NewtonIntegrator (which then moves the
// non-dynamic wall and disks with the velocities set here).
class CemcdStressWall : public GlobalEngine {
public:
	virtual ~CemcdStressWall() {};
	void action() override;
	// clang-format off
	YADE_CLASS_BASE_DOC_ATTRS(CemcdStressWall,GlobalEngine,
		"Stress-controlled top wall for soft-DEM comparisons with :yref:`CemcdEngine` (semi-implicit Euler on the wall's vertical motion: vy += dt (F_y - sigma*width)/mass, F_y the force of the contacts on the wall and on the attached bodies). Attached bodies and the wall move at (vx, vy); attached bodies do not rotate.",
		((int,wallId,-1,,"id of the wall body (made non-dynamic by the script)"))
		((Real,sigma,NaN,,"imposed stress, Pa, compression positive; NaN: the wall is held (vy = 0)"))
		((Real,width,0.0,,"length of the wall that carries the stress (the periodic width), m"))
		((Real,mass,1.0,,"mass of the wall, kg (per unit thickness)"))
		((Real,vx,0.0,,"imposed horizontal velocity, m/s"))
		((std::vector<int>,attached,,,"bodies moving rigidly with the wall"))
		((Real,vy,0.0,,"present vertical velocity of the wall, m/s"))
		((Real,xShift,0.0,,"accumulated horizontal displacement, m"))
		((Real,forceY,0.0,Attr::readonly,"F_y of the last step (contacts on the wall and the attached bodies), N"))
	);
	// clang-format on
};
REGISTER_SERIALIZABLE(CemcdStressWall);

} // namespace yade
