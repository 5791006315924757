// switchyard_car_tool: the car example (docs/modelling.md, "A worked example: a car").
//   modes                    design, linearise and bound the modes; print gains and remainders
//   write-library [PATH]     the same, and save the mode library (default apps/car/car.toml)
//   monte-carlo LIB FROM TO V_REF Y_REF [RUNS] [SEED]
//                            plan FROM -> TO on LIB's graph (FROM's reference fixed), then run
//                            the plan on the nonlinear plant from random states of S_FROM(r)
//                            under random disturbances; prints the tally, exit 1 on a failure
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include <fmt/format.h>

#include <switchyard/car/modes.hpp>
#include <switchyard/car/monte_carlo.hpp>

using namespace switchyard;
using namespace switchyard::car;

namespace {

void print_mode(const CarMode& m) {
  fmt::print("{} (v_ref in [{}, {}], y_ref in [{}, {}]), built in {:.2f} s\n", m.spec.name, m.spec.speed_lower, m.spec.speed_upper,
             m.spec.lane_lower, m.spec.lane_upper, m.seconds);
  fmt::print("  LQR gain K (rows a, kappa; columns e_v, e_y, psi), CARE residual {:.2g}:\n", m.lqr.relative_residual);
  for (int i = 0; i < 2; ++i) fmt::print("    {:10.5f} {:10.5f} {:10.5f}\n", m.lqr.K(i, 0), m.lqr.K(i, 1), m.lqr.K(i, 2));
  fmt::print("  {}", m.regulator.report);
  const auto& rb = m.regulator.remainder;
  fmt::print("  regions and remainder bounds per piece (remainder rows in tracked order {}):\n", rb.rows.size());
  for (std::size_t q = 0; q < rb.regions.size(); ++q) {
    fmt::print("    t < {:>5.4g}: Omega", rb.piece_ends[q]);
    for (Eigen::Index a = 0; a < rb.regions[q].size(); ++a) fmt::print(" [{:.3g}, {:.3g}]", rb.regions[q](a).lower(), rb.regions[q](a).upper());
    fmt::print("  g");
    for (Eigen::Index a = 0; a < rb.remainders[q].size(); ++a)
      fmt::print(" [{:.3g}, {:.3g}]", rb.remainders[q](a).lower(), rb.remainders[q](a).upper());
    fmt::print("\n");
  }
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const std::string cmd = argc > 1 ? argv[1] : "";
    if (cmd == "modes" || cmd == "write-library") {
      std::vector<CarMode> modes;
      for (const ModeSpec& s : mode_specs()) {
        modes.push_back(build_mode(s));
        print_mode(modes.back());
        std::fflush(stdout);
      }
      if (cmd == "write-library") {
        const std::filesystem::path path = argc > 2 ? std::filesystem::path(argv[2]) : default_library_path();
        graph::save_library(car_library(modes), path);
        fmt::print("wrote {}\n", path.string());
      }
      return 0;
    }
    if (cmd == "monte-carlo" && argc >= 7) {
      const graph::ModeLibrary lib = graph::load_library(argv[2]);
      MonteCarloOptions o;
      if (argc > 7) o.runs = static_cast<std::size_t>(std::strtoull(argv[7], nullptr, 10));
      if (argc > 8) o.seed = std::strtoull(argv[8], nullptr, 10);
      const PlannedRun plan = plan_between(lib, argv[3], argv[4], Eigen::Vector2d(std::atof(argv[5]), std::atof(argv[6])));
      fmt::print("{}", describe(plan, lib));
      const MonteCarloTally t = monte_carlo(lib, plan, o);
      fmt::print("{}", describe(t));
      return t.reached == t.runs ? 0 : 1;
    }
    std::fprintf(stderr,
                 "usage: switchyard_car_tool modes | write-library [PATH] | monte-carlo LIB FROM TO V_REF Y_REF [RUNS] [SEED]\n");
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "switchyard_car_tool: %s\n", e.what());
    return 1;
  }
}
