#include <switchyard/reach/sweep.hpp>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ostream>
#include <stdexcept>
#include <thread>

#include <unistd.h>

#include <fmt/format.h>
#include <fmt/ostream.h>
#include <tbb/blocked_range.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include "consistency_detail.hpp"
#include "internal.hpp"
#include "pair_table.hpp"

namespace switchyard::reach {

Box sweep_window(const Box& references, double extent) {
  Eigen::VectorXd lo = references.lower(), hi = references.upper();
  for (Eigen::Index k = 0; k < references.dim(); ++k) {
    if (!std::isfinite(lo(k)) && !std::isfinite(hi(k))) {
      lo(k) = -extent;
      hi(k) = extent;
    } else if (!std::isfinite(lo(k))) {
      lo(k) = hi(k) - 2 * extent;
    } else if (!std::isfinite(hi(k))) {
      hi(k) = lo(k) + 2 * extent;
    }
    if (references.boundary() == Boundary::Open) {
      const double e = (hi(k) - lo(k)) * 1e-6;
      lo(k) += e;
      hi(k) -= e;
    }
  }
  return Box(lo, hi);
}

void SweepResult::point(std::size_t index, Eigen::VectorXd& r_from, Eigen::VectorXd& r_to) const {
  const auto dims = axes.size();
  std::vector<std::size_t> q(dims);
  for (std::size_t l = dims; l-- > 0;) {
    q[l] = index % axes[l].size();
    index /= axes[l].size();
  }
  const auto mi = static_cast<Eigen::Index>(r_from.size());
  for (std::size_t l = 0; l < dims; ++l) {
    const auto L = static_cast<Eigen::Index>(l);
    if (L < mi) r_from(L) = axes[l][q[l]]; else r_to(L - mi) = axes[l][q[l]];
  }
}

SweepResult sweep(const SetpointMode& from, const SetpointMode& to, const ModeTube& tube, const SweepOptions& opt) {
  detail::check_pair_inputs(from, to, tube, "sweep");
  const Eigen::Index mi = from.reference_dim(), mj = to.reference_dim();
  const auto dims = static_cast<std::size_t>(mi + mj);
  if (opt.points.empty()) throw std::invalid_argument("sweep: points must not be empty");
  if (opt.points.size() != 1 && opt.points.size() != dims)
    throw std::invalid_argument(fmt::format("sweep: points must have 1 or {} entries, got {}", dims, opt.points.size()));
  const Box bi = opt.from_box.value_or(from.references), bj = opt.to_box.value_or(to.references);
  if (bi.dim() != mi || bj.dim() != mj) throw std::invalid_argument("sweep: box dimensions must match the references");
  SweepResult res;
  res.from_mode = from.name;
  res.to_mode = to.name;
  res.total = 1;
  if (!opt.axes.empty()) {
    if (opt.axes.size() != dims)
      throw std::invalid_argument(fmt::format("sweep: axes must have {} entries, got {}", dims, opt.axes.size()));
    for (std::size_t l = 0; l < dims; ++l) {
      const auto L = static_cast<Eigen::Index>(l);
      const Box& R = L < mi ? from.references : to.references;
      const Eigen::Index k = L < mi ? L : L - mi;
      if (opt.axes[l].empty()) throw std::invalid_argument(fmt::format("sweep: axis {} has no values", l));
      for (double v : opt.axes[l]) {
        const bool open = R.boundary() == Boundary::Open;
        const bool in = open ? (v > R.lower()(k) && v < R.upper()(k)) : (v >= R.lower()(k) && v <= R.upper()(k));
        if (!in) throw std::invalid_argument(fmt::format("sweep: axis {} value {} is outside the reference set", l, v));
      }
      res.total *= opt.axes[l].size();
    }
    res.axes = opt.axes;
  }
  for (std::size_t l = 0; l < dims && opt.axes.empty(); ++l) {
    const int n = opt.points.size() == 1 ? opt.points[0] : opt.points[l];
    if (n < 1) throw std::invalid_argument("sweep: every axis needs at least one point");
    const auto L = static_cast<Eigen::Index>(l);
    double lo = L < mi ? bi.lower()(L) : bj.lower()(L - mi);
    double hi = L < mi ? bi.upper()(L) : bj.upper()(L - mi);
    const Box& R = L < mi ? from.references : to.references;
    const double rlo = L < mi ? R.lower()(L) : R.lower()(L - mi), rhi = L < mi ? R.upper()(L) : R.upper()(L - mi);
    lo = std::max(lo, -opt.unbounded_cap);
    hi = std::min(hi, opt.unbounded_cap);
    if (R.boundary() == Boundary::Open) {
      if (lo <= rlo) lo = std::nextafter(rlo, detail::kInf);
      if (hi >= rhi) hi = std::nextafter(rhi, -detail::kInf);
    }
    if (lo < rlo || hi > rhi || lo > hi)
      throw std::invalid_argument(fmt::format("sweep: axis {} range [{}, {}] is outside the reference set", l, lo, hi));
    std::vector<double> ax(static_cast<std::size_t>(n));
    for (int q = 0; q < n; ++q)
      ax[static_cast<std::size_t>(q)] = n == 1 ? 0.5 * (lo + hi) : std::clamp(lo + (hi - lo) * q / (n - 1), lo, hi);
    res.axes.push_back(std::move(ax));
    res.total *= static_cast<std::size_t>(n);
  }
  const auto table_ptr = detail::pair_table(from, to, tube);
  const detail::PairTable& T = *table_ptr;
  if (opt.keep_points) {
    res.verdict.assign(res.total, Consistency::Unknown);
    res.entry_lower.assign(res.total, 0.0f);
    res.entry_upper.assign(res.total, 0.0f);
  }
  std::atomic<std::size_t> done{0}, n_c{0}, n_n{0};
  std::atomic<bool> finished{false};
  const bool bar = opt.progress && isatty(fileno(stderr));
  std::thread progress;
  if (bar)
    progress = std::thread([&] {
      while (!finished.load()) {
        const double f = static_cast<double>(done.load()) / static_cast<double>(res.total);
        const int w = 40;
        const int filled = static_cast<int>(f * w);
        fmt::print(stderr, "\r{} -> {} [{}{}] {:5.1f}%", from.name, to.name, std::string(static_cast<std::size_t>(filled), '#'),
                   std::string(static_cast<std::size_t>(w - filled), ' '), 100.0 * f);
        std::fflush(stderr);
        std::this_thread::sleep_for(std::chrono::milliseconds(200));
      }
      fmt::print(stderr, "\r{} -> {} done{}\n", from.name, to.name, std::string(50, ' '));
    });
  // "Already inside at t* = 0" as consistent_switch decides it: once when neither set moves
  // with its reference (then it does not depend on r), else per point.
  const bool sets_fixed = (from.initial_shift.size() == 0 || from.initial_shift.cwiseAbs().maxCoeff() == 0.0) &&
                          (to.initial_shift.size() == 0 || to.initial_shift.cwiseAbs().maxCoeff() == 0.0);
  const bool inside_everywhere =
      sets_fixed && !T.structural_fail && !T.unsupported &&
      detail::initial_inside(from, to, from.references.lower(), from.references.upper(), to.references.lower(),
                             to.references.upper());
  // The per-point decision of consistent_switch without reasons or the exit witness search
  // (a search per point would cost as much as the sweep), the linear equilibrium rows first.
  detail::PointAsk ask;
  ask.linear_equilibrium = true;
  ask.witnesses = opt.witnesses;
  ask.exit_witness = false;
  ask.reasons = false;
  if (sets_fixed) ask.inside = inside_everywhere;
  const auto t0 = std::chrono::steady_clock::now();
  auto body = [&](const tbb::blocked_range<std::size_t>& range) {
    if (cancel_requested(opt.cancel)) return;
    Eigen::VectorXd ri(mi), rj(mj);
    std::size_t c = 0, nn = 0;
    for (std::size_t idx = range.begin(); idx != range.end(); ++idx) {
      res.point(idx, ri, rj);
      const ConsistencyResult r = detail::decide(from, to, tube, T, ri, rj, opt.horizon, ask);
      if (r.verdict == Consistency::Consistent) ++c;
      if (r.verdict == Consistency::NotConsistent) ++nn;
      if (opt.keep_points) {
        res.verdict[idx] = r.verdict;
        res.entry_lower[idx] = std::nextafter(static_cast<float>(r.entry_lower), -HUGE_VALF);
        if (static_cast<double>(res.entry_lower[idx]) > r.entry_lower) res.entry_lower[idx] = std::nextafter(res.entry_lower[idx], -HUGE_VALF);
        res.entry_lower[idx] = std::max(res.entry_lower[idx], 0.0f);
        res.entry_upper[idx] = static_cast<float>(r.entry_upper);
        if (static_cast<double>(res.entry_upper[idx]) < r.entry_upper) res.entry_upper[idx] = std::nextafter(res.entry_upper[idx], HUGE_VALF);
      }
    }
    n_c += c;
    n_n += nn;
    done += range.size();
  };
  if (opt.threads > 0) {
    tbb::global_control gc(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(opt.threads));
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, res.total, 256), body);
  } else {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, res.total, 256), body);
  }
  res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  finished = true;
  if (progress.joinable()) progress.join();
  if (cancel_requested(opt.cancel)) throw Cancelled("sweep: cancelled");
  res.consistent = n_c.load();
  res.not_consistent = n_n.load();
  res.unknown = res.total - res.consistent - res.not_consistent;
  return res;
}

