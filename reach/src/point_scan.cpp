// Scanning a table at one reference pair. docs/reach.md, "The layers".
#include "point_scan.hpp"

#include <algorithm>
#include <stdexcept>

#include "fast_paths.hpp"
#include "row_order.hpp"

namespace switchyard::reach::detail {
namespace {

struct ScannerStorage {
  std::vector<double> tube, block_low;
  bool in_use = false;
};
ScannerStorage& scanner_storage() {
  thread_local ScannerStorage s;
  return s;
}

// Whether X_i is shown on segment seg at the point (every X_i row of the segment holds).
bool x_shown(const PairTable& t, const PointTerms& pt, std::size_t seg) {
  for (Eigen::Index q = 0; q < t.n_x; ++q)
    if (!pt.holds(t.x->rows, static_cast<Eigen::Index>(seg) * t.n_x + q)) return false;
  return true;
}

}  // namespace

std::size_t first_x_failure(const PairTable& t, const double* ri, std::size_t from_segment) {
  // The X_i rows have zero r_j coefficients (build writes zeros there), so r_j = 0 gives the
  // same sums as any r_j: s + 0·r_j = s.
  const PointTerms pt(t.mi, t.mj, t.in.ri_origin, ri, nullptr);  // (in and x share ri_origin)
  const std::size_t K = t.samples;
  for (std::size_t seg = from_segment; seg + 1 < K; ++seg)
    if (!x_shown(t, pt, seg)) return seg;
  return K == 0 ? 0 : K - 1;
}

PointScan scan_point(const PairTable& t, const double* ri, const double* rj, double horizon,
                     const ScanOptions& options) {
  PointScan ps;
  const std::size_t K = t.samples;
  const PointTerms pt(t.mi, t.mj, t.in.ri_origin, ri, rj);  // (in and x share ri_origin)
  Eigen::Index first_in = 0;  // the entry row tried first (row_order.hpp)
  std::size_t checked_x = 0;  // segments [0, checked_x) shown inside X_i
  const TargetUppers in_target(pt, t.in);
  for (std::size_t s = 0; s < K; ++s) {
    if (t.times[s] > horizon) {
      ps.horizon_reached = true;
      break;
    }
    const std::size_t need = std::max<std::size_t>(s, 1);  // segments [0, need) must be in X_i
    if (need > K - 1) {
      ps.horizon_reached = true;
      break;
    }
    if (options.x_fail) {
      if (need > *options.x_fail) {
        ps.x_failed = true;
        ps.x_fail_segment = *options.x_fail;
        break;
      }
    } else {
      while (checked_x < need && x_shown(t, pt, checked_x)) ++checked_x;
      if (checked_x < need) {
        ps.x_failed = true;
        ps.x_fail_segment = checked_x;
        break;
      }
    }
    if (!t.time_ok[s]) continue;
    if (all_rows_hold(t.n_in, first_in, [&](Eigen::Index q) { return pt.holds(t.in, s, q, in_target[q]); })) {
      ps.entered = true;
      ps.entry_sample = s;
      break;
    }
  }
  if (!ps.x_failed && !ps.entered && !ps.horizon_reached) ps.horizon_reached = true;
  if (!options.first_possible) return ps;
  // First segment not proven disjoint from the closure of S_j.
  const std::size_t last = ps.entered ? ps.entry_sample : K - 1;
  ps.first_possible = last;
  const TargetUppers out_target(pt, t.out);
  for (std::size_t seg = 0; seg + 1 < K && seg < last; ++seg) {
    bool disjoint = false;
    for (Eigen::Index q = 0; q < t.n_out && !disjoint; ++q) disjoint = pt.holds(t.out, seg, q, out_target[q]);
    if (!disjoint) {
      ps.first_possible = seg;
      break;
    }
  }
  if (t.split) ps.first_possible = 0;  // the states already in S_j entered at t = 0
  return ps;
}

EntryScanner::EntryScanner(const PairTable& t)
    : t_(t),
      blocks_(t.in, BlockFailure::Somewhere),
      tube_(scanner_storage().tube),
      block_low_(scanner_storage().block_low) {
  if (scanner_storage().in_use) throw std::logic_error("EntryScanner: one per thread at a time");
  scanner_storage().in_use = true;
}

EntryScanner::~EntryScanner() { scanner_storage().in_use = false; }

void EntryScanner::reset(const double* ri, std::size_t x_fail) {
  f_.resize(static_cast<std::size_t>(2 * t_.mi));
  ri_terms(t_.in.ri_origin, ri, t_.mi, f_.data());
  blocks_.set_ri(ri, ri);  // (a point: its own range)
  filled_ = 0;
  blocks_filled_ = 0;
  x_fail_ = x_fail;
}

void EntryScanner::fill_blocks_to(std::size_t k) {
  const auto n = static_cast<std::size_t>(t_.n_in);
  const std::size_t nb = (t_.samples + DirectionRows::kBlock - 1) / DirectionRows::kBlock;
  if (block_low_.size() < nb * n) block_low_.resize(nb * n);
  RoundDownward down;
  for (; blocks_filled_ <= k; ++blocks_filled_)
    for (std::size_t q = 0; q < n; ++q)
      block_low_[blocks_filled_ * n + q] = blocks_.tube_lower(blocks_filled_, static_cast<Eigen::Index>(q));
}

void EntryScanner::fill_to(std::size_t s) {
  const auto n = static_cast<std::size_t>(t_.n_in);
  if (tube_.size() < t_.samples * n) tube_.resize(t_.samples * n);
  for (; filled_ <= s; ++filled_)
    for (std::size_t q = 0; q < n; ++q)
      tube_[filled_ * n + q] = tube_upper(tube_part(t_.in, filled_, static_cast<Eigen::Index>(q)), f_.data());
}

// Whether the pair enters at sample s (all entry rows hold, X_i shown before), without the
// stored terms (the hint and the last sample are tried before the scan fills them).
bool EntryScanner::enters_at(std::size_t s, double horizon) const {
  const std::size_t K = t_.samples;
  if (s >= K || t_.times[s] > horizon) return false;
  const std::size_t need = std::max<std::size_t>(s, 1);
  if (need > K - 1 || need > x_fail_ || !t_.time_ok[s]) return false;
  for (Eigen::Index q = 0; q < t_.n_in; ++q)
    if (!satisfies(tube_upper(tube_part(t_.in, s, q), f_.data()) + target_[static_cast<std::size_t>(q)], t_.in.b(q),
                   t_.in.strict[static_cast<std::size_t>(q)] != 0))
      return false;
  return true;
}

bool EntryScanner::entered(const double* rj, double horizon) {
  const Eigen::Index n = t_.n_in;
  const std::size_t K = t_.samples;
  g_.resize(static_cast<std::size_t>(2 * t_.mj));
  rj_terms(rj, t_.mj, g_.data());
  target_.resize(static_cast<std::size_t>(n));
  for (Eigen::Index q = 0; q < n; ++q) target_[static_cast<std::size_t>(q)] = target_upper(target_part(t_.in, q), g_.data());
  blocks_.set_target([&](Eigen::Index q) { return target_upper(target_part(t_.in, q), g_.data()); });  // (rounded down)
  // `entered` asks for some entry sample, not the first: the one found last (the pairs of a grid
  // enter at similar times) and the last sample (where the tube has settled) are tried first.
  if (K > 0 && ((hint_ < K && enters_at(hint_, horizon)) || enters_at(K - 1, horizon))) return true;
  auto holds = [&](std::size_t s, Eigen::Index q) {
    const auto u = static_cast<std::size_t>(q);
    return satisfies(tube_[s * static_cast<std::size_t>(n) + u] + target_[u], t_.in.b(q), t_.in.strict[u] != 0);
  };
  auto block_fails = [&](std::size_t k, Eigen::Index q) {
    if (k >= blocks_filled_) fill_blocks_to(k);
    return blocks_.fails(block_low_[k * static_cast<std::size_t>(n) + static_cast<std::size_t>(q)], q);
  };
  const bool skip_blocks = fast_paths().block_skipping;
  for (std::size_t s = 0; s < K; ++s) {  // scan_point's loop with a known x_fail
    if (t_.times[s] > horizon) return false;
    const std::size_t need = std::max<std::size_t>(s, 1);
    if (need > K - 1 || need > x_fail_) return false;
    if (pass_failing_block(s, 0, K, n, first_in_, skip_blocks, block_fails)) continue;
    if (!t_.time_ok[s]) continue;
    if (s >= filled_) fill_to(s);
    if (all_rows_hold(n, first_in_, [&](Eigen::Index q) { return holds(s, q); })) {
      hint_ = s;
      return true;
    }
  }
  return false;
}

void EquilibriumRows::reset(const double* ri) {
  const Eigen::Index mi = t_.mi, mj = t_.mj;
  f_.resize(static_cast<std::size_t>(2 * mi));
  ri_terms(t_.eq_out.ri_origin, ri, mi, f_.data());  // (eq_in and eq_out: origin 0)
  g_.assign(static_cast<std::size_t>(2 * mj), 0.0);
  out_part_.resize(static_cast<std::size_t>(t_.eq_out.rows()));
  for (Eigen::Index q = 0; q < t_.eq_out.rows(); ++q)
    out_part_[static_cast<std::size_t>(q)] = linear_ri_part(row_of(t_.eq_out, q), f_.data());
  // The rows of eq_in have no r_j terms (x*(r_i) in S_i): one verdict per r_i.
  Eigen::Index first = 0;
  inside_ = all_rows_hold(t_.eq_in.rows(), first, [&](Eigen::Index q) {
    const LinearRow r = row_of(t_.eq_in, q);
    return satisfies(linear_upper(r, f_.data(), g_.data()), r.rhs, r.strict);
  });
}

bool EquilibriumRows::never_enters(const double* rj) {
  if (!inside_) return false;
  rj_terms(rj, t_.mj, g_.data());
  return some_row(t_.eq_out.rows(), first_out_, [&](Eigen::Index q) {
    const LinearRow r = row_of(t_.eq_out, q);
    return satisfies(linear_upper_from(r, out_part_[static_cast<std::size_t>(q)], g_.data()), r.rhs, r.strict);
  });
}

FastPaths& fast_paths() {
  thread_local FastPaths p;
  return p;
}

}  // namespace switchyard::reach::detail
