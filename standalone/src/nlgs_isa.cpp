// The NLGS sweep and convergence check, compiled twice: for the baseline
// x86-64 instruction set and, where the CPU has it, with AVX2 encodings
// (three-operand instructions: fewer register copies). No FMA: the same
// operations in the same order, so both give the same bits (a unit test
// compares them); the choice is made at run time. The physics is in
// nlgs_kernel.hpp.
#include <vector>

#include "nlgs.hpp"
#include "nlgs_kernel.hpp"

namespace cemcd::detail {
namespace {

using namespace kernel;

template <bool kRelaxed, bool kMasked = false>
void sweep_baseline(Contact* ct, const Constraint* cc, SolverBody* body, std::size_t nc, const SolveLaws& L,
                    double relax, const std::uint8_t* inside = nullptr) {
  sweep_streams<kRelaxed, kMasked>(ct, cc, body, nc, L, relax, inside);
}
#if defined(__x86_64__) && defined(__GNUC__)
#define CEMCD_SWEEP_AVX2 1
template <bool kRelaxed, bool kMasked = false>
__attribute__((target("avx2"))) void sweep_avx2(Contact* ct, const Constraint* cc, SolverBody* body,
                                                std::size_t nc, const SolveLaws& L, double relax,
                                                const std::uint8_t* inside = nullptr) {
  sweep_streams<kRelaxed, kMasked>(ct, cc, body, nc, L, relax, inside);
}
bool cpu_has_avx2() {
  static const bool has = __builtin_cpu_supports("avx2");
  return has;
}
#endif

}  // namespace

void sweep(std::vector<Contact>& contacts, const std::vector<Constraint>& cs, std::vector<SolverBody>& bodies,
           const SolveLaws& L, double relax) {
  Contact* ct = contacts.data();
  const Constraint* cc = cs.data();
  SolverBody* body = bodies.data();
  const std::size_t nc = cs.size();
#if defined(CEMCD_SWEEP_AVX2)
  if (cpu_has_avx2()) {
    if (relax != 1.0) {
      sweep_avx2<true>(ct, cc, body, nc, L, relax);
    } else {
      sweep_avx2<false>(ct, cc, body, nc, L, relax);
    }
    return;
  }
#endif
  if (relax != 1.0) {
    sweep_baseline<true>(ct, cc, body, nc, L, relax);
  } else {
    sweep_baseline<false>(ct, cc, body, nc, L, relax);
  }
}

void sweep_baseline_isa(std::vector<Contact>& contacts, const std::vector<Constraint>& cs,
                        std::vector<SolverBody>& bodies, const SolveLaws& L, double relax) {
  if (relax != 1.0) {
    sweep_baseline<true>(contacts.data(), cs.data(), bodies.data(), cs.size(), L, relax);
  } else {
    sweep_baseline<false>(contacts.data(), cs.data(), bodies.data(), cs.size(), L, relax);
  }
}

bool sweep_uses_avx2() {
#if defined(CEMCD_SWEEP_AVX2)
  return cpu_has_avx2();
#else
  return false;
#endif
}

namespace {

template <bool kRelaxed>
void sweep_parts_t(Contact* ct, const Constraint* cc, SolverBody* body, const SolveLaws& L, const Parts& parts,
                   double relax, bool parallel) {
  const std::uint8_t* inside = parts.inside.data();
  // The parts' inside contacts touch disjoint bodies (parts.hpp): side by side.
  for_each_part(parts, parallel, [&](int, std::size_t b, std::size_t e) {
#if defined(CEMCD_SWEEP_AVX2)
    if (cpu_has_avx2()) {
      sweep_avx2<kRelaxed, true>(ct + b, cc + b, body, e - b, L, relax, inside + b);
      return;
    }
#endif
    sweep_baseline<kRelaxed, true>(ct + b, cc + b, body, e - b, L, relax, inside + b);
  });
  // Then the contacts between parts, one after the other.
  for (const std::uint32_t idx : parts.separator) update<kRelaxed>(cc[idx], ct[idx], body, L, relax);
}

}  // namespace

void sweep_parts(std::vector<Contact>& contacts, const std::vector<Constraint>& cs, std::vector<SolverBody>& bodies,
                 const SolveLaws& L, const Parts& parts, double relax, bool parallel) {
  if (relax != 1.0) {
    sweep_parts_t<true>(contacts.data(), cs.data(), bodies.data(), L, parts, relax, parallel);
  } else {
    sweep_parts_t<false>(contacts.data(), cs.data(), bodies.data(), L, parts, relax, parallel);
  }
}

namespace {

CheckSums check_range_baseline(const std::vector<Contact>& contacts, const std::vector<Constraint>& cs,
                               const std::vector<SolverBody>& bodies, const SolveLaws& L,
                               const std::uint8_t* inside, std::size_t b, std::size_t e) {
  return check_range_body(contacts, cs, bodies, L, inside, b, e);
}
#if defined(CEMCD_SWEEP_AVX2)
__attribute__((target("avx2"))) CheckSums check_range_avx2(const std::vector<Contact>& contacts,
                                                           const std::vector<Constraint>& cs,
                                                           const std::vector<SolverBody>& bodies, const SolveLaws& L,
                                                           const std::uint8_t* inside, std::size_t b, std::size_t e) {
  return check_range_body(contacts, cs, bodies, L, inside, b, e);
}
#endif

Residual check_baseline(const std::vector<Contact>& contacts, const std::vector<Constraint>& cs,
                        const std::vector<SolverBody>& bodies, const SolveLaws& L) {
  return check_body(contacts, cs, bodies, L);
}
#if defined(CEMCD_SWEEP_AVX2)
__attribute__((target("avx2"))) Residual check_avx2(const std::vector<Contact>& contacts,
                                                    const std::vector<Constraint>& cs,
                                                    const std::vector<SolverBody>& bodies, const SolveLaws& L) {
  return check_body(contacts, cs, bodies, L);
}
#endif

}  // namespace

// As the sweep: the AVX2-encoded copy where the CPU has it (same bits).
Residual check(const std::vector<Contact>& contacts, const std::vector<Constraint>& cs,
               const std::vector<SolverBody>& bodies, const SolveLaws& L) {
#if defined(CEMCD_SWEEP_AVX2)
  if (cpu_has_avx2()) return check_avx2(contacts, cs, bodies, L);
#endif
  return check_baseline(contacts, cs, bodies, L);
}

Residual check_parts(const std::vector<Contact>& contacts, const std::vector<Constraint>& cs,
                     const std::vector<SolverBody>& bodies, const SolveLaws& L, const Parts& parts, bool parallel) {
  std::vector<CheckSums> part(static_cast<std::size_t>(parts.n) + 1);
  const std::uint8_t* inside = parts.inside.data();
  for_each_part(parts, parallel, [&](int g, std::size_t b, std::size_t e) {
#if defined(CEMCD_SWEEP_AVX2)
    if (cpu_has_avx2()) {
      part[g] = check_range_avx2(contacts, cs, bodies, L, inside, b, e);
      return;
    }
#endif
    part[g] = check_range_baseline(contacts, cs, bodies, L, inside, b, e);
  });
  for (const std::uint32_t idx : parts.separator) check_one(cs[idx], contacts[idx], bodies, L, part.back());
  // Added in part order, the separator last: the same bits on any number of threads.
  CheckSums all = part[0];
  for (std::size_t g = 1; g < part.size(); ++g) {
    all.sum_dp2 += part[g].sum_dp2;
    all.max_dp2 = std::max(all.max_dp2, part[g].max_dp2);
    all.sum_p += part[g].sum_p;
    all.n_loaded += part[g].n_loaded;
    all.open += part[g].open;
    all.stick += part[g].stick;
    all.slide += part[g].slide;
    all.roll += part[g].roll;
  }
  return finish_check(all);
}

}  // namespace cemcd::detail
