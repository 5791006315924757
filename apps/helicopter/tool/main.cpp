// switchyard_helicopter_tool: the helicopter example without the full CLI.
//   write-library [PATH]     rebuild the modes and write the mode library (default: the
//                            checked-in apps/helicopter/helicopter.toml)
//   modes                    print gains, poles and the remainder bounds of the four modes
//   paper [OUT_DIR] [RUNS]   run_paper (default figures/, 10000 Monte Carlo runs)
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include <fmt/format.h>

#include <switchyard/helicopter/library.hpp>
#include <switchyard/helicopter/paper.hpp>
#include <switchyard/sets.hpp>

using namespace switchyard::helicopter;

int main(int argc, char** argv) {
  try {
    const std::string cmd = argc > 1 ? argv[1] : "";
    if (cmd == "write-library") {
      const std::filesystem::path path = argc > 2 ? std::filesystem::path(argv[2]) : default_library_path();
      const auto modes = write_helicopter_library(path);
      for (const auto& m : modes) fmt::print("{}\n", m.report);
      fmt::print("wrote {}\n", path.string());
      return 0;
    }
    if (cmd == "modes") {
      const auto modes = build_modes();
      for (const auto& m : modes) {
        fmt::print("{} ({}):\n  K (rows u_T = dT/dt, u_a = da/dt; columns p_x v_x p_z v_z theta theta_dot T a):\n",
                   m.mode.name, mode_label(m.kind));
        for (int i = 0; i < 2; ++i) {
          fmt::print("   ");
          for (int j = 0; j < 8; ++j) fmt::print(" {:10.4f}", m.controller.K(i, j));
          fmt::print("\n");
        }
        fmt::print("  {}\n  remainder per piece (rows v_x, v_z, theta_ddot):\n", m.report);
        for (std::size_t p = 0; p < m.remainders.size(); ++p) {
          if (p > 6 && p % 6 != 0 && p + 1 != m.remainders.size()) continue;
          fmt::print("    t < {:>6.4g}: ", m.piece_ends[p]);
          for (Eigen::Index k = 0; k < m.remainders[p].size(); ++k)
            fmt::print(" [{:.3g}, {:.3g}]", m.remainders[p](k).lower(), m.remainders[p](k).upper());
          fmt::print("\n");
        }
      }
      return 0;
    }
    if (cmd == "regions") {  // regions MODE_INDEX STEP ITERATIONS: the Ω_k the fixed point reached
      RemainderOptions o;
      const int which = argc > 2 ? std::atoi(argv[2]) : 0;
      if (argc > 3) o.tube.step = std::atof(argv[3]);
      if (argc > 4) o.max_iterations = std::atoi(argv[4]);
      Design d;
      if (argc > 5) d.hover_omega = std::atof(argv[5]);
      if (argc > 6) d.hover_zeta = std::atof(argv[6]);
      if (argc > 7) d.velocity_rate = std::atof(argv[7]);
      const HelicopterMode m = build_mode(kAllModes[static_cast<std::size_t>(which)], d, o);
      fmt::print("{}\n", m.report);
      for (std::size_t k : {10u, 100u, 200u, 500u, 1000u, 2000u}) {
        if (k >= m.tube.size()) break;
        const switchyard::Box vb = switchyard::interval_hull(m.tube.disturbance_set(k));
        fmt::print("  reach's V(t = {:.2f}) radius:", m.tube.times[k]);
        for (Eigen::Index i = 0; i < vb.dim(); ++i) fmt::print(" {:.3g}", std::max(-vb.lower()(i), vb.upper()(i)));
        fmt::print("\n");
      }
      for (std::size_t p = 0; p < m.regions.size(); p += 4) {
        fmt::print("  t < {:>6.3g}: ", m.piece_ends[p]);
        for (Eigen::Index k = 0; k < m.regions[p].size(); ++k) fmt::print(" {:.3g}", m.regions[p](k).upper());
        fmt::print("\n");
      }
      return 0;
    }
    if (cmd == "paper") {
      PaperOptions o;
      if (argc > 3) o.monte_carlo_runs = static_cast<std::size_t>(std::strtoull(argv[3], nullptr, 10));
      return run_paper(argc > 2 ? std::filesystem::path(argv[2]) : std::filesystem::path("figures"), o);
    }
    std::fprintf(stderr, "usage: switchyard_helicopter_tool write-library [PATH] | modes | paper [OUT_DIR] [RUNS]\n");
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "switchyard_helicopter_tool: %s\n", e.what());
    return 1;
  }
}
