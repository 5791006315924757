// The added disturbance's part of the error, without wrapping (added_disturbance.hpp).

#include <switchyard/model/added_disturbance.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <switchyard/reach/expm.hpp>
#include <switchyard/sets/interval.hpp>

namespace switchyard::model {

StepFactors step_factors(const Eigen::MatrixXd& A, const Eigen::MatrixXd& G, double delta, int substeps) {
  if (A.rows() != A.cols() || !A.allFinite() || G.rows() != A.rows() || !(delta > 0.0) || substeps < 1)
    throw std::invalid_argument("step_factors: expected a finite square A, G with A's rows, delta > 0 and substeps >= 1");
  const Eigen::Index k = A.rows();
  const double sigma = delta / substeps;
  // e^{|A|σ} ≥ sup_{u≤σ} |e^{Au}|. I + F1 is rounded to nearest here: the relative slack below
  // (1e-12) covers that one rounding, those of the sums, and σ j differing from fl(σ j).
  const Eigen::MatrixXd Esub = Eigen::MatrixXd::Identity(k, k) + reach::abs_exp_remainders(A, sigma).first;
  std::vector<Eigen::MatrixXd> absphi;  // |Φ(jσ)| over the enclosure
  for (int j = 0; j < substeps; ++j) {
    const reach::MatrixEnclosure P = reach::expm_enclosure(A, sigma * j);
    RoundUpward up;
    absphi.push_back((P.mid.cwiseAbs() + P.rad).eval());
  }
  StepFactors f;
  RoundUpward up;  // products and sums of nonnegative matrices: upper bounds
  Eigen::MatrixXd I = Eigen::MatrixXd::Zero(k, k);  // ≥ ∫_0^δ |e^{As}| ds
  for (const auto& P : absphi) I += (P * Esub) * sigma;
  I *= 1.0 + 1e-12;
  f.D = A.cwiseAbs() * I;
  f.D *= 1.0 + 1e-12;
  f.Gint = I * G.cwiseAbs();
  f.Gint *= 1.0 + 1e-12;
  return f;
}

AddedDisturbance::AddedDisturbance(const reach::ModeTube& base, const Eigen::MatrixXd& A, const Eigen::MatrixXd& G,
                                   int substeps)
    : delta_(base.options.step), times_(base.times), factors_(step_factors(A, G, base.options.step, substeps)) {
  if (base.size() < 2) throw std::invalid_argument("AddedDisturbance: the base tube has no segment");
  if (A.rows() != base.k) throw std::invalid_argument("AddedDisturbance: A does not match the tube's tracked dimension");
  cumulative_.reserve(base.size());
  cumulative_.push_back(Eigen::MatrixXd::Zero(A.rows(), G.cols()));
  RoundUpward up;
  for (std::size_t j = 0; j + 1 < base.size(); ++j) {
    const Eigen::MatrixXd absP = base.phi_mid[j].cwiseAbs() + base.phi_rad[j];  // ≥ |Φ(jδ)|
    cumulative_.push_back(cumulative_.back() + absP * factors_.Gint);
  }
}

// Step i covers [iδ, (i+1)δ]. The piece q = [e_{q−1}, e_q) meets at most the steps
// [b_q, b_{q+1} + 2) with b_q = floor(e_{q−1}/δ − 1e-6): the step holding e_{q−1} is
// floor(e_{q−1}/δ) ≥ b_q, and the last step holding times below e_q is ceil(e_q/δ) − 1 ≤ b_{q+1} + 1
// (the 1e-6 absorbs the rounding of the quotient). Runs break wherever that set changes; each
// carries the largest |v| of the pieces it meets.
std::vector<AddedDisturbance::Run> AddedDisturbance::step_runs(const std::vector<double>& ends,
                                                               const std::vector<Eigen::VectorXd>& wabs) const {
  const std::size_t P = ends.size();
  const std::size_t steps = times_.size() - 1;
  std::vector<std::size_t> b(P + 1, 0);
  for (std::size_t q = 1; q < P; ++q)
    b[q] = static_cast<std::size_t>(std::max(0.0, std::min(std::floor(ends[q - 1] / delta_ - 1e-6), static_cast<double>(steps))));
  b[P] = steps;
  std::vector<std::size_t> cuts{0, steps};
  for (std::size_t q = 1; q < P; ++q) {
    cuts.push_back(b[q]);
    cuts.push_back(std::min(b[q] + 2, steps));
  }
  std::sort(cuts.begin(), cuts.end());
  cuts.erase(std::unique(cuts.begin(), cuts.end()), cuts.end());
  std::vector<Run> runs;
  for (std::size_t c = 0; c + 1 < cuts.size(); ++c) {
    const std::size_t a = cuts[c], e = cuts[c + 1];
    Eigen::VectorXd w;
    for (std::size_t q = 0; q < P; ++q) {
      const std::size_t lo = b[q], hi = q + 1 < P ? b[q + 1] + 2 : steps;
      if (lo <= a && e <= hi) w = w.size() ? w.cwiseMax(wabs[q]).eval() : wabs[q];
    }
    runs.push_back({a, e, w});
  }
  return runs;
}

// |V(t_N)| ≤ Σ_runs Σ_{i=a}^{b−1} |Φ_{N−1−i}| Gint w_run = Σ_runs (C[N−a] − C[N−b]) w_run; the
// difference of two rounded-up partial sums gets the slack of their rounding (≤ 4 (N+1) u C[N−a]).
Eigen::VectorXd AddedDisturbance::at_sample(std::size_t N, const std::vector<Run>& runs) const {
  const Eigen::Index k = cumulative_.front().rows();
  Eigen::VectorXd v = Eigen::VectorXd::Zero(k);
  const double slack = std::max(1e-10, 4.0 * static_cast<double>(N + 1) * std::numeric_limits<double>::epsilon());
  RoundUpward up;
  for (const Run& r : runs) {
    const std::size_t a = std::min(r.a, N), b = std::min(r.b, N);
    if (b <= a) continue;
    Eigen::MatrixXd M = cumulative_[N - a] - cumulative_[N - b];
    M += cumulative_[N - a] * slack;
    for (Eigen::Index c = 0; c < M.cols(); ++c) v += M.col(c) * r.w(c);
  }
  return v;
}

std::vector<Eigen::VectorXd> AddedDisturbance::segment_radii(const std::vector<double>& ends,
                                                             const std::vector<Eigen::VectorXd>& wabs) const {
  if (ends.empty() || ends.size() != wabs.size() || ends.back() != std::numeric_limits<double>::infinity())
    throw std::invalid_argument("AddedDisturbance: expected one |v| bound per piece, the last piece to +infinity");
  const Eigen::Index p = factors_.Gint.cols();
  for (const auto& w : wabs)
    if (w.size() != p || !(w.array() >= 0.0).all())
      throw std::invalid_argument("AddedDisturbance: expected nonnegative |v| bounds, one per added column");
  const std::vector<Run> runs = step_runs(ends, wabs);
  std::vector<Eigen::VectorXd> out;
  out.reserve(times_.size() - 1);
  Eigen::VectorXd vprev = at_sample(0, runs);
  for (std::size_t s = 0; s + 1 < times_.size(); ++s) {
    const double t0 = times_[s], t1 = times_[s + 1];
    // The pieces this segment meets: t0 ≤ e_q and t1 ≥ e_{q−1} in the rounded sample times is
    // implied by the exact times meeting the piece (rounding is monotone).
    Eigen::VectorXd w = Eigen::VectorXd::Zero(p);
    double start = 0.0;
    for (std::size_t q = 0; q < ends.size(); ++q) {
      if (t0 <= ends[q] && t1 >= start) w = w.cwiseMax(wabs[q]);
      start = ends[q];
    }
    const Eigen::VectorXd vnext = at_sample(s + 1, runs);
    Eigen::VectorXd pad;
    {
      RoundUpward up;
      pad = vprev + factors_.D * vprev;
      if (p) pad += factors_.Gint * w;
      pad = pad.cwiseMax(vnext);
    }
    out.push_back(std::move(pad));
    vprev = vnext;
  }
  return out;
}

}  // namespace switchyard::model
