// Growing a proven box of reference pairs, independently of the order of its faces, and the
// witnesses beyond its faces. docs/reach.md, "R^ij and the product decision", step 3.
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <fmt/format.h>

#include "consistency_detail.hpp"
#include "internal.hpp"
#include "rij_search.hpp"

namespace switchyard::reach::detail {
namespace {

// Faces are pushed to a relative kFaceTolerance of the farthest position proven.
constexpr double kFaceTolerance = 1e-9;
// Common-step rounds before the search settles the faces one at a time (each round moves every
// face that has room; rounds stop early once one makes no progress).
constexpr int kMaxScaleRounds = 12;

double tolerance_at(double v) { return kFaceTolerance * std::max(1.0, std::abs(v)); }

// Face f of a box: coordinate f / 2, upper side when f is odd.
Eigen::Index coord(int f) { return f / 2; }
bool upper_side(int f) { return f % 2 == 1; }
double& face_of(Eigen::VectorXd& lo, Eigen::VectorXd& hi, int f) { return upper_side(f) ? hi(coord(f)) : lo(coord(f)); }
double limit_of(const PairSearch& ps, int f) { return upper_side(f) ? ps.full_hi(coord(f)) : ps.full_lo(coord(f)); }

// The position to which face f of the proven box [lo, hi] may move on its own: face_limit's
// proposal (round to nearest, not verified) within R_i × R_j; the face itself when it has no
// room (or the proposal is NaN).
double face_target(PairSearch& ps, const Eigen::VectorXd& lo, const Eigen::VectorXd& hi, int f) {
  const bool upper = upper_side(f);
  const double v = upper ? hi(coord(f)) : lo(coord(f));
  const double limit = limit_of(ps, f);
  if (v == limit) return v;
  const double proposal = face_limit(ps.T, ps.box(lo, hi), coord(f), upper, ps.horizon, ps.proven_entry, ps.x_progress);
  if (std::isnan(proposal)) return v;
  const double far = upper ? std::min(limit, proposal) : std::max(limit, proposal);
  return (upper ? far > v : far < v) ? far : v;
}

// Pushes face f of the proven box [lo, hi] outward on its own: to face_limit's proposal when
// scan_box proves it (just inside it: rows of open sets are strict and fail at the threshold),
// else by bisection between the last proven position and the proposal. The box stays proven.
void push_face(PairSearch& ps, Eigen::VectorXd& lo, Eigen::VectorXd& hi, int f) {
  double& v = face_of(lo, hi, f);
  const double keep = v;
  double far = face_target(ps, lo, hi, f);
  if (far == keep || std::abs(far - keep) <= tolerance_at(keep)) return;
  if (std::isinf(far)) {
    v = far;
    if (box_proven(ps, lo, hi)) return;
    // an unbounded proposal that does not verify (far is infinite only when the limit is):
    // search a finite one below
    far = keep + (upper_side(f) ? 1.0 : -1.0) * 4.0 * ps.unbounded_cap;
  }
  for (double frac : {1.0 - 1e-12, 1.0 - 1e-9, 1.0 - 1e-6}) {
    v = keep + (far - keep) * frac;
    if (box_proven(ps, lo, hi)) return;
  }
  double good_v = keep, bad_v = far;
  for (int it = 0; it < 40 && std::abs(bad_v - good_v) > tolerance_at(good_v); ++it) {
    const double mid = 0.5 * (good_v + bad_v);
    v = mid;
    if (box_proven(ps, lo, hi)) good_v = mid; else bad_v = mid;
  }
  v = good_v;
}

// Moves face f of the proven box to just inside its proposal when scan_box proves it there,
// however small the room (the growth stops each face within its tolerance; this gives back
// that last part). Just inside, since the rows of open sets are strict and fail at the
// threshold itself: short of it by a fraction of the way from where the face started (start,
// as a face pushed on its own from there stops), else by a few units of 1e-13 relative.
void polish_face(PairSearch& ps, Eigen::VectorXd& lo, Eigen::VectorXd& hi, int f, double start) {
  double& v = face_of(lo, hi, f);
  const double keep = v, far = face_target(ps, lo, hi, f);
  if (far == keep || std::isinf(far) || std::isinf(start)) return;
  const double inward = upper_side(f) ? -1.0 : 1.0;
  std::vector<double> tries;
  for (double frac : {1.0 - 1e-12, 1.0 - 1e-9}) tries.push_back(start + (far - start) * frac);
  for (double rel : {1e-13, 1e-12, 1e-11, 1e-10}) tries.push_back(far + inward * rel * std::max(1.0, std::abs(far)));
  for (double x : tries) {
    v = x;
    if ((upper_side(f) ? v > keep : v < keep) && box_proven(ps, lo, hi)) return;
  }
  v = keep;
}

// The targets of every face of [lo, hi] (face_target), each computed for the box as it is.
std::vector<double> face_targets(PairSearch& ps, const Eigen::VectorXd& lo, const Eigen::VectorXd& hi) {
  std::vector<double> t(static_cast<std::size_t>(2 * ps.dims));
  for (int f = 0; f < 2 * ps.dims; ++f) t[static_cast<std::size_t>(f)] = face_target(ps, lo, hi, f);
  return t;
}

bool has_room(const Eigen::VectorXd& lo, const Eigen::VectorXd& hi, const std::vector<double>& t, int f) {
  const double v = upper_side(f) ? hi(coord(f)) : lo(coord(f));
  return std::abs(t[static_cast<std::size_t>(f)] - v) > tolerance_at(v);
}

// Faces whose target is unbounded move there all together, or not at all; the others keep a
// finite target (4 caps beyond the face).
void unbounded_faces(PairSearch& ps, Eigen::VectorXd& lo, Eigen::VectorXd& hi, std::vector<double>& t) {
  Eigen::VectorXd l2 = lo, h2 = hi;
  bool any = false;
  for (int f = 0; f < 2 * ps.dims; ++f)
    if (std::isinf(t[static_cast<std::size_t>(f)])) {
      face_of(l2, h2, f) = t[static_cast<std::size_t>(f)];
      any = true;
    }
  if (!any) return;
  if (box_proven(ps, l2, h2)) {
    lo = l2;
    hi = h2;
  }
  for (int f = 0; f < 2 * ps.dims; ++f) {
    double& tf = t[static_cast<std::size_t>(f)];
    if (std::isinf(tf)) tf = face_of(lo, hi, f) + (upper_side(f) ? 1.0 : -1.0) * (std::isinf(face_of(lo, hi, f)) ? 0.0 : 4.0 * ps.unbounded_cap);
    if (std::isnan(tf)) tf = face_of(lo, hi, f);
  }
}

// One common step: every face moves the same fraction λ of the way to its target, the largest λ
// proven (tried just inside 1, then bisected). Returns whether some face moved by more than its
// tolerance; [lo, hi] stays proven.
bool common_step(PairSearch& ps, Eigen::VectorXd& lo, Eigen::VectorXd& hi, const std::vector<double>& t) {
  const Eigen::Index n = ps.dims;
  Eigen::VectorXd tlo(n), thi(n);
  for (Eigen::Index l = 0; l < n; ++l) {
    tlo(l) = t[static_cast<std::size_t>(2 * l)];
    thi(l) = t[static_cast<std::size_t>(2 * l + 1)];
  }
  // (a face already at infinity stays there)
  const Eigen::VectorXd dlo = (lo.array().isFinite()).select(tlo - lo, 0.0);
  const Eigen::VectorXd dhi = (hi.array().isFinite()).select(thi - hi, 0.0);
  auto at = [&](double lam, Eigen::VectorXd& l2, Eigen::VectorXd& h2) {
    l2 = (lo + lam * dlo).cwiseMin(lo);
    h2 = (hi + lam * dhi).cwiseMax(hi);
  };
  auto moved = [&](double lam) {
    for (Eigen::Index l = 0; l < n; ++l)
      if (std::abs(lam * dlo(l)) > tolerance_at(lo(l)) || std::abs(lam * dhi(l)) > tolerance_at(hi(l))) return true;
    return false;
  };
  Eigen::VectorXd l2, h2;
  for (double lam : {1.0 - 1e-12, 1.0 - 1e-9, 1.0 - 1e-6}) {
    at(lam, l2, h2);
    if (box_proven(ps, l2, h2)) {
      const bool m = moved(lam);
      lo = l2;
      hi = h2;
      return m;
    }
  }
  double good = 0.0, bad = 1.0 - 1e-6;
  for (int it = 0; it < 60 && moved(bad - good); ++it) {
    const double mid = 0.5 * (good + bad);
    at(mid, l2, h2);
    if (box_proven(ps, l2, h2)) good = mid; else bad = mid;
  }
  if (!moved(good)) return false;
  at(good, l2, h2);
  lo = l2;
  hi = h2;
  return true;
}

// The face whose move to its target on its own would add the most volume (widths floored at a
// billionth of the capped R_i × R_j's, so that a point's faces compare); -1 when none has room.
// Ties go to the lower face index (only an exactly symmetric pair has them).
int best_single_face(const PairSearch& ps, const Eigen::VectorXd& lo, const Eigen::VectorXd& hi,
                     const std::vector<double>& t) {
  int best = -1;
  double best_gain = 0.0;
  for (int f = 0; f < 2 * ps.dims; ++f) {
    if (!has_room(lo, hi, t, f)) continue;
    const Eigen::Index l = coord(f);
    const double floor = 1e-9 * std::max(1.0, ps.ghi(l) - ps.glo(l));
    const double width = hi(l) - lo(l);
    const double grown = upper_side(f) ? t[static_cast<std::size_t>(f)] - lo(l) : hi(l) - t[static_cast<std::size_t>(f)];
    const double gain = std::isfinite(width) ? std::log((grown + floor) / (width + floor)) : 0.0;
    if (best < 0 || gain > best_gain) {
      best = f;
      best_gain = gain;
    }
  }
  return best;
}

}  // namespace

// The box grows in common steps (every face the same fraction of the way to where it could go
// on its own) until a step makes no progress, then by the single face that adds the most volume,
// then in common steps again, until no face has room; last, each face is given back what its
// tolerance left (polish_face). Each rule treats the faces alike, so the
// box does not depend on the order of the coordinates (up to the faces' tolerance and ties).
// A face's room only shrinks as the box grows (a larger box's rows have maxima no smaller), so
// a face that had none keeps none, and a face pushed on its own is settled. Faces with an
// unbounded target go there first, all together or none.
void grow_box(PairSearch& ps, Eigen::VectorXd& lo, Eigen::VectorXd& hi) {
  const Eigen::VectorXd lo0 = lo, hi0 = hi;
  std::vector<double> t = face_targets(ps, lo, hi);
  unbounded_faces(ps, lo, hi, t);
  for (int pushes = 0; pushes <= 2 * ps.dims; ++pushes) {
    for (int round = 0; round < kMaxScaleRounds; ++round) {
      if (round > 0) {
        t = face_targets(ps, lo, hi);
        unbounded_faces(ps, lo, hi, t);
      }
      bool room = false;
      for (int f = 0; f < 2 * ps.dims && !room; ++f) room = has_room(lo, hi, t, f);
      if (!room || !common_step(ps, lo, hi, t)) break;
    }
    t = face_targets(ps, lo, hi);
    unbounded_faces(ps, lo, hi, t);
    const int f = best_single_face(ps, lo, hi, t);
    if (f < 0) break;
    push_face(ps, lo, hi, f);
    t = face_targets(ps, lo, hi);
  }
  // (in face order: what is left is within the faces' tolerance)
  for (int f = 0; f < 2 * ps.dims; ++f) polish_face(ps, lo, hi, f, upper_side(f) ? hi0(coord(f)) : lo0(coord(f)));
}

FaceWitnesses face_witnesses(PairSearch& ps, const Eigen::VectorXd& lo, const Eigen::VectorXd& hi) {
  FaceWitnesses w;
  PointAsk ask;
  ask.linear_equilibrium = true;
  ask.exit_witness = false;
  ask.reasons = false;
  // A point inside the box for the coordinates other than the face's (any such point lies in
  // every box that contains this one).
  Eigen::VectorXd inner(ps.dims);
  for (Eigen::Index l = 0; l < ps.dims; ++l) {
    const double a = std::max(lo(l), ps.glo(l)), b = std::min(hi(l), ps.ghi(l));
    inner(l) = a <= b ? 0.5 * (a + b) : std::clamp(0.0, lo(l), hi(l));
  }
  for (int f = 0; f < 2 * ps.dims; ++f) {
    const Eigen::Index l = coord(f);
    const double v = upper_side(f) ? hi(l) : lo(l);
    const double limit = limit_of(ps, f);
    if (v == limit || std::isinf(v)) continue;
    ++w.faces;
    const double sign = upper_side(f) ? 1.0 : -1.0;
    const double width = std::max(ps.ghi(l) - ps.glo(l), 0.0);
    const double room = std::isfinite(limit) ? std::abs(limit - v) : std::max(width, 1.0);
    auto refuted = [&](double delta) {
      Eigen::VectorXd p = inner;
      p(l) = v + sign * delta;
      if (upper_side(f) ? !(p(l) <= limit) : !(p(l) >= limit)) p(l) = limit;
      return decide(ps.from, ps.to, ps.tube, ps.T, p.head(ps.mi), p.tail(ps.mj), ps.horizon, ask).verdict ==
             Consistency::NotConsistent;
    };
    // One decision per face, just beyond it (each decision scans the tube; more distances per
    // face cost a fifth of a synthetic graph build).
    const double near = std::min(std::max(1e-6 * std::max(width, std::abs(v)), 1e-12), room);
    const double found = refuted(near) ? near : std::numeric_limits<double>::quiet_NaN();
    if (!std::isnan(found)) ++w.witnessed;
  }
  return w;
}

std::string describe_faces(const FaceWitnesses& w) {
  if (w.faces == 0) return "every face lies on a side of the reference boxes";
  if (w.maximal()) return "maximal: a NotConsistent witness just beyond each face";
  const std::string found = "its faces are the largest found (grown in common steps, then face by face)";
  if (w.witnessed == 0) return found + ", not proven maximal";
  return fmt::format("{}; a NotConsistent witness just beyond {} of its {} inner faces", found, w.witnessed, w.faces);
}

}  // namespace switchyard::reach::detail
