// The history solver.method = "anderson" keeps during a step (anderson.cpp).
#pragma once

#include <deque>
#include <vector>

#include "cemcd/state.hpp"

namespace cemcd::detail {

struct AndersonScratch {
  std::deque<std::vector<double>> dF, dG;  // differences of residuals and of images
  std::vector<double> x, g, f, f_prev, g_prev;
  std::vector<SolverBody> before;
  std::size_t bytes() const {
    std::size_t n = 0;
    for (const auto& v : dF) n += v.capacity() * sizeof(double);
    for (const auto& v : dG) n += v.capacity() * sizeof(double);
    return n + (x.capacity() + g.capacity() + f.capacity() + f_prev.capacity() + g_prev.capacity()) * sizeof(double) +
           before.capacity() * sizeof(SolverBody);
  }
};

}  // namespace cemcd::detail
