#include <switchyard/helicopter/paper.hpp>

#include <chrono>
#include <cstdio>
#include <iostream>
#include <set>
#include <sstream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <switchyard/graph/consistent_graph.hpp>
#include <switchyard/graph/execute.hpp>
#include <switchyard/helicopter/library.hpp>

namespace switchyard::helicopter {

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

std::string kind_name(graph::RejectionKind k) { return graph::to_string(k); }

// The paper's reasons for the pairs it does not list (our reading, PAPER-NOTES.md).
std::string paper_reason(int i, int j) {
  if (j == 0 && i != 0) return "into q1: the other modes leave position free";
  if (i == 0 && j == 0) return "R^11 is not a product set";
  if (i == 0 && (j == 2 || j == 3)) return "hover drives the velocity to 0, outside S_3/S_4";
  return "";
}

std::string q(int i) { return fmt::format("q{}", i + 1); }

const graph::Transition* find_transition(const graph::ConsistentGraph& g, int i, int j) {
  return g.transition(static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(j));
}

}  // namespace

std::vector<std::pair<int, int>> paper_transitions() {
  return {{0, 1}, {1, 1}, {1, 2}, {1, 3}, {2, 1}, {2, 2}, {2, 3}, {3, 1}, {3, 2}, {3, 3}};
}

std::vector<SequenceStep> paper_sequence() {
  return {{ModeKind::Hover, Eigen::Vector2d(0.0, 0.0)},
          {ModeKind::Cruise, Eigen::Vector2d(2.0, 0.0)},
          {ModeKind::Ascend, Eigen::Vector2d(3.0, -1.0)}};
}

PaperResults compute_paper_results(const PaperOptions& options) {
  PaperResults res;
  auto note = [&](const std::string& s) {
    if (options.progress) std::fprintf(stderr, "helicopter: %s\n", s.c_str());
  };
  auto t0 = Clock::now();
  note("building the four modes (remainder fixed point)...");
  res.modes = build_modes(options.design, options.remainder);
  res.seconds_modes = since(t0);
  for (const auto& m : res.modes) note(m.report);
  bool all_proven = true;
  for (const auto& m : res.modes) all_proven = all_proven && m.fixed_point;
  if (!all_proven) {
    note("a mode has no proven remainder bound: the graph is not computed");
    return res;
  }
  res.library = helicopter_library(res.modes, options.remainder.tube);

  t0 = Clock::now();
  note("building the consistent graph (N^2 pair analyses)...");
  res.built = graph::build_graph(res.library);
  res.seconds_graph = since(t0);

  const graph::ConsistentGraph& g = res.built.graph;
  std::vector<Box> refs;
  for (const auto& m : res.library.modes) refs.push_back(m.references);
  graph::Planner planner(g, refs);
  graph::PlanRequest req;
  req.from = static_cast<std::uint32_t>(res.library.index_of("hover"));
  req.to = static_cast<std::uint32_t>(res.library.index_of("ascend"));
  req.cost = graph::Cost::Switches;
  res.plan = planner.plan(req);

  // The paper's references against the computed sets.
  const auto seq = paper_sequence();
  res.paper_references_accepted = true;
  auto check = [&](int i, int j, bool from_side, const Eigen::VectorXd& r, const std::string& label) {
    const graph::Transition* t = find_transition(g, i, j);
    if (!t) {
      res.reference_checks.push_back(fmt::format("{}: ({}, {}) is not a transition", label, q(i), q(j)));
      res.paper_references_accepted = false;
      return;
    }
    const Box& b = from_side ? t->from_refs : t->to_refs;
    const bool in = graph::box_contains(b, r);
    res.reference_checks.push_back(fmt::format("{} = {} {} R_{}^{}{} = {}", label, graph::format_vector(r),
                                               in ? "∈" : "∉", from_side ? i + 1 : j + 1, i + 1, j + 1,
                                               graph::format_box(b)));
    res.paper_references_accepted = res.paper_references_accepted && in;
  };
  check(0, 1, true, seq[0].reference, "r_1");
  check(0, 1, false, seq[1].reference, "r_2");
  check(1, 2, true, seq[1].reference, "r_2");
  check(1, 2, false, seq[2].reference, "r_3");

  t0 = Clock::now();
  note("simulating Section 5 on the nonlinear plant...");
  const Eigen::VectorXd x0 = paper_initial_state();
  NonlinearOptions nl;
  res.run_first_entry = simulate_sequence(res.modes, seq, x0, nl);
  const graph::Transition* t12 = find_transition(g, 0, 1);
  const graph::Transition* t23 = find_transition(g, 1, 2);
  if (t12 && t23) {
    res.dwell = {t12->entry_upper, t23->entry_upper};
    NonlinearOptions dw = nl;
    dw.rule = SwitchRule::Dwell;
    dw.dwell = res.dwell;
    res.run_dwell = simulate_sequence(res.modes, seq, x0, dw);
  }
  res.seconds_simulation = since(t0);

  if (options.monte_carlo_runs > 0) {
    t0 = Clock::now();
    note(fmt::format("Monte Carlo: {} runs of q1 -> q2 -> q3 on the nonlinear plant...", options.monte_carlo_runs));
    MonteCarloOptions mc;
    mc.runs = options.monte_carlo_runs;
    mc.seed = options.seed;
    res.monte_carlo = monte_carlo(res.modes, seq, mc);
    res.seconds_monte_carlo = since(t0);
  }
  return res;
}