void write_csv(std::ostream& out, const SweepResult& r) {
  const std::size_t mi = r.axes.size();
  std::size_t nf = 0;
  for (std::size_t l = 0; l < mi; ++l) out << (l ? "," : "") << "r" << l;
  (void)nf;
  out << ",verdict,entry_lower,entry_upper\n";
  if (r.verdict.empty()) return;
  std::vector<std::size_t> q(mi, 0);
  for (std::size_t idx = 0; idx < r.total; ++idx) {
    std::size_t rem = idx;
    for (std::size_t l = mi; l-- > 0;) {
      q[l] = rem % r.axes[l].size();
      rem /= r.axes[l].size();
    }
    for (std::size_t l = 0; l < mi; ++l) out << (l ? "," : "") << fmt::format("{}", r.axes[l][q[l]]);
    out << ',' << to_string(r.verdict[idx]) << ',' << fmt::format("{}", r.entry_lower[idx]) << ','
        << fmt::format("{}", r.entry_upper[idx]) << '\n';
  }
}

void write_json(std::ostream& out, const SweepResult& r) {
  out << fmt::format("{{\"from\":\"{}\",\"to\":\"{}\",\"axes\":[", r.from_mode, r.to_mode);
  for (std::size_t l = 0; l < r.axes.size(); ++l)
    out << (l ? "," : "") << '[' << fmt::format("{}", fmt::join(r.axes[l], ",")) << ']';
  out << fmt::format("],\"counts\":{{\"total\":{},\"consistent\":{},\"not_consistent\":{},\"unknown\":{}}},\"seconds\":{}",
                     r.total, r.consistent, r.not_consistent, r.unknown, r.seconds);
  out << ",\"points\":[";
  const std::size_t dims = r.axes.size();
  std::vector<std::size_t> q(dims, 0);
  for (std::size_t idx = 0; idx < r.verdict.size(); ++idx) {
    std::size_t rem = idx;
    for (std::size_t l = dims; l-- > 0;) {
      q[l] = rem % r.axes[l].size();
      rem /= r.axes[l].size();
    }
    out << (idx ? "," : "") << '[';
    for (std::size_t l = 0; l < dims; ++l) out << fmt::format("{},", r.axes[l][q[l]]);
    out << fmt::format("\"{}\",{},{}]", to_string(r.verdict[idx]), r.entry_lower[idx], r.entry_upper[idx]);
  }
  out << "]}\n";
}

}  // namespace switchyard::reach
