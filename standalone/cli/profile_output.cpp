#include "profile_output.hpp"

#include <fmt/format.h>

namespace cemcd::cli {

const char* const kProfileHeader =
    "stage,gamma,layer,y_lo,y_hi,y_over_ywall,x_over_xwall,void_ratio,kappa,n_disks,n_contacts,n_bonded";

void write_profile_rows(std::ostream& out, std::size_t stage_index, double gamma, const std::vector<Layer>& layers,
                        double y_bottom, double y_wall, double x_wall) {
  for (std::size_t k = 0; k < layers.size(); ++k) {
    const Layer& l = layers[k];
    const double centre = 0.5 * (l.y_lo + l.y_hi) - y_bottom;
    const std::string x_rel = x_wall != 0.0 ? fmt::format("{}", l.mean_dx / x_wall) : std::string();
    const std::string e = l.solid_area > 0.0 ? fmt::format("{}", l.volume / l.solid_area - 1.0) : std::string();
    const std::string kappa =
        l.n_contacts > 0 ? fmt::format("{}", static_cast<double>(l.n_bonded) / l.n_contacts) : std::string();
    out << fmt::format("{},{},{},{},{},{},{},{},{},{},{},{}\n", stage_index, gamma, k, l.y_lo, l.y_hi,
                       centre / y_wall, x_rel, e, kappa, l.n_disks, l.n_contacts, l.n_bonded);
  }
}

}  // namespace cemcd::cli
