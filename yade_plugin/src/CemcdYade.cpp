// CemcdEngine and friends: YADE scene <-> cemcd::World (build, controls, step,
// write-back, serialization; the Python methods are in CemcdPython.cpp). No
// solver code here: every step, bond rule, stage criterion and measurement is
// the core's.
#include "CemcdYade.hpp"

#include "cemcd/solver_settings.hpp"

#include <core/Body.hpp>
#include <core/BodyContainer.hpp>
#include <core/Interaction.hpp>
#include <core/InteractionContainer.hpp>
#include <core/Omega.hpp>
#include <core/State.hpp>
#include <pkg/common/Box.hpp>
#include <pkg/common/Sphere.hpp>
#include <pkg/dem/ScGeom.hpp>

#include <cmath>
#include <cstdlib>
#include <iostream>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "bridge.hpp"
#include "cemcd/measure.hpp"
#include "cemcd/protocol.hpp"
#include "cemcd/world.hpp"
#include "engine_impl.hpp"

namespace yade {

YADE_PLUGIN((CemcdMat)(CemcdPhys)(Ip2_CemcdMat_CemcdMat_CemcdPhys)(CemcdEngine)(CemcdStressWall));

using cemcd::yade_bridge::EngineSnapshot;

namespace {

	cemcd::BondCreation creation_from(const std::string& s)
	{
		if (s == "never") return cemcd::BondCreation::Never;
		if (s == "touching") return cemcd::BondCreation::Touching;
		if (s == "always") return cemcd::BondCreation::Always;
		fail("bondCreation must be 'never', 'touching' or 'always' (got '" + s + "')");
	}
	const char* creation_name(cemcd::BondCreation c)
	{
		switch (c) {
			case cemcd::BondCreation::Never: return "never";
			case cemcd::BondCreation::Touching: return "touching";
			case cemcd::BondCreation::Always: return "always";
		}
		return "touching";
	}

	cemcd::BondRupture rupture_from(const std::string& s)
	{
		if (s == "displacement") return cemcd::BondRupture::Displacement;
		if (s == "plastic") return cemcd::BondRupture::Plastic;
		fail("bondRupture must be 'displacement' or 'plastic' (got '" + s + "')");
	}

	// The engine's solver attributes and O.dt into the core's settings (build and applyControls).
	void copy_solver_attributes(const CemcdEngine& e, Real dt, cemcd::Settings& st)
	{
		st.step.dt            = dt;
		st.step.verlet_margin = e.verletMargin;
		st.solver.tol         = e.tol;
		st.solver.tol_max     = e.tolMax;
		st.solver.max_iter    = e.maxIter;
		st.solver.check_every = e.checkEvery;
		st.solver.relax       = e.relax;
		st.solver.extrapolate = e.extrapolate;
		st.solver.warm_start  = e.warmStart;
		st.solver.threads     = e.threads;
	}

	// The protocol's three laws from the material (paper Table I).
	cemcd::ProtocolLaws laws_of(const CemcdMat& m, Real stressScale, Real dMean)
	{
		cemcd::ProtocolLaws L;
		L.construction = cemcd::ContactLaw { m.h, m.sigma_a, m.mu_s, m.construction_mu_r };
		L.initial      = cemcd::ContactLaw { m.h, m.sigma_a, m.mu_s, m.mu_r };
		L.residual     = cemcd::ContactLaw { m.residual_h, m.residual_sigma_a, m.residual_mu_s, m.residual_mu_r };
		L.stress_scale = stressScale;
		L.d_mean       = dMean;
		return L;
	}

	void laws_for_set(const std::string& set, const cemcd::ProtocolLaws& L, cemcd::ContactLaw& bonded, cemcd::ContactLaw& unbonded)
	{
		if (set == "single") {
			bonded = unbonded = L.initial;
		} else if (set == "construction") {
			bonded = unbonded = L.construction;
		} else if (set == "test") {
			bonded   = L.initial;
			unbonded = L.residual;
		} else
			fail("lawSet must be 'single', 'construction' or 'test' (got '" + set + "')");
	}

	bool same_law(const cemcd::ContactLaw& a, const cemcd::ContactLaw& b)
	{
		return a.h == b.h && a.sigma_a == b.sigma_a && a.mu_s == b.mu_s && a.mu_r == b.mu_r;
	}


	// Rotation angle about z of an orientation (2D bodies rotate about z only).
	double angle_z(const Quaternionr& q) { return 2.0 * std::atan2(q.z(), q.w()); }