namespace {

struct PairRow {
  int i, j;
  bool paper;
  bool computed;
  std::string detail;
};

std::vector<PairRow> pair_rows(const PaperResults& r) {
  std::set<std::pair<int, int>> paper;
  for (const auto& p : paper_transitions()) paper.insert(p);
  std::vector<PairRow> rows;
  const graph::ConsistentGraph& g = r.built.graph;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) {
      PairRow row{i, j, paper.count({i, j}) > 0, false, ""};
      if (const graph::Transition* t = find_transition(g, i, j)) {
        row.computed = true;
        row.detail = fmt::format("R_{0}^{0}{1} = {2}, R_{1}^{0}{1} = {3}, entry in [{4:.2f}, {5:.2f}] s", i + 1, j + 1,
                                 graph::format_box(t->from_refs), graph::format_box(t->to_refs), t->entry_lower,
                                 t->entry_upper);
      } else if (const graph::Rejection* rej = g.rejection(static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(j))) {
        row.detail = kind_name(rej->kind) + ": " + rej->reason;
      }
      rows.push_back(row);
    }
  return rows;
}

std::string mode_list(const PaperResults& r, const graph::Plan& p) {
  std::string s;
  for (std::size_t k = 0; k < p.steps.size(); ++k) {
    if (k) s += " -> ";
    s += r.library.modes[p.steps[k].mode].name;
  }
  return s;
}

std::string label_list(const graph::Plan& p) {
  std::string s;
  for (std::size_t k = 0; k < p.steps.size(); ++k) {
    if (k) s += " -> ";
    s += q(static_cast<int>(p.steps[k].mode));
  }
  return s;
}

std::string fmt_time(const NonlinearRun& run, std::size_t k) {
  if (k < run.result.switch_times.size()) return fmt::format("{:.2f}", run.result.switch_times[k]);
  return "none (" + run.result.message + ")";
}

}  // namespace

