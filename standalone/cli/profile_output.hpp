// profile.csv (shear stages): the layer profile of the sample (paper Fig. 15
// style), one row per layer, at every 0.1 of gamma and at each shear stage's
// end:
//   stage,gamma,layer,y_lo,y_hi,y_over_ywall,x_over_xwall,void_ratio,kappa,n_disks,n_contacts,n_bonded,
//   broken_tension,broken_sliding,broken_rolling,broken_mixed,broken_stuck
// stage: the stage's index in the case (0, 1, ...); gamma: the stage's shear
// strain; y_lo, y_hi in m; y_over_ywall: the layer centre's height above the
// bottom wall / the wall height; x_over_xwall: the layer's mean horizontal
// displacement since the shear start / the top wall's (empty while the wall
// has not moved); void_ratio and kappa of the layer (empty without disks or
// contacts). Disks count in the layer of their centre, contacts in that of
// their contact point; the void ratio uses the exact disk areas in the layer.
// broken_*: the bond ruptures of the stage so far by cause (BreakCause), each
// in the layer that holds its contact point's height at the rupture as a
// fraction of the sample's height then (the layers split the height evenly).
#pragma once

#include <cstddef>
#include <ostream>
#include <vector>

#include "cemcd/analysis.hpp"
#include "run_book.hpp"

namespace cemcd::cli {

extern const char* const kProfileHeader;

// x_wall: the top wall's displacement since the shear start, m; y_bottom,
// y_wall: bottom wall's y and wall height, m.
void write_profile_rows(std::ostream& out, std::size_t stage_index, double gamma, const std::vector<Layer>& layers,
                        double y_bottom, double y_wall, double x_wall, const std::vector<ShearBreak>& breaks);

// The ruptures per layer and cause: n_layers equal shares of the height.
std::vector<BreakTally> breaks_by_layer(const std::vector<ShearBreak>& breaks, std::size_t n_layers);

}  // namespace cemcd::cli
