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
#include "cemcd/observe.hpp"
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
	cemcd::ObserveRef ref; // the standalone program's row (cemcd/observe.hpp), empty as NaN
	if (h0 > 0.0) ref.y_wall0_m = h0;
	ref.x_shift0_m      = x0;
	ref.stress_scale_pa = stressScale;
	ref.d_mean_m        = dMean;
	const cemcd::Observation r = cemcd::observe(*m.world, ref, cemcd::last_step_of(*m.world));
	const auto  v = [](const std::optional<double>& x) { return x.value_or(nan()); };
	py::dict    o;
	o["step"]           = r.step;
	o["time"]           = r.time_s;
	o["stage"]          = staged ? std::string(cemcd::stage_kind_name(m.spec.kind)) : std::string("steps");
	o["gamma"]          = v(r.gamma);
	o["p_star"]         = v(r.p_star);
	o["q_star"]         = v(r.q_star);
	o["sxx"]            = v(r.sxx_pa);
	o["syy"]            = v(r.syy_pa);
	o["sxy"]            = v(r.sxy_pa);
	o["eps_p"]          = v(r.eps_p);
	o["eps_q"]          = v(r.eps_q);
	o["void_ratio"]     = v(r.void_ratio);
	o["y_wall"]         = v(r.y_wall_m);
	o["x_wall"]         = v(r.x_wall_m);
	o["n_contacts"]     = r.n_contacts;
	o["n_bonded"]       = r.n_bonded;
	o["kappa"]          = v(r.kappa);
	o["iterations"]     = r.iterations;
	o["syx"]            = v(r.syx_pa);
	o["coordination"]   = r.coordination;
	o["kinetic_energy"] = r.kinetic_energy_j_per_m;
	o["sigma_star"]     = v(r.sigma_star);
	o["v_wall"]         = v(r.v_wall_m_s);
	o["wall_force_y"]   = v(r.wall_force_y);
	o["inertia_number"] = v(r.inertia_number);
	o["converged"]      = r.converged;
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