std::string paper_report(const PaperResults& r) {
  std::ostringstream o;
  o << "== switchyard: the helicopter of Koo, Pappas, Sastry (HSCC 2001), Section 5 ==\n\n";
  o << "Modes (closed loop linearised about each equilibrium; sound remainder bound):\n";
  for (const auto& m : r.modes) {
    double w = 0;
    for (const auto& wi : m.remainders)
      for (Eigen::Index k = 0; k < wi.size(); ++k) w = std::max({w, -wi(k).lower(), wi(k).upper()});
    o << fmt::format("  {:<8} {}  fixed point: {} ({} iterations), max |w| = {:.3g}, proven on [0, {:.1f}] s\n",
                     m.mode.name, mode_label(m.kind), m.fixed_point ? "yes" : "NO", m.iterations, w, m.verified_until);
  }
  if (r.library.modes.empty()) return o.str();
  o << "\nTransitions (Algorithm 1)      paper   computed  match  detail\n";
  int mismatches = 0;
  for (const auto& row : pair_rows(r)) {
    const bool match = row.paper == row.computed;
    if (!match) ++mismatches;
    std::string pr = row.paper ? "yes" : "no";
    o << fmt::format("  ({}, {}) {:<8} -> {:<8}  {:<6}  {:<8}  {:<5}  {}\n", q(row.i), q(row.j),
                     r.library.modes[static_cast<std::size_t>(row.i)].name,
                     r.library.modes[static_cast<std::size_t>(row.j)].name, pr, row.computed ? "yes" : "no",
                     match ? "yes" : "NO", row.detail);
    if (!row.paper) o << fmt::format("{:42}paper's reason: {}\n", "", paper_reason(row.i, row.j));
  }
  o << fmt::format("  {} of 16 pairs match the paper; {} consistent transitions computed (paper: 10)\n",
                   16 - mismatches, r.built.graph.transitions.size());
  o << fmt::format("\nSubmode graph: {} submodes, {} transitions, {} links\n", r.built.graph.submode_count(),
                   r.built.graph.transitions.size(), r.built.graph.link_count());
  o << "\nHigh-altitude takeoff q1 -> q3 (fewest switches)\n";
  if (r.plan.plan) {
    const graph::Plan& p = *r.plan.plan;
    o << fmt::format("  sequence   paper: q1 -> q2 -> q3    computed: {} ({})\n", label_list(p), mode_list(r, p));
    std::string subs;
    for (std::size_t k = 0; k < p.submodes.size(); ++k) {
      if (k) subs.push_back(' ');
      subs.append(r.built.graph.submode_name(p.submodes[k]));
    }
    o << fmt::format("  submodes   paper: q1^12 q2^12 q2^23 q3^23   computed: {}\n", subs);
    for (std::size_t k = 0; k < p.steps.size(); ++k)
      o << fmt::format("  plan's r_{} = {} (allowed {})\n", k + 1, graph::format_vector(p.steps[k].reference),
                       graph::format_box(p.steps[k].allowed));
  } else {
    o << "  no plan: " << r.plan.message << "\n";
  }
  o << "  paper's references: " << (r.paper_references_accepted ? "accepted" : "NOT accepted") << "\n";
  for (const auto& c : r.reference_checks) o << "    " << c << "\n";
  o << "\nSimulation of Section 5 on the nonlinear plant (x0 = [-2, -0.2, 1, 0.5], x_in(0) = trim)\n";
  o << "  switch      paper   first entry   dwell t* (tube's guaranteed entry)\n";
  o << fmt::format("  q1 -> q2    {:>5.1f}   {:<12}  {}\n", kPaperSwitchTime12, fmt_time(r.run_first_entry, 0),
                   r.dwell.empty() ? "-" : fmt_time(r.run_dwell, 0));
  o << fmt::format("  q2 -> q3    {:>5.1f}   {:<12}  {}\n", kPaperSwitchTime23, fmt_time(r.run_first_entry, 1),
                   r.dwell.empty() ? "-" : fmt_time(r.run_dwell, 1));
  o << fmt::format("  reached q3 without constraint violation: first entry {}, dwell {}\n",
                   r.run_first_entry.reached_last ? "yes" : "NO", r.run_dwell.reached_last ? "yes" : "NO");
  if (r.monte_carlo) {
    const MonteCarloTally& t = *r.monte_carlo;
    o << fmt::format("\nMonte Carlo over S_1(r_1) x S_in (boundary included: {} samples touch it)\n", t.on_boundary);
    o << fmt::format("  runs {}, reached q3 {}, constraint violations {}, stuck {}\n", t.runs, t.reached, t.violations,
                     t.stuck);
    for (std::size_t s = 0; s < t.switch_min.size(); ++s)
      o << fmt::format("  switch {}: t in [{:.2f}, {:.2f}] s\n", s + 1, t.switch_min[s], t.switch_max[s]);
    if (!t.first_failure.empty()) o << "  first failure: " << t.first_failure << "\n";
  }
  o << fmt::format("\nTimings: modes {:.1f} s, graph {:.1f} s, simulation {:.1f} s, Monte Carlo {:.1f} s\n",
                   r.seconds_modes, r.seconds_graph, r.seconds_simulation, r.seconds_monte_carlo);
  return o.str();
}

