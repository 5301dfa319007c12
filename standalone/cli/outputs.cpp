#include "outputs.hpp"

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <system_error>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "json_quantity.hpp"

namespace cemcd::cli {

const char* const kBodiesHeader = "id,x,y,theta,vx,vy,w,r";
const char* const kContactsHeader = "i,j,nx,ny,fn,ft,m,bonded,gap";
const char* const kSeriesHeader =
    "step,time,stage,gamma,p_star,q_star,sxx,syy,sxy,eps_p,eps_q,void_ratio,y_wall,x_wall,"
    "n_contacts,n_bonded,kappa,iterations,"
    // extra columns (after the fixed ones):
    "syx,residual_qm,residual_max,converged,kinetic_energy,coordination,bonds_formed,bonds_broken,"
    "sigma_star,v_wall,wall_force_y,inertia_number,band_thickness_d,band_void_ratio,band_kappa";

namespace {

// Shortest text that reads back to the same double ({} of fmt).
std::string num(double v) { return fmt::format("{}", v); }
std::string cell(const std::optional<double>& v) { return v ? num(*v) : std::string(); }

}  // namespace

AtomicFile::AtomicFile(std::filesystem::path final_path)
    : final_(std::move(final_path)), temp_(final_.string() + ".tmp") {
  if (!file_.open(temp_, std::ios::binary | std::ios::trunc))
    throw std::runtime_error(fmt::format("cannot write {} ({})", temp_.string(), std::strerror(errno)));
}

AtomicFile::~AtomicFile() {
  if (committed_) return;
  if (file_.buf.is_open()) file_.buf.close();
  std::error_code ec;
  std::filesystem::remove(temp_, ec);
}

void AtomicFile::finish() {
  if (finished_) return;
  file_.stream.flush();
  const bool closed = file_.buf.close() != nullptr;
  if (!file_.stream || !closed)
    throw std::runtime_error(fmt::format("cannot write {} ({})", temp_.string(), file_.reason()));
  finished_ = true;
}

void AtomicFile::commit() {
  finish();
  std::error_code ec;
  std::filesystem::rename(temp_, final_, ec);
  if (ec) throw std::runtime_error(fmt::format("cannot rename {} to {} ({})", temp_.string(), final_.string(),
                                               ec.message()));
  committed_ = true;
}

void write_bodies_csv(std::ostream& out, const World& world) {
  out << kBodiesHeader << '\n';
  for (const DiskView& d : world.disks())
    out << fmt::format("{},{},{},{},{},{},{},{}\n", d.id, num(d.x), num(d.y), num(d.theta), num(d.vx),
                       num(d.vy), num(d.w), num(d.r));
}

void write_contacts_csv(std::ostream& out, const World& world) {
  out << kContactsHeader << '\n';
  for (const ContactView& c : world.contacts())
    out << fmt::format("{},{},{},{},{},{},{},{},{}\n", c.i, c.j, num(c.n.x), num(c.n.y), num(c.fn), num(c.ft),
                       num(c.m), c.bonded ? 1 : 0, num(c.gap));
}

std::string series_row(const Observation& o, const std::string& stage_kind) {
  return fmt::format(
      "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", o.step,
      num(o.time_s), stage_kind, cell(o.gamma), cell(o.p_star), cell(o.q_star), cell(o.sxx_pa), cell(o.syy_pa),
      cell(o.sxy_pa), cell(o.eps_p), cell(o.eps_q), cell(o.void_ratio), cell(o.y_wall_m), cell(o.x_wall_m),
      o.n_contacts, o.n_bonded, cell(o.kappa), o.iterations, cell(o.syx_pa), num(o.residual_qm),
      num(o.residual_max), o.converged ? 1 : 0, num(o.kinetic_energy_j_per_m), num(o.coordination),
      o.bonds_formed, o.bonds_broken, cell(o.sigma_star), cell(o.v_wall_m_s), cell(o.wall_force_y),
      cell(o.inertia_number), cell(o.band_thickness_d), cell(o.band_void_ratio), cell(o.band_kappa));
}

using nlohmann::ordered_json;

void write_summary_json(std::ostream& out, const RunSummary& s) {
  const Observation& f = s.final_state;
  ordered_json j;
  j["cemcd_version"] = CEMCD_VERSION;
  j["steps"] = quantity(s.steps, "dimensionless");
  j["time"] = quantity(s.time_s, "s");
  j["dt"] = quantity(s.dt_s, "s");
  j["disks"] = quantity(s.disks, "dimensionless");
  j["stress_scale"] = quantity(s.stress_scale_pa, "Pa");
  j["n_contacts"] = quantity(f.n_contacts, "dimensionless");
  j["n_bonded"] = quantity(f.n_bonded, "dimensionless");
  j["kappa"] = quantity(f.kappa, "dimensionless");
  j["coordination"] = quantity(f.coordination, "dimensionless");
  j["bonds_at_start"] = quantity(s.bonds_at_start, "dimensionless");
  j["bonds_formed"] = quantity(f.bonds_formed, "dimensionless");
  j["bonds_broken"] = quantity(f.bonds_broken, "dimensionless");
  j["kinetic_energy"] = quantity(f.kinetic_energy_j_per_m, "J/m");
  j["p_star"] = quantity(f.p_star, "dimensionless");
  j["q_star"] = quantity(f.q_star, "dimensionless");
  j["void_ratio"] = quantity(f.void_ratio, "dimensionless");
  j["y_wall"] = quantity(f.y_wall_m, "m");
  j["x_wall"] = quantity(f.x_wall_m, "m");
  j["unconverged_steps"] = quantity(s.unconverged_steps, "dimensionless");
  j["max_iterations"] = quantity(s.max_iterations, "dimensionless");
  j["mean_iterations"] = quantity(s.mean_iterations, "dimensionless");
  j["series_rows"] = quantity(s.series_rows, "dimensionless");
  j["profiles"] = quantity(s.profiles, "dimensionless");
  ordered_json stages = ordered_json::array();
  for (const std::string& record : s.stage_records) stages.push_back(ordered_json::parse(record));
  j["stages"] = std::move(stages);
  out << j.dump(2) << '\n';
}

}  // namespace cemcd::cli