	bool is_box(const shared_ptr<Body>& b) { return b && b->shape && dynamic_cast<Box*>(b->shape.get()); }

	Real box_half_y(const Body& b) { return static_cast<Box*>(b.shape.get())->extents[1]; }

} // namespace

void Ip2_CemcdMat_CemcdMat_CemcdPhys::go(const shared_ptr<Material>&, const shared_ptr<Material>&, const shared_ptr<Interaction>& I)
{
	if (I->phys) return;
	auto p = shared_ptr<CemcdPhys>(new CemcdPhys());
	if (auto* g = dynamic_cast<GenericSpheresContact*>(I->geom.get())) {
		const Real r1 = g->refR1 > 0 ? g->refR1 : g->refR2;
		const Real r2 = g->refR2 > 0 ? g->refR2 : g->refR1;
		p->l          = r1 + r2; // mean diameter; a wall (refR <= 0): the disk's diameter
	}
	I->phys = p;
}

CemcdEngine::~CemcdEngine() = default;

void CemcdEngine::ensureScene()
{
	// Always the present scene: an engine made by O.load / O.loadTmp got the
	// scene of its construction, destroyed once the load completes, and YADE
	// sets `scene` only when it steps; a method called from Python before the
	// first step (beginStage right after O.load) would read a dangling pointer.
	scene = Omega::instance().getScene().get();
	if (!impl_) impl_ = std::make_shared<CemcdEngineImpl>();
}

// The World exists (built now if needed) and its material is known (after
// O.load the material object comes back with the bodies).
void CemcdEngine::ensureWorld()
{
	ensureScene();
	if (!impl_->world) {
		build();
		return;
	}
	if (!impl_->mat) {
		if (diskBodies.empty() || !Body::byId(diskBodies[0], scene)) fail("the disks' bodies are gone");
		impl_->mat = YADE_PTR_DYN_CAST<CemcdMat>(Body::byId(diskBodies[0], scene)->material);
		if (!impl_->mat) fail("disk body " + std::to_string(diskBodies[0]) + " has no CemcdMat");
	}
}

// ---------------------------------------------------------------- build ----
void CemcdEngine::build()
{
	ensureScene();
	CemcdEngineImpl& m = *impl_;
	cemcd::WorldDef  def;
	std::vector<int> ids;
	shared_ptr<CemcdMat> mat;
	scene->forces.sync(); // updates the container's sizes: permanent forces set from Python read 0 before
	const bool           perm = scene->forces.getPermForceUsed();
	for (const auto& b : *scene->bodies) {
		if (!b || !b->shape || !b->material) continue;
		auto* sph = dynamic_cast<Sphere*>(b->shape.get());
		if (!sph) continue;
		auto bm = YADE_PTR_DYN_CAST<CemcdMat>(b->material);
		if (!bm) continue;
		if (mask != 0 && (b->groupMask & mask) == 0) continue;
		if (!mat) mat = bm;
		else if (bm != mat) {
			const CemcdMat& a = *mat;
			const CemcdMat& c = *bm;
			if (a.h != c.h || a.sigma_a != c.sigma_a || a.mu_s != c.mu_s || a.mu_r != c.mu_r || a.delta_c != c.delta_c || a.omega != c.omega
			    || a.residual_h != c.residual_h || a.residual_sigma_a != c.residual_sigma_a || a.residual_mu_s != c.residual_mu_s
			    || a.residual_mu_r != c.residual_mu_r || a.construction_mu_r != c.construction_mu_r || a.density != c.density)
				fail("all disks must share one CemcdMat parameter set (body " + std::to_string(b->id) + " differs)");
		}
		const State&   st = *b->state;
		cemcd::DiskDef d;
		d.x       = st.pos[0];
		d.y       = st.pos[1];
		d.r       = sph->radius;
		d.theta   = angle_z(st.ori);
		d.vx      = st.vel[0];
		d.vy      = st.vel[1];
		d.w       = st.angVel[2];
		const unsigned planar = State::DOF_X | State::DOF_Y | State::DOF_RZ;
		d.fixed   = !b->isDynamic() || (st.blockedDOFs & planar) == planar;
		if (perm) {
			const Vector3r f = scene->forces.getPermForce(b->id);
			const Vector3r t = scene->forces.getPermTorque(b->id);
			d.fx             = f[0];
			d.fy             = f[1];
			d.torque         = t[2];
		}
		def.disks.push_back(d);
		ids.push_back(b->id);
	}
	if (!mat) fail("no disks: no Sphere body has a CemcdMat material" + std::string(mask ? " (within mask)" : ""));
	m.mat = mat;

	// Walls: explicit y, explicit body ids, or the lowest / highest Box.
	int bottomId = bottomWallId, topId = topWallId;
	if (bottomId < 0 && topId < 0 && std::isnan(bottomWall) && std::isnan(topWall)) {
		for (const auto& b : *scene->bodies) {
			if (!is_box(b)) continue;
			if (bottomId < 0 || b->state->pos[1] < Body::byId(bottomId, scene)->state->pos[1]) bottomId = b->id;
			if (topId < 0 || b->state->pos[1] > Body::byId(topId, scene)->state->pos[1]) topId = b->id;
		}
		if (bottomId == topId && bottomId >= 0) {
			// One box: a bottom wall if it lies below the disks, else a top wall.
			if (Body::byId(bottomId, scene)->state->pos[1] < def.disks.front().y) topId = -1;
			else
				bottomId = -1;
		}
	}
	auto wall_body = [&](int id, const char* what) -> const Body& {
		if (id < 0 || id >= (int)scene->bodies->size() || !Body::byId(id, scene))
			fail(std::string(what) + ": no body with id " + std::to_string(id));
		const Body& b = *Body::byId(id, scene);
		if (!dynamic_cast<Box*>(b.shape.get())) fail(std::string(what) + ": body " + std::to_string(id) + " is not a Box");
		return b;
	};
	if (!std::isnan(bottomWall)) def.bottom_wall = bottomWall;
	else if (bottomId >= 0) {
		const Body& b   = wall_body(bottomId, "bottomWallId");
		def.bottom_wall = b.state->pos[1] + box_half_y(b);
	}
	if (!std::isnan(topWall)) def.top_wall = topWall;
	else if (topId >= 0) {
		const Body& b = wall_body(topId, "topWallId");
		def.top_wall  = b.state->pos[1] - box_half_y(b);
	}
	bottomWallId = bottomId;
	topWallId    = topId;
	topWallX0    = topId >= 0 ? Body::byId(topId, scene)->state->pos[0] : 0.0;

	if (periodicWidth > 0) def.periodic_width = periodicWidth;
	else if (scene->isPeriodic)
		def.periodic_width = scene->cell->getSize()[0];
	if (!std::isnan(topWallMass)) def.top_wall_mass = topWallMass;

	def.density = mat->density;
	def.gravity = cemcd::Vec2 { gravity[0], gravity[1] };
	m.laws      = laws_of(*mat, stressScale, dMean);
	laws_for_set(lawSet, m.laws, def.bonded_law, def.unbonded_law);
	def.kinetics.delta_c      = mat->delta_c;
	def.kinetics.omega        = mat->omega;
	def.kinetics.creation     = creation_from(bondCreation);
	def.kinetics.rupture      = rupture_from(bondRupture);

	try {
		cemcd::Settings settings = cemcd::settings_of(def);
		copy_solver_attributes(*this, scene->dt, settings);
		cemcd::set_solver_settings(settings, solverSettings);
		cemcd::set_settings(def, settings);
		m.world = std::make_unique<cemcd::World>(def);
	} catch (const cemcd::InputError& e) {
		// The core names disks by their index k among the engine's spheres.
		std::string msg = e.what();
		if (e.key().rfind("disk[", 0) == 0) {
			const std::size_t k = std::strtoul(e.key().c_str() + 5, nullptr, 10);
			if (k < ids.size()) msg += " (disk " + std::to_string(k) + " is body " + std::to_string(ids[k]) + ")";
		}
		fail(msg);
	}
	diskBodies              = ids;
	m.stage_active          = false;
	m.progress              = cemcd::StageProgress {};
	m.protocol              = cemcd::ProtocolState {};
	m.stress_mode_applied   = false;
	const cemcd::WorldState& s = m.world->state();
	m.ref_height            = cemcd::sample_height(*m.world).value_or(0.0);  // 0: no strain reference
	m.ref_x_shift           = s.top.x_shift;
	stage                   = "";
	stageDone = stageTimedOut = stageTorn = false;
	stageSteps                = 0;

	// 2D masses per unit thickness, as the core uses them.
	for (std::size_t k = 0; k < ids.size(); ++k) {
		State&     st = *Body::byId(ids[k], scene)->state;
		const Real r  = def.disks[k].r;
		st.mass       = def.density * M_PI * r * r;
		st.inertia    = Vector3r::Constant(0.5 * st.mass * r * r);
	}
	applyControls();
	writeBack();
}

void CemcdEngine::pullFromScene()
{
	ensureScene();
	if (!impl_->world) {
		build();
		return;
	}
	ensureWorld();
	cemcd::WorldState s    = impl_->world->state();
	cemcd::Disks&     d    = s.disks;
	const std::size_t n    = d.size();
	scene->forces.sync();
	const bool        perm = scene->forces.getPermForceUsed();
	d.loads.clear();
	for (std::size_t k = 0; k < n; ++k) {
		const Body&  b  = *Body::byId(diskBodies[d.id[k]], scene);
		const State& st = *b.state;
		d.x[k]          = st.pos[0];
		d.y[k]          = st.pos[1];
		d.theta[k]      = angle_z(st.ori);
		if (!(d.flags[k] & (cemcd::kFixed | cemcd::kOnBottomWall | cemcd::kOnTopWall))) {
			d.solver[k].vx = st.vel[0];
			d.solver[k].vy = st.vel[1];
			d.solver[k].w  = st.angVel[2];
		}
		if (perm) {
			const Vector3r f = scene->forces.getPermForce(b.id);
			const Vector3r t = scene->forces.getPermTorque(b.id);
			if (f[0] != 0 || f[1] != 0 || t[2] != 0) d.loads.push_back(cemcd::ExternalLoad { static_cast<std::int32_t>(k), f[0], f[1], t[2] });
		}
	}
	// Force a neighbour-list rebuild at the next step (bodies may have moved).
	s.counters.drift = std::numeric_limits<double>::infinity();
	impl_->world     = std::make_unique<cemcd::World>(std::move(s));
}

// ------------------------------------------------------------- controls ----
void CemcdEngine::applyControls()
{
	CemcdEngineImpl&         m = *impl_;
	cemcd::World&            w = *m.world;
	const cemcd::WorldState& s = w.state();
	if (!m.mat) fail("the disks' material is unknown (rebuild the engine)");
	m.laws.stress_scale = stressScale;
	m.laws.d_mean       = dMean;
	const cemcd::ProtocolLaws L = laws_of(*m.mat, stressScale, dMean);
	m.laws.construction         = L.construction;
	m.laws.initial              = L.initial;
	m.laws.residual             = L.residual;

	const cemcd::Settings now = cemcd::settings_of(s);
	cemcd::Settings       st  = now;
	copy_solver_attributes(*this, scene->dt, st);
	if (!(st.step.dt > 0)) fail("O.dt must be > 0");
	try {
		cemcd::set_solver_settings(st, solverSettings);
	} catch (const cemcd::InputError& e) {
		fail(e.what());
	}
	// Compared setting by setting through the registry (exact: the shortest text of a double is unique).
	bool changed = false;
	for (const cemcd::SolverSettingSpec& spec : cemcd::solver_setting_specs())
		changed = changed || cemcd::solver_setting_text(st, spec) != cemcd::solver_setting_text(now, spec);
	if (changed) {
		try {
			w.set_settings(st); // checks the settings (the core's solver.* names: warmStart is solver.warm_start)
		} catch (const cemcd::InputError& e) {
			fail(e.what());
		}
	}

	cemcd::BondKinetics k = s.kinetics;
	k.delta_c             = m.mat->delta_c;
	k.omega               = m.mat->omega;
	k.creation            = creation_from(bondCreation);
	k.rupture             = rupture_from(bondRupture);
	if (k.delta_c != s.kinetics.delta_c || k.omega != s.kinetics.omega || k.creation != s.kinetics.creation
	    || k.rupture != s.kinetics.rupture)
		w.set_kinetics(k);

	if (gravity[0] != s.gravity.x || gravity[1] != s.gravity.y) w.set_gravity(cemcd::Vec2 { gravity[0], gravity[1] });

	cemcd::ContactLaw bonded, unbonded;
	laws_for_set(lawSet, m.laws, bonded, unbonded);
	if (!same_law(bonded, s.bonded_law) || !same_law(unbonded, s.unbonded_law)) w.set_laws(bonded, unbonded);

	if (s.top.present) {
		if (!std::isnan(topWallMass) && topWallMass != s.top.mass) w.set_top_wall_mass(topWallMass);
		if (std::isnan(sigmaWall)) {
			if (s.top.mode == cemcd::WallMode::Stress) w.hold_top_wall();
		} else if (s.top.mode != cemcd::WallMode::Stress || s.top.sigma != sigmaWall)
			w.set_top_wall_stress(sigmaWall);
		if (s.disks.solver[s.disks.size() + 1].vx != wallVx) w.set_top_wall_velocity_x(wallVx);
	} else if (!std::isnan(sigmaWall) || wallVx != 0)
		fail("sigmaWall / wallVx need a top wall");
}

// The stage's settings back into the attributes (so applyControls keeps them).
void CemcdEngine::syncFromStage()
{
	const cemcd::WorldState& s = impl_->world->state();
	sigmaWall    = (s.top.present && s.top.mode == cemcd::WallMode::Stress) ? s.top.sigma : nan();
	wallVx       = s.top.present ? s.disks.solver[s.disks.size() + 1].vx : 0.0;
	bondCreation = creation_name(s.kinetics.creation);
	gravity      = Vector3r(s.gravity.x, s.gravity.y, 0.0);
	const cemcd::ProtocolLaws& L = impl_->laws;
	if (same_law(s.bonded_law, L.construction) && same_law(s.unbonded_law, L.construction)) lawSet = "construction";
	else if (same_law(s.bonded_law, L.initial) && same_law(s.unbonded_law, L.residual))
		lawSet = "test";
	else if (same_law(s.bonded_law, L.initial) && same_law(s.unbonded_law, L.initial))
		lawSet = "single";
	scene->dt = s.step.dt;
}

// ----------------------------------------------------------------- step ----
void CemcdEngine::action()
{
	ensureWorld();
	CemcdEngineImpl& m = *impl_;
	applyControls();
	if (m.stage_active && !m.progress.done) {
		cemcd::advance_stage(*m.world, m.spec, m.laws, m.progress);
		stageSteps    = m.progress.steps;
		stageDone     = m.progress.done;
		stageTimedOut = m.progress.timed_out;
		stageTorn     = m.progress.done && cemcd::stage_torn(*m.world, m.spec, m.progress);
		stageGamma    = cemcd::stage_gamma(*m.world, m.progress);
	} else
		m.world->step();
	mirrorReport();
	writeBack();
}

void CemcdEngine::mirrorReport()
{
	const cemcd::StepReport& r = impl_->world->last_report();
	iterations                 = r.iterations;
	converged                  = r.converged;
}

// Positions, rotations and velocities to the bodies; forces to O.forces;
// contacts to O.interactions.
void CemcdEngine::writeBack()
{
	const cemcd::World&      w = *impl_->world;
	const cemcd::WorldState& s = w.state();
	const cemcd::Disks&      d = s.disks;
	const std::size_t        n = d.size();
	if (diskBodies.size() != n) fail("diskBodies does not match the World (bodies changed?)");
	std::vector<double> radius(n), vx(n), vy(n); // by core id: radius, velocity used by the last step
	for (std::size_t k = 0; k < n; ++k) {
		const shared_ptr<Body>& b = Body::byId(diskBodies[d.id[k]], scene);
		if (!b) fail("disk body " + std::to_string(diskBodies[d.id[k]]) + " was erased");
		State&                   st = *b->state;
		const std::uint8_t       f  = d.flags[k];
		const cemcd::SolverBody& sb = (f & cemcd::kOnBottomWall) ? d.solver[n] : (f & cemcd::kOnTopWall) ? d.solver[n + 1] : d.solver[k];
		st.pos                      = Vector3r(d.x[k], d.y[k], st.pos[2]);
		st.ori                      = Quaternionr(AngleAxisr(d.theta[k], Vector3r::UnitZ()));
		st.vel                      = Vector3r(sb.vx, sb.vy, 0.0);
		st.angVel                   = Vector3r(0.0, 0.0, (f & (cemcd::kOnBottomWall | cemcd::kOnTopWall)) ? 0.0 : sb.w);
		radius[d.id[k]]             = d.r[k];
		vx[d.id[k]]                 = (f & cemcd::kFixed) ? 0.0 : sb.vx;
		vy[d.id[k]]                 = (f & cemcd::kFixed) ? 0.0 : sb.vy;
	}
	if (topWallId >= 0 && s.top.present) {
		const shared_ptr<Body>& b = Body::byId(topWallId, scene);
		if (b) {
			State& st = *b->state;
			st.pos    = Vector3r(topWallX0 + s.top.x_shift, s.top.y + box_half_y(*b), st.pos[2]);
			st.vel    = Vector3r(d.solver[n + 1].vx, d.solver[n + 1].vy, 0.0);
		}
	}

	// Forces and torques of the last step (impulse / dt).
	const std::vector<cemcd::ContactView> cs = w.contacts();
	// The parallel ForceContainer keeps additions in per-thread buffers until
	// sync(): sync first (drops stale buffers into the totals), reset, add,
	// sync again so that O.forces reads this step's values.
	scene->forces.sync();
	if (resetForces) scene->forces.reset(scene->iter);
	auto body_of = [&](std::int32_t j) -> int {
		if (j >= 0) return diskBodies[j];
		return j == cemcd::kBottomWall ? bottomWallId : topWallId;
	};
	const double dt = s.step.dt;
	for (const cemcd::ContactView& c : cs) {
		const double rj = c.j >= 0 ? radius[c.j] : 0.0;
		// The impulses acted along the normal of the step's start; contacts()
		// reports the normal of its end (as contacts.csv and the stress do).
		// Forces on the bodies use the former, so that O.forces is exactly
		// what moved them: branch at the start = branch now - dt (v_j - v_i).
		cemcd::ContactView c0 = c;
		if (c.j >= 0) {
			const double bx = c.branch.x - dt * (vx[c.j] - vx[c.i]);
			const double by = c.branch.y - dt * (vy[c.j] - vy[c.i]);
			const double len = std::hypot(bx, by);
			if (len > 0) c0.n = cemcd::Vec2 { bx / len, by / len };
		}
		const cemcd::yade_bridge::ContactForces F  = cemcd::yade_bridge::contact_forces(c0, radius[c.i], rj);
		const int                              bi = diskBodies[c.i], bj = body_of(c.j);
		scene->forces.addForce(bi, Vector3r(-F.fx, -F.fy, 0.0));
		scene->forces.addTorque(bi, Vector3r(0.0, 0.0, F.ti));
		if (bj >= 0) {
			scene->forces.addForce(bj, Vector3r(F.fx, F.fy, 0.0));
			scene->forces.addTorque(bj, Vector3r(0.0, 0.0, F.tj));
		}
	}

	scene->forces.sync();

	if (interactionsEvery <= 0 || scene->iter % interactionsEvery != 0) return;
	const long iter = scene->iter;
	for (const cemcd::ContactView& c : cs) {
		int b1 = diskBodies[c.i], b2 = body_of(c.j);
		if (b2 < 0 || (c.j < 0 && !wallInteractions)) continue;
		Vector3r n12(c.n.x, c.n.y, 0.0);
		Real     couple = c.m;
		// The contact point from disk i's (unwrapped) centre.
		const Vector3r& pi = Body::byId(b1, scene)->state->pos;
		const Vector3r  cp = pi + (radius[c.i] + 0.5 * c.gap) * n12;
		Real            r1 = radius[c.i], r2 = c.j >= 0 ? radius[c.j] : 0.0;
		if (b1 > b2) {
			std::swap(b1, b2);
			std::swap(r1, r2);
			n12    = -n12;
			couple = -couple;
		}
		shared_ptr<Interaction> I = scene->interactions->find(b1, b2);
		bool                    fresh = false;
		if (!I) {
			I        = shared_ptr<Interaction>(new Interaction(b1, b2));
			I->geom  = shared_ptr<ScGeom>(new ScGeom());
			fresh    = true;
		}
		auto* g = dynamic_cast<ScGeom*>(I->geom.get());
		if (!g) continue; // someone else's interaction between these bodies
		g->normal           = n12;
		g->contactPoint     = cp;
		g->penetrationDepth = -c.gap;
		g->radius1          = r1;
		g->radius2          = r2;
		if (!I->phys) {
			static Ip2_CemcdMat_CemcdMat_CemcdPhys ip2;
			ip2.go(Body::byId(b1, scene)->material, Body::byId(b2, scene)->material, I);
		}
		auto* p = dynamic_cast<CemcdPhys*>(I->phys.get());
		if (!p) continue;
		const Vector3r t12(-n12[1], n12[0], 0.0);
		p->normalForce = c.fn * n12;
		p->shearForce  = c.ft * t12;
		p->bonded      = c.bonded;
		p->fn          = c.fn;
		p->ft          = c.ft;
		p->torque      = couple;
		p->gap         = c.gap;
		p->l           = c.l;
		p->lastIter    = iter;
		if (s.periodic && c.j >= 0) {
			const Real x1 = Body::byId(b1, scene)->state->pos[0], x2 = Body::byId(b2, scene)->state->pos[0];
			I->cellDist   = Vector3i(static_cast<int>(std::lround((x1 - x2) / s.width)), 0, 0);
		}
		if (fresh) {
			scene->interactions->insert(I);
			I->iterMadeReal = iter;
		}
	}
	// Contacts the core no longer reports.
	std::vector<std::pair<Body::id_t, Body::id_t>> gone;
	for (const auto& I : *scene->interactions) {
		auto* p = dynamic_cast<CemcdPhys*>(I->phys.get());
		if (p && p->lastIter != iter) gone.emplace_back(I->getId1(), I->getId2());
	}
	for (const auto& pr : gone) {
		// linIx changes as others are erased: look each one up again.
		const shared_ptr<Interaction> I = scene->interactions->find(pr.first, pr.second);
		if (I) scene->interactions->erase(pr.first, pr.second, I->linIx);
	}
}

// ------------------------------------------------------ CemcdStressWall ----
void CemcdStressWall::action()
{
	if (wallId < 0) return;
	const shared_ptr<Body>& w = Body::byId(wallId, scene);
	if (!w) throw std::runtime_error("CemcdStressWall: no body " + std::to_string(wallId));
	scene->forces.sync();
	Real fy = scene->forces.getForce(wallId)[1];
	for (int id : attached) fy += scene->forces.getForce(id)[1];
	forceY = fy;
	if (std::isnan(sigma)) vy = 0.0;
	else
		vy += scene->dt * (fy - sigma * width) / mass;
	w->state->vel = Vector3r(vx, vy, 0.0);
	for (int id : attached) {
		const shared_ptr<Body>& b = Body::byId(id, scene);
		if (!b) continue;
		b->state->vel    = Vector3r(vx, vy, 0.0);
		b->state->angVel = Vector3r::Zero();
	}
	xShift += scene->dt * vx;
}

// -------------------------------------------------------- serialization ----
void CemcdEngine::preSave(CemcdEngine&)
{
	worldBlob.clear();
	if (!impl_ || !impl_->world) return;
	const CemcdEngineImpl& m = *impl_;
	EngineSnapshot         snap;
	snap.state        = m.world->state();
	snap.stage_active = m.stage_active;
	snap.spec         = m.spec;
	snap.progress     = m.progress;
	snap.protocol     = m.protocol;
	snap.laws         = m.laws;
	snap.ref_height   = m.ref_height;
	snap.ref_x_shift  = m.ref_x_shift;
	worldBlob         = cemcd::yade_bridge::encode(snap);
}

void CemcdEngine::postSave(CemcdEngine&) { worldBlob.clear(); }

// Called after loading and (by YADE) after construction from Python with
// keyword arguments: only a non-empty blob means "restore".
void CemcdEngine::postLoad(CemcdEngine&)
{
	if (worldBlob.empty()) return;
	if (!impl_) impl_ = std::make_shared<CemcdEngineImpl>();
	EngineSnapshot snap;
	try {
		snap = cemcd::yade_bridge::decode(worldBlob);
	} catch (const std::exception& e) {
		// Refused, not rebuilt: a World rebuilt from the bodies would lose the
		// bonds and the stage and go on as if nothing had happened.
		worldBlob.clear();
		throw std::runtime_error(std::string("CemcdEngine: the saved cemcd state is refused: ") + e.what()
		                         + "; the simulation was not loaded (load an undamaged save, or build the "
		                           "scene again)");
	}
	worldBlob.clear();
	loadWarning.clear();
	CemcdEngineImpl& m = *impl_;
	m.world            = std::make_unique<cemcd::World>(std::move(snap.state));
	m.stage_active     = snap.stage_active;
	m.spec             = snap.spec;
	m.progress         = snap.progress;
	m.protocol         = snap.protocol;
	m.laws             = snap.laws;
	m.ref_height       = snap.ref_height;
	m.ref_x_shift      = snap.ref_x_shift;
	m.mat.reset(); // found again from the bodies at the next step
}

} // namespace yade
