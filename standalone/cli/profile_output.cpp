#include "profile_output.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

namespace cemcd::cli {

const char* const kProfileHeader =
    "stage,gamma,layer,y_lo,y_hi,y_over_ywall,x_over_xwall,void_ratio,kappa,n_disks,n_contacts,n_bonded,"
    "broken_tension,broken_sliding,broken_rolling,broken_mixed,broken_stuck";

std::vector<BreakTally> breaks_by_layer(const std::vector<ShearBreak>& breaks, std::size_t n_layers) {
  std::vector<BreakTally> per(n_layers);
  if (n_layers == 0) return per;
  const double n = static_cast<double>(n_layers);
  for (const ShearBreak& b : breaks) {
    const double k = std::floor(static_cast<double>(b.height) * n);
    const std::size_t layer = static_cast<std::size_t>(std::clamp(k, 0.0, n - 1.0));
    ++per[layer].by_cause[b.cause];
  }
  return per;
}

void write_profile_rows(std::ostream& out, std::size_t stage_index, double gamma, const std::vector<Layer>& layers,
                        double y_bottom, double y_wall, double x_wall, const std::vector<ShearBreak>& breaks) {
  const std::vector<BreakTally> per = breaks_by_layer(breaks, layers.size());
  for (std::size_t k = 0; k < layers.size(); ++k) {
    const Layer& l = layers[k];
    const double centre = 0.5 * (l.y_lo + l.y_hi) - y_bottom;
    const std::string x_rel = x_wall != 0.0 ? fmt::format("{}", l.mean_dx / x_wall) : std::string();
    const std::string e = l.solid_area > 0.0 ? fmt::format("{}", l.volume / l.solid_area - 1.0) : std::string();
    const std::string kappa =
        l.n_contacts > 0 ? fmt::format("{}", static_cast<double>(l.n_bonded) / l.n_contacts) : std::string();
    const std::int64_t* b = per[k].by_cause;
    out << fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", stage_index, gamma, k, l.y_lo, l.y_hi,
                       centre / y_wall, x_rel, e, kappa, l.n_disks, l.n_contacts, l.n_bonded, b[0], b[1], b[2], b[3],
                       b[4]);
  }
}

}  // namespace cemcd::cli
