// The files a run writes into its output folder (README, "What a run writes"): bodies.csv,
// contacts.csv, series.csv, summary.json (and case_resolved.toml, the case as
// run; profile.csv, checkpoint.bin and vtk/ are written by profile_output,
// checkpoint and vtk_output). Numbers are printed in the shortest form that
// reads back to the same double; nothing depends on the wall clock, so the
// same case gives the same bytes. Each file is written under a temporary name
// and renamed into place once complete: a reader never sees a half-written
// final file.
#pragma once

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include "cemcd/world.hpp"
#include "checked_stream.hpp"
#include "cemcd/observe.hpp"

namespace cemcd::cli {

// A file written to "NAME.tmp" next to its final path; commit() renames it
// into place. Destroyed without commit(), the temporary is removed.
class AtomicFile {
 public:
  explicit AtomicFile(std::filesystem::path final_path);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  std::ostream& stream() { return file_.stream; }
  // Writes the data out and renames; throws std::runtime_error on failure.
  void finish();   // flush and close (the data is complete), no rename yet
  void commit();   // finish() if needed, then rename into place
  const std::filesystem::path& final_path() const { return final_; }

 private:
  std::filesystem::path final_, temp_;
  CheckedFile file_;
  bool finished_ = false, committed_ = false;
};

// The header lines (series.csv adds its extra columns after the fixed ones:
// syx, residual_qm, residual_max, converged, kinetic_energy (J/m),
// coordination, bonds_formed, bonds_broken, sigma_star (imposed wall stress /
// scale, while stress-controlled), v_wall (m/s), wall_force_y (N/m, force of
// the disks on the top wall, upward +), inertia_number, band_thickness_d
// (H/<d>), band_void_ratio, band_kappa (shear rows)). In protocol stages
// gamma, eps_p, eps_q and x_wall are measured from the stage start (height
// and x shift of the top wall then); in "steps" stages from the case start.
extern const char* const kBodiesHeader;
extern const char* const kContactsHeader;
extern const char* const kSeriesHeader;

void write_bodies_csv(std::ostream& out, const World& world);
void write_contacts_csv(std::ostream& out, const World& world);

// One series.csv row (with its newline); empty cells for undefined values.
std::string series_row(const Observation& o, const std::string& stage_kind);

// What summary.json records (every value with its unit, or "dimensionless").
struct RunSummary {
  std::int64_t steps = 0;
  double time_s = 0.0;
  double dt_s = 0.0;                       // time step of the last stage
  std::size_t disks = 0;
  double stress_scale_pa = 0.0;
  Observation final_state;                 // the state at the end
  std::int64_t bonds_at_start = 0;         // bonded contacts when the world was built
  std::int64_t unconverged_steps = 0;      // steps that reached max_iter
  int max_iterations = 0;                  // largest NLGS sweeps of one step
  double mean_iterations = 0.0;
  std::int64_t series_rows = 0;
  std::int64_t profiles = 0;               // profiles written to profile.csv
  std::vector<std::string> stage_records;  // one JSON object per stage (stage_summary.hpp)
};

void write_summary_json(std::ostream& out, const RunSummary& summary);

}  // namespace cemcd::cli