std::string paper_json(const PaperResults& r) {
  using nlohmann::json;
  json j;
  j["paper"] = "Koo, Pappas, Sastry, Mode Switching Synthesis for Reachability Specifications, HSCC 2001";
  json modes = json::array();
  for (const auto& m : r.modes) {
    json jm;
    jm["name"] = m.mode.name;
    jm["label"] = mode_label(m.kind);
    jm["fixed_point"] = m.fixed_point;
    jm["iterations"] = m.iterations;
    jm["verified_until"] = m.verified_until;
    jm["report"] = m.report;
    json K = json::array();
    for (Eigen::Index i = 0; i < 2; ++i) {
      json row = json::array();
      for (Eigen::Index c = 0; c < kStateDim; ++c) row.push_back(m.controller.K(i, c));
      K.push_back(row);
    }
    jm["K"] = K;
    json pieces = json::array();
    for (std::size_t p = 0; p < m.remainders.size(); ++p) {
      json w = json::array();
      for (Eigen::Index k = 0; k < m.remainders[p].size(); ++k)
        w.push_back({m.remainders[p](k).lower(), m.remainders[p](k).upper()});
      pieces.push_back({{"until", std::isfinite(m.piece_ends[p]) ? json(m.piece_ends[p]) : json("inf")}, {"w", w}});
    }
    jm["remainder_rows"] = m.remainder_rows;
    jm["disturbance"] = pieces;
    modes.push_back(jm);
  }
  j["modes"] = modes;
  if (!r.library.modes.empty()) {
    json pairs = json::array();
    for (const auto& row : pair_rows(r))
      pairs.push_back({{"from", q(row.i)}, {"to", q(row.j)}, {"paper", row.paper}, {"computed", row.computed},
                       {"match", row.paper == row.computed}, {"detail", row.detail},
                       {"paper_reason", row.paper ? "" : paper_reason(row.i, row.j)}});
    j["pairs"] = pairs;
    j["submodes"] = r.built.graph.submode_count();
    j["links"] = r.built.graph.link_count();
    if (r.plan.plan) {
      json steps = json::array();
      for (const auto& s : r.plan.plan->steps)
        steps.push_back({{"mode", r.library.modes[s.mode].name},
                         {"reference", std::vector<double>(s.reference.data(), s.reference.data() + s.reference.size())},
                         {"allowed", graph::format_box(s.allowed)}});
      json subs = json::array();
      for (auto s : r.plan.plan->submodes) subs.push_back(r.built.graph.submode_name(s));
      j["plan"] = {{"paper", "q1 -> q2 -> q3"}, {"computed", label_list(*r.plan.plan)}, {"steps", steps}, {"submodes", subs}};
    } else {
      j["plan"] = {{"paper", "q1 -> q2 -> q3"}, {"computed", nullptr}, {"message", r.plan.message}};
    }
    j["paper_references"] = {{"accepted", r.paper_references_accepted}, {"checks", r.reference_checks}};
    auto times = [](const NonlinearRun& run) { return run.result.switch_times; };
    j["simulation"] = {{"x0", {-2.0, -0.2, 1.0, 0.5}},
                       {"paper_switch_times", {kPaperSwitchTime12, kPaperSwitchTime23}},
                       {"first_entry_switch_times", times(r.run_first_entry)},
                       {"first_entry_reached_q3", r.run_first_entry.reached_last},
                       {"dwell", r.dwell},
                       {"dwell_switch_times", times(r.run_dwell)},
                       {"dwell_reached_q3", r.run_dwell.reached_last}};
  }
  if (r.monte_carlo) {
    const auto& t = *r.monte_carlo;
    j["monte_carlo"] = {{"runs", t.runs},           {"reached", t.reached}, {"violations", t.violations},
                        {"stuck", t.stuck},         {"on_boundary", t.on_boundary},
                        {"switch_min", t.switch_min}, {"switch_max", t.switch_max}};
  }
  return j.dump(2);
}

int run_paper(const std::filesystem::path& out_dir) { return run_paper(out_dir, PaperOptions{}); }

bool matches_paper(const PaperResults& r) {
  bool ok = !r.library.modes.empty() && r.paper_references_accepted && r.plan.plan.has_value();
  if (ok) {
    for (const auto& row : pair_rows(r)) ok = ok && row.paper == row.computed;
    ok = ok && label_list(*r.plan.plan) == "q1 -> q2 -> q3";
    ok = ok && r.run_first_entry.reached_last;
    if (r.monte_carlo) ok = ok && r.monte_carlo->reached == r.monte_carlo->runs;
  }
  return ok;
}

int run_paper(const std::filesystem::path& out_dir, const PaperOptions& options) {
  const PaperResults r = compute_paper_results(options);
  std::cout << paper_report(r) << std::flush;
  std::filesystem::create_directories(out_dir);
  graph::write_file_atomically(out_dir / "paper-results.json", paper_json(r));
  return matches_paper(r) ? 0 : 1;
}

}  // namespace switchyard::helicopter
