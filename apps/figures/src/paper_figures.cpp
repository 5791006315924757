#include <switchyard/figures/paper_figures.hpp>

#include <exception>
#include <functional>
#include <iostream>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>

#include <switchyard/figures/paper_data.hpp>
#include <switchyard/graph/library.hpp>
#include <switchyard/render/output.hpp>

namespace switchyard::figures {

namespace {

struct Entry {
  FigureInfo info;
  std::function<render::Figure(const PaperData&)> build;
};

std::vector<Entry> entries() {
  return {
      {{"1", "fig1_consistent_switching",
        "The consistent mode switching condition (Definition 3) on a computed tube: S_i = S_1(r_1) (hover, "
        "r_1 = [0, 0]) is not inside S_j = S_2(r_2) at t = 0 (|v_x| reaches 4 > 3.5); the reach tube of q_1 "
        "(grey outlines at sample times) must end inside S_2(r_2): the filled set is the tube at reach's t* when "
        "the switch is proven, else at the first sample inside S_2 (all 8 coordinates), else at 20 s marked "
        "'not inside'. Thin grey curves: nonlinear hover trajectories from the boundary of S_1. Projection on "
        "(p_x, v_x)."},
       figure1},
      {{"2, 6", "fig6_consistent_graph",
        "The consistent control mode graph with submodes, built by Algorithm 1 from the 16 computed pair "
        "analyses: boxes are the modes q1..q4 (hover, cruise, ascend, descend), nodes the submodes q_i^{ij} "
        "(leaving i towards j) and q_j^{ij} (entered from i; a self-transition's entry copy is primed), solid "
        "arrows the transitions, dashed arrows the submode links (R_j^{ij} \u2229 R_j^{jk} \u2260 \u2205)."},
       figure6},
      {{"3", "fig3_feasible_trajectories",
        "Feasible trajectories through three modes, q1 -> q2 -> q3, on the nonlinear plant, projected on the "
        "velocity plane (v_x, v_z): the paper's initial state and more initial states of S_1(r_1) x S_in, "
        "each switching at the first time it is inside the next initial set (squares: q1 -> q2, triangles: "
        "q2 -> q3). S_1(r_1)'s projection is the box [-4, 4]^2 (a product of two discs); crosses mark r_2, r_3."},
       figure3},
      {{"4 (a, b)", "fig4_initial_sets",
        "Projections of the initial sets S_1(r_1) (r_1 = 0), S_2, S_3, S_4 on (a) the (p_x, v_x) plane and "
        "(b) the (p_z, v_z) plane (z down, as in the paper). S_2..S_4 leave positions free: they are clipped to "
        "the view, marked with arrows and '(unbounded)'. S_3 and S_4 coincide on the p_x plane."},
       figure4},
      {{"5 (a)", "fig5a_reach_hover_cruise",
        "Reachability for (q1, q2) with r_1 = [0, 0], r_2 = [2, 0]: left, the tube of q1 on the (p_x, v_x) "
        "plane at several times; right, the tube's v_x extent over time (sound over every time step) against "
        "the v_x band of S_2, the dotted line at the entry time (as for Fig. 1)."},
       figure5a},
      {{"5 (b)", "fig5b_reach_cruise_ascend",
        "Reachability for (q2, q3) with r_2 = [2, 0], r_3 = [3, -1]. In cruise p_x is free (not tracked), so "
        "on the (p_x, v_x) plane the tube is a band over every p_x: left, S_2, S_3 and the tube's v_x band at "
        "t*; middle and right, the tube's v_x and v_z extents over time entering S_3's bands."},
       figure5b},
      {{"7", "fig7_views",
        "The takeoff q1 -> q2 -> q3 simulated on the nonlinear plant from the paper's initial state, as a 3-D "
        "trajectory (p_x, altitude -p_z, v_x) from three view angles, with the initial sets of the next modes "
        "S_2(r_2) and S_3(r_3) (slabs in v_x, free in position, clipped to the scene) and the switch points."},
       figure7_views},
      {{"7 (time series)", "fig7_time_series",
        "The same simulation over time: positions (p_x, altitude -p_z), velocities, pitch, thrust deviation "
        "T_M - mg, rotor tilt a_M, and the active mode; dotted lines mark the switches."},
       figure7_time_series},
  };
}

}  // namespace

std::vector<FigureInfo> paper_figure_list() {
  std::vector<FigureInfo> out;
  for (const Entry& e : entries()) out.push_back(e.info);
  return out;
}

std::string readme_text(const PaperData& d) {
  std::ostringstream o;
  o << "# The paper's figures, regenerated\n\n"
       "Every figure of Koo, Pappas and Sastry, *Mode Switching Synthesis for Reachability Specifications* "
       "(HSCC 2001), recomputed from the helicopter example (`apps/helicopter`): the four modes with their "
       "sound remainder bounds and reach tubes (`switchyard::reach`), the consistent graph (Algorithm 1, "
       "`switchyard::graph`) and the nonlinear simulation, drawn with `switchyard::render`. Nothing is drawn "
       "by hand: every set is an exact projection of a computed set, every curve a computed trajectory.\n\n"
       "Each figure is written as PNG (144 dpi), SVG and PDF, byte for byte deterministic.\n\n"
       "Made by\n\n"
       "    ./run.sh paper                                 # switchyard paper --out figures\n"
       "    build/apps/figures/switchyard_figures_tool figures   # the figures alone\n\n"
       "Conventions: z points down, as in the paper (`p_z`, `\\dot p_z`); where a figure plots the altitude "
       "it is `-p_z` and says so. Velocities v_x, v_z are the paper's \\dot p_x, \\dot p_z. References: "
       << fmt::format("r_1 = [{:g}, {:g}], r_2 = [{:g}, {:g}], r_3 = [{:g}, {:g}]", d.r1(0), d.r1(1), d.r2(0), d.r2(1),
                      d.r3(0), d.r3(1))
       << " (Section 5).\n\n";
  o << "## Computed numbers quoted in the figures\n\n";
  for (const auto& m : d.modes) {
    o << fmt::format("- mode {}: remainder fixed point {}, tube on [0, {:.2f}] s ({} samples{}). {}\n", m.mode.name,
                     m.fixed_point ? "proven" : "NOT proven", m.tube.times.empty() ? 0.0 : m.tube.times.back(),
                     m.tube.size(), m.tube.converged ? ", converged" : "", m.report);
  }
  auto verdict = [](const reach::ConsistencyResult& c) {
    switch (c.verdict) {
      case reach::Consistency::Consistent: return fmt::format("consistent, entry in [{:.2f}, {:.2f}] s", c.entry_lower, c.entry_upper);
      case reach::Consistency::NotConsistent:
      case reach::Consistency::Unknown: return fmt::format("{}: {}", reach::to_string(c.verdict), c.reason);
    }
    return std::string("?");
  };
  auto inside = [](const std::optional<std::size_t>& k, const reach::ModeTube& tube) {
    return k ? fmt::format("the drawn tube is inside the next initial set from t = {:.2f} s", tube.times[*k])
             : std::string("the drawn tube never lies inside the next initial set");
  };
  o << "- (q1, q2) for (r_1, r_2): reach says " << verdict(d.c12) << "; " << inside(d.inside12, d.modes[0].tube) << "\n";
  o << "- (q2, q3) for (r_2, r_3): reach says " << verdict(d.c23) << "; " << inside(d.inside23, d.modes[1].tube) << "\n";
  if (!d.linearised.empty()) {
    o << "- **Not yet sound for the nonlinear plant**: the remainder fixed point of ";
    for (std::size_t i = 0; i < d.linearised.size(); ++i) o << (i ? ", " : "") << d.linearised[i];
    o << " is not proven, so the tubes drawn (and the graph) are those of the linearised closed loop "
         "without the remainder. The figures regenerate with the sound tubes once the fixed point holds.\n";
  }
  if (d.graph) {
    o << fmt::format("- consistent graph: {} transitions (", d.graph->transitions.size());
    for (std::size_t t = 0; t < d.graph->transitions.size(); ++t)
      o << (t ? ", " : "") << fmt::format("(q{}, q{})", d.graph->transitions[t].from + 1, d.graph->transitions[t].to + 1);
    o << fmt::format("), {} submodes, {} submode links", d.graph->submode_count(), d.graph->link_count());
    if (d.graph_linearised)
      o << fmt::format(". **This is the graph of the linearised modes** (no remainder): with the sound tubes the "
                       "analysis proved {} transitions (every pair Unknown or rejected), so Fig. 6 shows the "
                       "linearised graph and says so in its title",
                       d.sound_transitions);
    o << "\n";
    for (const auto& rj : d.graph->rejected)
      o << fmt::format("  - (q{}, q{}) not a transition: {}\n", rj.from + 1, rj.to + 1, rj.reason.substr(0, 300));
  }
  const auto& res = d.run.result;
  o << "- simulation from the paper's initial state: switches at t = ";
  for (std::size_t k = 0; k < res.switch_times.size(); ++k) o << (k ? ", " : "") << fmt::format("{:.2f} s", res.switch_times[k]);
  if (res.switch_times.empty()) o << "(none)";
  o << " (the paper: 20 s and 45 s); " << (d.run.reached_last ? "reached q3 without constraint violation" : "did NOT reach q3: " + res.message)
    << ".\n";
  std::size_t fan_ok = 0;
  for (const auto& f : d.fan) fan_ok += f.reached_last ? 1 : 0;
  o << fmt::format("- Fig. 3: {} of {} more runs from S_1(r_1) x S_in reached q3.\n\n", fan_ok, d.fan.size());
  o << "## Figures\n\n| paper | files | what it shows |\n| --- | --- | --- |\n";
  for (const Entry& e : entries()) {
    o << fmt::format("| Fig. {} | `{}.png`, `.svg`, `.pdf` | {} |\n", e.info.paper_figure, e.info.stem, e.info.caption);
  }
  if (!res.switch_times.empty() && res.switch_times[0] == 0.0)
    o << "\nThe first switch happens at t = 0: the rule is 'switch at the first time x(t) is inside the next "
         "initial set' (issue 5, Fig. 7's caption), and the paper's x(0) (|v_x|, |v_z| < 3.5, x_in(0) at trim) is "
         "already inside S_2(r_2). The paper reports t = 20 s and 45 s; `switchyard paper` prints the comparison.\n";
  return o.str();
}

int write_paper_figures(const std::filesystem::path& out_dir) {
  try {
    std::filesystem::create_directories(out_dir);
    const PaperData d = compute_paper_data();
    for (const Entry& e : entries()) {
      const render::Figure fig = e.build(d);
      for (const char* ext : {".png", ".svg", ".pdf"}) {
        const std::filesystem::path p = out_dir / (e.info.stem + ext);
        render::save(fig, p);
        std::cout << fmt::format("wrote {} ({} bytes)\n", p.string(), std::filesystem::file_size(p));
      }
    }
    const std::filesystem::path readme = out_dir / "README.md";
    graph::write_file_atomically(readme, readme_text(d));
    std::cout << fmt::format("wrote {}\n", readme.string());
  } catch (const std::exception& ex) {
    std::cerr << "write_paper_figures: " << ex.what() << "\n";
    return 1;
  }
  return 0;
}

}  // namespace switchyard::figures
