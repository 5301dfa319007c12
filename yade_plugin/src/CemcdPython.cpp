// CemcdEngine's Python methods: what a script reads (observe, the disk and
// contact lists, stress, counters) and the protocol calls (beginStage,
// endStage, assignInitial, bonds and wall attachment, generateSample), each
// a thin call into the core.
#include <limits>
#include <optional>
#include <string>

#include "CemcdYade.hpp"
#include "bridge.hpp"
#include "cemcd/measure.hpp"
#include "cemcd/protocol.hpp"
#include "cemcd/sample.hpp"
#include "cemcd/world.hpp"
#include "engine_impl.hpp"

namespace yade {

namespace py = ::boost::python;

namespace {

	cemcd::StageKind stage_from(const std::string& s)
	{
		if (s == "aggregate") return cemcd::StageKind::Aggregate;
		if (s == "densify") return cemcd::StageKind::Densify;
		if (s == "confine") return cemcd::StageKind::Confine;
		if (s == "shear") return cemcd::StageKind::Shear;
		fail("stage kind must be 'aggregate', 'densify', 'confine' or 'shear' (got '" + s + "')");
	}

} // namespace

py::dict CemcdEngine::observe()
{
	ensureWorld();
	CemcdEngineImpl& m      = *impl_;
	const bool       staged = m.stage_active;
	const double     h0     = staged ? m.progress.height0 : m.ref_height;
	const double     x0     = staged ? m.progress.x_shift0 : m.ref_x_shift;
	const cemcd::yade_bridge::Row r = cemcd::yade_bridge::observe(*m.world, h0, x0, stressScale, dMean);
	py::dict         o;
	o["step"]           = m.world->step_index();
	o["time"]           = m.world->time();
	o["stage"]          = staged ? std::string(cemcd::stage_kind_name(m.spec.kind)) : std::string("steps");
	o["gamma"]          = r.gamma;
	o["p_star"]         = r.p_star;
	o["q_star"]         = r.q_star;
	o["sxx"]            = r.sxx;
	o["syy"]            = r.syy;
	o["sxy"]            = r.sxy;
	o["eps_p"]          = r.eps_p;
	o["eps_q"]          = r.eps_q;
	o["void_ratio"]     = r.void_ratio;
	o["y_wall"]         = r.y_wall;
	o["x_wall"]         = r.x_wall;
	o["n_contacts"]     = r.n_contacts;
	o["n_bonded"]       = r.n_bonded;
	o["kappa"]          = r.kappa;
	o["iterations"]     = m.world->last_report().iterations;
	o["syx"]            = r.syx;
	o["coordination"]   = r.coordination;
	o["kinetic_energy"] = r.kinetic_energy;
	o["sigma_star"]     = r.sigma_star;
	o["v_wall"]         = r.v_wall;
	o["wall_force_y"]   = r.wall_force_y;
	o["inertia_number"] = r.inertia_number;
	o["converged"]      = m.world->last_report().converged;
	const cemcd::WorldState& st = m.world->state();
	o["bottom_wall_y"]  = st.bottom.present ? st.bottom.y : nan();
	o["top_wall_y"]     = st.top.present ? st.top.y : nan();
	o["top_wall_x_shift"] = st.top.present ? st.top.x_shift : nan();
	return o;
}

py::list CemcdEngine::contactList()
{
	ensureWorld();
	py::list out;
	for (const cemcd::ContactView& c : impl_->world->contacts())
		out.append(py::make_tuple(diskBodies[c.i], c.j >= 0 ? diskBodies[c.j] : c.j, c.n.x, c.n.y, c.fn, c.ft, c.m, c.bonded, c.gap, c.l));
	return out;
}

py::list CemcdEngine::diskList()
{
	ensureWorld();
	py::list out;
	for (const cemcd::DiskView& v : impl_->world->disks())
		out.append(py::make_tuple(diskBodies[v.id], v.x, v.y, v.theta, v.vx, v.vy, v.w, v.r));
	return out;
}

py::tuple CemcdEngine::stress(Real volume)
{
	ensureWorld();
	double V = volume;
	if (!(V > 0)) {
		const std::optional<double> sv = cemcd::sample_volume(*impl_->world);
		if (!sv) fail("stress(): no sample volume (needs two walls and a periodic width); pass volume");
		V = *sv;
	}
	const cemcd::Stress2 s = cemcd::stress_tensor(*impl_->world, V);
	return py::make_tuple(s.xx, s.xy, s.yx, s.yy);
}

int CemcdEngine::bondClosePairs()
{
	ensureWorld();
	return impl_->world->bond_close_pairs();
}
void CemcdEngine::breakAllBonds()
{
	ensureWorld();
	impl_->world->break_all_bonds();
}
int CemcdEngine::attachToWalls()
{
	ensureWorld();
	return impl_->world->attach_disks_touching_walls();
}
void CemcdEngine::detachFromWalls()
{
	ensureWorld();
	impl_->world->detach_disks_from_walls();
}
void CemcdEngine::zeroVelocities()
{
	ensureWorld();
	impl_->world->zero_velocities();
	writeBack();
}

void CemcdEngine::assignInitial()
{
	ensureWorld();
	// As cemcd::begin_stage at the first test stage.
	lawSet       = "test";
	bondCreation = "never";
	applyControls();
	impl_->world->bond_close_pairs();
	impl_->protocol.test_started = true;
}

py::dict CemcdEngine::beginStage(
        const std::string& kind, Real sigmaStar, Real gammaMax, Real maxTime, Real dt, Real stepFraction, Real keRatio, Real speedTol, Real forceTol,
        int windowSteps, Real rate, Real maxHeightRatio)
{
	ensureWorld();
	CemcdEngineImpl& m = *impl_;
	if (!(maxHeightRatio > 0.0)) fail("beginStage: maxHeightRatio must be > 0 (the height bound / the height at the stage start)");
	applyControls(); // the attributes' present values first
	cemcd::StageSpec spec;
	spec.kind             = stage_from(kind);
	spec.sigma_star       = sigmaStar;
	spec.gamma_max        = gammaMax;
	spec.max_time         = maxTime;
	spec.dt               = dt;
	spec.step_fraction    = stepFraction;
	spec.ke_ratio         = keRatio;
	spec.speed_tol        = speedTol;
	spec.force_tol        = forceTol;
	spec.window_steps     = windowSteps;
	spec.rate             = rate;
	spec.max_height_ratio = maxHeightRatio;
	m.spec                = spec;
	try {
		m.progress = cemcd::begin_stage(*m.world, spec, m.laws, m.protocol);
	} catch (const cemcd::InputError& e) {
		fail(e.what());
	}
	m.stage_active = true;
	syncFromStage();
	stage         = kind;
	stageDone     = false;
	stageTimedOut = false;
	stageTorn     = false;
	stageSteps    = 0;
	stageGamma    = 0.0;
	writeBack(); // attached disks now move with their wall
	py::dict o;
	o["dt"]         = m.progress.dt;
	o["v_ref"]      = m.progress.v_ref;
	o["sigma_wall"] = m.progress.sigma_wall;
	o["v_wall"]     = m.progress.v_wall;
	o["attached"]   = m.progress.attached;
	o["height0"]    = m.progress.height0;
	return o;
}

void CemcdEngine::endStage()
{
	ensureScene();
	if (!impl_->world) return;
	CemcdEngineImpl& m = *impl_;
	if (m.stage_active) {
		m.ref_height  = m.progress.height0;
		m.ref_x_shift = m.progress.x_shift0;
	}
	m.stage_active = false;
	stage          = "";
	stageDone = stageTimedOut = stageTorn = false;
	stageSteps                = 0;
}

Real CemcdEngine::kineticEnergy()
{
	ensureWorld();
	return impl_->world->kinetic_energy();
}
Real CemcdEngine::topWallForce()
{
	ensureWorld();
	return impl_->world->top_wall_force_y();
}

py::dict CemcdEngine::counters()
{
	ensureWorld();
	const cemcd::Counters& c = impl_->world->state().counters;
	py::dict               o;
	o["step"]              = c.step;
	o["time"]              = c.time;
	o["rebuilds"]          = c.rebuilds;
	o["bonds_formed"]      = c.bonds_formed;
	o["bonds_broken"]      = c.bonds_broken;
	o["unconverged_steps"] = c.unconverged_steps;
	o["n_disks"]           = impl_->world->n_disks();
	return o;
}

py::dict CemcdEngine::generateSample(int n, unsigned long long seed, Real dMean, Real dMin, Real dMax, Real spacing, Real vMax)
{
	cemcd::SampleDef sd;
	sd.n       = n;
	sd.seed    = seed;
	sd.d_mean  = dMean;
	sd.d_min   = dMin;
	sd.d_max   = dMax;
	sd.spacing = spacing;
	sd.v_max   = vMax;
	cemcd::WorldDef def;
	try {
		cemcd::generate_sample(sd, def);
	} catch (const cemcd::InputError& e) {
		fail(e.what());
	}
	py::list disks;
	for (const cemcd::DiskDef& d : def.disks)
		disks.append(py::make_tuple(d.x, d.y, d.r, d.vx, d.vy));
	py::dict o;
	o["width"]  = *def.periodic_width;
	o["bottom"] = *def.bottom_wall;
	o["top"]    = *def.top_wall;
	o["disks"]  = disks;
	return o;
}

} // namespace yade
