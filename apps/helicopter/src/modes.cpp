#include <switchyard/helicopter/modes.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <fmt/format.h>
#include <tbb/parallel_for.h>

#include <switchyard/model/nonlinear_plant.hpp>
#include <switchyard/sets.hpp>

namespace switchyard::helicopter {

namespace {

std::vector<Eigen::Index> tracked_of(ModeKind kind) {
  if (tracks_position(kind)) return {PX, VX, PZ, VZ, THETA, OMEGA, THRUST, TILT};
  return {VX, VZ, THETA, OMEGA, THRUST, TILT};
}

Box reference_box(ModeKind kind) {
  switch (kind) {
    case ModeKind::Hover: return Box::unbounded(2);  // R_1 = R²
    case ModeKind::Cruise: return Box(Eigen::Vector2d(-3, -3), Eigen::Vector2d(3, 3));  // our reading
    case ModeKind::Ascend: return Box(Eigen::Vector2d(2, -3), Eigen::Vector2d(4, 0));
    case ModeKind::Descend: return Box(Eigen::Vector2d(2, 0), Eigen::Vector2d(4, 3));
  }
  throw std::invalid_argument("reference_box: unknown ModeKind");
}

}  // namespace

std::vector<double> RemainderOptions::default_piece_ends() {
  std::vector<double> e;
  for (int k = 1; k < 20; ++k) e.push_back(0.05 * k);        // 0.05 .. 0.95
  for (int k = 4; k < 20; ++k) e.push_back(0.25 * k);        // 1 .. 4.75
  for (int k = 5; k < 20; ++k) e.push_back(static_cast<double>(k));  // 5 .. 19
  for (double t : {20.0, 25.0, 30.0, 40.0, 50.0, 60.0, 80.0, 100.0, 150.0}) e.push_back(t);
  return e;
}

reach::SetpointMode paper_mode_without_remainder(ModeKind kind, const Controller& c, const PaperSets& sets) {
  reach::SetpointMode m{.name = mode_name(kind),
                        .state_names = state_names(),
                        .references = reference_box(kind),
                        .equilibrium_offset = c.equilibrium({0.0, 0.0}),
                        .equilibrium_map = Eigen::MatrixXd::Zero(kStateDim, 2),
                        .tracked = tracked_of(kind),
                        .dynamics = {},
                        .initial_base = ProductSet(kStateDim),
                        .initial_shift = Eigen::MatrixXd::Zero(kStateDim, 2),
                        .constraints = ProductSet(kStateDim)};
  const bool pos = tracks_position(kind);
  m.equilibrium_map(pos ? PX : VX, 0) = 1.0;
  m.equilibrium_map(pos ? PZ : VZ, 1) = 1.0;

  const Eigen::Matrix<double, kStateDim, kStateDim> A8 = linearisation(c);
  const Eigen::Index k = static_cast<Eigen::Index>(m.tracked.size());
  m.dynamics.A.resize(k, k);
  for (Eigen::Index i = 0; i < k; ++i)
    for (Eigen::Index j = 0; j < k; ++j)
      m.dynamics.A(i, j) = A8(m.tracked[static_cast<std::size_t>(i)], m.tracked[static_cast<std::size_t>(j)]);
  m.dynamics.B = Eigen::MatrixXd::Zero(k, 0);

  // S_in = B(0, 0.2) over [θ, θ̇, T_M - m g, a_M]: a ball around hover trim.
  Eigen::Vector4d trim(0.0, 0.0, c.params.hover_thrust(), 0.0);
  const Ball s_in(trim, sets.inner_ball, Boundary::Open);
  if (pos) {
    m.initial_base.add({PX, VX}, Ball(Eigen::Vector2d::Zero(), sets.hover_ball, Boundary::Open));
    m.initial_base.add({PZ, VZ}, Ball(Eigen::Vector2d::Zero(), sets.hover_ball, Boundary::Open));
    m.initial_shift = m.equilibrium_map;  // S_1(r_1) is centred at the setpoint
  } else {
    Eigen::Vector2d lo, hi;
    switch (kind) {
      case ModeKind::Cruise: lo << -3.5, -3.5; hi << 3.5, 3.5; break;
      case ModeKind::Ascend: lo << 1.5, -3.5; hi << 4.5, 0.5; break;
      default: lo << 1.5, -0.5; hi << 4.5, 3.5; break;
    }
    m.initial_base.add({VX, VZ}, Box(lo, hi, Boundary::Open));  // fixed: shift 0
  }
  m.initial_base.add({THETA, OMEGA, THRUST, TILT}, s_in);

  // X_i: velocity bounds and θ ∈ (-π/2, π/2). M_PI/2 in double is below π/2: the box we
  // check against is inside the paper's set (conservative).
  Eigen::Vector3d xlo(sets.v_lo, sets.v_lo, -M_PI / 2), xhi(sets.v_hi, sets.v_hi, M_PI / 2);
  if (kind == ModeKind::Ascend) {
    xlo(0) = sets.v_cruise_lo;
    xhi(1) = sets.v_ascend_hi;
  } else if (kind == ModeKind::Descend) {
    xlo(0) = sets.v_cruise_lo;
    xlo(1) = sets.v_descend_lo;
  }
  m.constraints.add({VX, VZ, THETA}, Box(xlo, xhi, Boundary::Open));
  return m;
}

model::FixedPointOptions RemainderOptions::fixed_point() const {
  model::FixedPointOptions o;
  o.piece_ends = piece_ends.empty() ? default_piece_ends() : piece_ends;
  o.inflation = inflation;
  o.max_iterations = max_iterations;
  o.tube = tube;
  o.divergence_limit = 1e4;
  o.verification = model::FixedPointOptions::Verification::Superposed;
  o.inter_sample_substeps = 16;
  return o;
}

HelicopterMode build_mode(ModeKind kind, const Design& design, const RemainderOptions& options,
                          const PaperSets& sets, const Parameters& params) {
  HelicopterMode hm;
  hm.kind = kind;
  hm.controller = make_controller(kind, design, params);
  hm.mode = paper_mode_without_remainder(kind, hm.controller, sets);
  reach::SetpointMode plant_sets = hm.mode;
  plant_sets.dynamics = {};  // A and the remainder are what the model API computes
  const Controller c = hm.controller;
  const auto f = [p = c.params](const auto& x, const auto& u) { return plant(x, u[0], u[1], p); };
  const auto k = [c](const auto& x, const auto& r) { return c.input(x, r); };
  try {
    // One sub-box of R_i: the closed loop is translation-invariant in r (proven by the call).
    const model::NonlinearRegulator reg =
        model::nonlinear_regulator_mode<kStateDim, 2, 2>(f, k, plant_sets, options.fixed_point(), 1);
    const model::RemainderBound& rb = reg.remainder;
    hm.mode = reg.mode;
    for (Eigen::Index a : rb.rows) hm.remainder_rows.push_back(hm.mode.tracked[static_cast<std::size_t>(a)]);
    hm.piece_ends = rb.piece_ends;
    hm.regions = rb.regions;
    hm.remainders = rb.remainders;
    hm.fixed_point = rb.proven;
    hm.translation_invariant = reg.translation_invariant;
    hm.iterations = rb.iterations;
    hm.verified_until = rb.verified_until;
    hm.report = fmt::format("{}: {}.", hm.mode.name, rb.report);
  } catch (const model::PlantError& e) {
    hm.report = fmt::format("{}: NO remainder fixed point: the disturbance bound is not proven ({}).", hm.mode.name, e.what());
  }
  hm.tube = reach::mode_tube(hm.mode, options.tube);  // reach's own tube with the final pieces
  return hm;
}

std::vector<HelicopterMode> build_modes(const Design& design, const RemainderOptions& options,
                                        const PaperSets& sets, const Parameters& params) {
  std::vector<HelicopterMode> out(kAllModes.size());
  tbb::parallel_for(std::size_t{0}, kAllModes.size(),
                    [&](std::size_t i) { out[i] = build_mode(kAllModes[i], design, options, sets, params); });
  return out;
}

}  // namespace switchyard::helicopter
