// switchyard plot: pictures of any library, drawn by switchyard::render (Cairo) in the paper
// figures' style: the initial sets S_q(r), a mode's tube, a sweep's verdicts, a planned run.

#include "cli.hpp"

#if defined(SWITCHYARD_HAVE_RENDER)
#include <cmath>
#include <limits>
#include <map>
#include <variant>

#include <switchyard/reach/sweep.hpp>
#include <switchyard/reach/tube_at_reference.hpp>
#include <switchyard/render/draw.hpp>
#include <switchyard/render/draw_sets.hpp>
#include <switchyard/render/output.hpp>
#endif

namespace switchyard::cli {

namespace sg = switchyard::graph;
namespace sr = switchyard::reach;

namespace {

struct PlotArgs {
  std::string library, what, mode, from, to, dims;
  std::optional<std::string> out;
  std::vector<double> from_ref, to_ref;
  int grid = 21;
  double extent = 10.0;
  AnalysisFlags analysis;
};

#if defined(SWITCHYARD_HAVE_RENDER)
namespace r = switchyard::render;
using Coords = std::array<Eigen::Index, 2>;

/// A mode or state name as render markup ("_" is literal, not a subscript).
std::string markup(const std::string& name) {
  std::string out;
  for (char c : name) out += c == '_' ? std::string("\\_") : std::string(1, c);
  return out;
}

/// --dims "x,y": two state names or indices (default: the first two states).
Coords state_dims(const sg::ModeLibrary& lib, const std::string& given) {
  const auto n = static_cast<Eigen::Index>(lib.states.size());
  if (given.empty()) {
    if (n < 2) throw ExitWith{kUsage, "--dims: the library has one state; plots need two coordinates"};
    return {0, 1};
  }
  const auto comma = given.find(',');
  if (comma == std::string::npos) throw ExitWith{kUsage, fmt::format("--dims: expected two coordinates \"x,y\", found \"{}\"", given)};
  Coords c{};
  const std::string parts[2] = {given.substr(0, comma), given.substr(comma + 1)};
  for (int k = 0; k < 2; ++k) {
    const auto it = std::find(lib.states.begin(), lib.states.end(), parts[k]);
    if (it != lib.states.end()) {
      c[static_cast<std::size_t>(k)] = it - lib.states.begin();
      continue;
    }
    std::size_t used = 0;
    long v = -1;
    try {
      v = std::stol(parts[k], &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != parts[k].size() || v < 0 || v >= n) {
      throw ExitWith{kUsage, fmt::format("--dims: \"{}\" is neither a state ({}) nor an index in [0, {})", parts[k], fmt::join(lib.states, ", "), n)};
    }
    c[static_cast<std::size_t>(k)] = v;
  }
  if (c[0] == c[1]) throw ExitWith{kUsage, "--dims: expected two different coordinates"};
  return c;
}

/// [lo, hi] of coordinate `k` of a block set.
std::array<double, 2> block_interval(const ProductSet::Block& b, Eigen::Index k) {
  return std::visit(
      [k](const auto& s) -> std::array<double, 2> {
        using T = std::decay_t<decltype(s)>;
        if constexpr (std::is_same_v<T, Box>) {
          return {s.lower()(k), s.upper()(k)};
        } else if constexpr (std::is_same_v<T, Ball>) {
          return {s.center()(k) - s.radius(), s.center()(k) + s.radius()};
        } else if constexpr (std::is_same_v<T, Zonotope>) {
          const Box h = interval_hull(s);
          return {h.lower()(k), h.upper()(k)};
        } else {
          throw std::invalid_argument("plot: an H-polytope block is drawn only with both coordinates in it");
        }
      },
      b);
}

bool is_open(const ProductSet::Block& b) {
  return std::visit([](const auto& s) {
    if constexpr (std::is_same_v<std::decay_t<decltype(s)>, Zonotope>) {
      return false;
    } else {
      return s.boundary() == Boundary::Open;
    }
  }, b);
}

/// The exact projection of a product set (blocks Box, Ball or Zonotope) onto two state
/// coordinates: the block's own projection when both lie in one block, else the product of
/// the two 1-D projections (infinite where a coordinate is free: render clips it to the view
/// and marks the open sides). Open sets are dashed.
void draw_product(r::Axes& ax, const ProductSet& set, Coords c, r::Style style) {
  const ProductSet::Entry* in[2] = {nullptr, nullptr};
  Eigen::Index local[2] = {0, 0};
  for (const auto& e : set.blocks()) {
    for (std::size_t k = 0; k < e.coords.size(); ++k) {
      for (int d = 0; d < 2; ++d) {
        if (e.coords[k] == c[static_cast<std::size_t>(d)]) {
          in[d] = &e;
          local[d] = static_cast<Eigen::Index>(k);
        }
      }
    }
  }
  bool open = false;
  for (const auto* e : in) open = open || (e != nullptr && is_open(e->set));
  if (open) style.dash = r::Dash::Dashed;
  if (in[0] != nullptr && in[0] == in[1]) {
    const r::Coords2 lc{local[0], local[1]};
    std::visit([&](const auto& s) {
      if constexpr (std::is_same_v<std::decay_t<decltype(s)>, HPolytope>) {
        throw std::invalid_argument("plot: H-polytope blocks are not drawn");
      } else {
        r::draw_set(ax, s, style, lc);
      }
    }, in[0]->set);
    return;
  }
  const double inf = std::numeric_limits<double>::infinity();
  Eigen::Vector2d lo(-inf, -inf), hi(inf, inf);
  for (int d = 0; d < 2; ++d) {
    if (in[d] == nullptr) continue;
    const auto iv = block_interval(in[d]->set, local[d]);
    lo(d) = iv[0];
    hi(d) = iv[1];
  }
  r::draw_box(ax, lo, hi, style);
}

/// S_q(r) = initial ⊕ {initial_shift r}.
ProductSet initial_set(const sr::SetpointMode& m, const Eigen::VectorXd& ref) {
  const Eigen::VectorXd shift = m.initial_shift * ref;
  ProductSet out(m.state_dim());
  for (const auto& b : m.initial_base.blocks()) {
    Eigen::VectorXd t(static_cast<Eigen::Index>(b.coords.size()));
    for (std::size_t k = 0; k < b.coords.size(); ++k) t(static_cast<Eigen::Index>(k)) = shift(b.coords[k]);
    out.add(b.coords, std::visit([&](const auto& s) -> ProductSet::Block { return translate(s, t); }, b.set));
  }
  return out;
}

/// The reference of a mode: the given one (checked) or a finite point of R_q.
Eigen::VectorXd reference(const sr::SetpointMode& m, const std::vector<double>& given, const char* flag) {
  if (given.empty()) return sg::choose_reference(m.references);
  const Eigen::VectorXd ref = *as_vector(given);
  if (ref.size() != m.reference_dim()) {
    throw ExitWith{kUsage, fmt::format("{}: mode {} has {} reference components, {} given", flag, m.name, m.reference_dim(), ref.size())};
  }
  if (!sg::box_contains(m.references, ref)) {
    throw ExitWith{kBadReference, fmt::format("{}: {} is not in R_{} = {}", flag, sg::format_vector(ref), m.name, sg::format_box(m.references))};
  }
  return ref;
}

const sr::SetpointMode& mode_named(const sg::ModeLibrary& lib, const std::string& name, const char* flag) {
  if (name.empty()) throw ExitWith{kUsage, fmt::format("{} is required for this plot", flag)};
  return lib.modes[mode_index(lib, name, flag)];
}

r::Figure sets_figure(const sg::ModeLibrary& lib, const PlotArgs& a, Coords c) {
  r::Figure fig = r::make_figure(1, 1, 420, 330);
  r::Axes& ax = fig.at(0, 0);
  ax.title = a.mode.empty() ? "initial sets S_q(r)" : "initial set of " + markup(a.mode);
  ax.xlabel = markup(lib.states[static_cast<std::size_t>(c[0])]);
  ax.ylabel = markup(lib.states[static_cast<std::size_t>(c[1])]);
  int k = 0;
  for (const auto& m : lib.modes) {
    if (!a.mode.empty() && m.name != a.mode) continue;
    const Eigen::VectorXd ref = reference(m, a.mode.empty() ? std::vector<double>{} : a.from_ref, "--from-ref");
    draw_product(ax, initial_set(m, ref), c, r::set_style(k++, "S_{" + markup(m.name) + "}(" + sg::format_vector(ref) + ")"));
  }
  if (k == 0) mode_named(lib, a.mode, "--mode");  // an unknown name: the usage error
  return fig;
}

/// The tracked position of state coordinate `s` in `m`, or a usage error (the tube does not
/// bound a free coordinate).
Eigen::Index tracked_position(const sr::SetpointMode& m, const sg::ModeLibrary& lib, Eigen::Index s) {
  for (std::size_t k = 0; k < m.tracked.size(); ++k)
    if (m.tracked[k] == s) return static_cast<Eigen::Index>(k);
  throw ExitWith{kUsage, fmt::format("--dims: {} is free in mode {}: its tube does not bound it", lib.states[static_cast<std::size_t>(s)], m.name)};
}

r::Figure tube_figure(const sg::ModeLibrary& lib, const PlotArgs& a, Coords c) {
  const sr::SetpointMode& m = mode_named(lib, a.mode, "--mode");
  const Coords tc{tracked_position(m, lib, c[0]), tracked_position(m, lib, c[1])};
  const Eigen::VectorXd ref = reference(m, a.from_ref, "--from-ref");
  const sr::ModeTube tube = sr::mode_tube(m, a.analysis.options(lib).tube);
  r::Figure fig = r::make_figure(1, 1, 420, 330);
  r::Axes& ax = fig.at(0, 0);
  ax.title = fmt::format("tube of {} for r = {} (to t = {:.3g} s)", markup(m.name), sg::format_vector(ref), tube.times.back());
  ax.xlabel = markup(lib.states[static_cast<std::size_t>(c[0])]);
  ax.ylabel = markup(lib.states[static_cast<std::size_t>(c[1])]);
  // The union of the segment enclosures in one light colour, then S_q(r) on top.
  r::Style seg = r::set_style(0);
  seg.fill = r::lighten(seg.line, 0.7);
  seg.line = r::transparent;
  for (std::size_t k = 0; k + 1 < tube.size(); ++k) {
    r::Style s = seg;
    if (k == 0) s.label = "tube (every segment)";
    r::draw_set(ax, sr::segment_set_at(tube, k, ref), s, {tc[0], tc[1]});
  }
  draw_product(ax, initial_set(m, ref), c, r::with_label(r::set_style(1), "S_{" + markup(m.name) + "}(r)"));
  // Where the states are over three later segments (darker shades as time goes on).
  int shade = 0;
  for (double t : {1.0, 2.0, 4.0}) {
    const auto k = static_cast<std::size_t>(std::floor(t / tube.options.step));
    if (k + 1 >= tube.size()) break;
    r::Style s = r::set_style(2 + shade++, fmt::format("over [{:g}, {:g}] s", tube.times[k], tube.times[k + 1]));
    s.fill = r::with_alpha(s.line, 0.6);
    r::draw_set(ax, sr::segment_set_at(tube, k, ref), s, {tc[0], tc[1]});
  }
  return fig;
}

r::Figure sweep_figure(const sg::ModeLibrary& lib, const PlotArgs& a) {
  const sr::SetpointMode& mi = mode_named(lib, a.from, "--from");
  const sr::SetpointMode& mj = mode_named(lib, a.to, "--to");
  const Eigen::Index d = mi.reference_dim() + mj.reference_dim();
  if (std::pow(static_cast<double>(a.grid), static_cast<double>(d)) > 1e6) {
    throw ExitWith{kUsage, fmt::format("--grid {}: {}^{} reference pairs is more than 10^6", a.grid, a.grid, d)};
  }
  const sg::BuildOptions o = a.analysis.options(lib);
  sr::SweepOptions so;
  so.points = {a.grid};
  so.from_box = sr::sweep_window(mi.references, a.extent);
  so.to_box = sr::sweep_window(mj.references, a.extent);
  so.unbounded_cap = std::numeric_limits<double>::infinity();
  so.horizon = o.pair.horizon;
  const sr::SweepResult res = sr::sweep(mi, mj, sr::mode_tube(mi, o.tube), so);
  // One cell per (r_i[0], r_j[0]); over more reference coordinates a cell shows the verdict
  // its points share, or "mixed".
  const std::vector<double>& xs = res.axes[0];
  const std::vector<double>& ys = res.axes[static_cast<std::size_t>(mi.reference_dim())];
  std::map<std::pair<std::size_t, std::size_t>, int> cell;  // 0, 1, 2: the verdict; 3: mixed
  Eigen::VectorXd ri(mi.reference_dim()), rj(mj.reference_dim());
  for (std::size_t p = 0; p < res.total; ++p) {
    res.point(p, ri, rj);
    const auto ix = static_cast<std::size_t>(std::find(xs.begin(), xs.end(), ri(0)) - xs.begin());
    const auto iy = static_cast<std::size_t>(std::find(ys.begin(), ys.end(), rj(0)) - ys.begin());
    const int v = static_cast<int>(res.verdict[p]);
    auto [it, fresh] = cell.emplace(std::pair{ix, iy}, v);
    if (!fresh && it->second != v) it->second = 3;
  }
  const r::Color colors[4] = {r::rgb(0x4daf4a), r::rgb(0xe41a1c), r::rgb(0xbdbdbd), r::rgb(0xff9f1c)};
  const char* names[4] = {"consistent", "not consistent", "unknown", "mixed"};
  bool labelled[4] = {false, false, false, false};
  const auto half = [](const std::vector<double>& v, std::size_t i) {
    if (v.size() == 1) return 0.5;
    const double left = i > 0 ? v[i] - v[i - 1] : v[1] - v[0];
    const double right = i + 1 < v.size() ? v[i + 1] - v[i] : left;
    return std::min(left, right) / 2;
  };
  r::Figure fig = r::make_figure(1, 1, 420, 330);
  r::Axes& ax = fig.at(0, 0);
  ax.title = fmt::format("sweep ({}, r) \\to ({}, r'): {} of {} consistent", markup(mi.name), markup(mj.name), res.consistent, res.total);
  ax.xlabel = "r_{" + markup(mi.name) + "}[0]";
  ax.ylabel = "r_{" + markup(mj.name) + "}[0]";
  ax.legend = r::LegendPosition::Best;
  for (const auto& [key, v] : cell) {
    r::Style s;
    s.fill = colors[v];
    s.line = colors[v];
    s.line_width = 0.3;
    if (!labelled[v]) {
      s.label = names[v];
      labelled[v] = true;
    }
    const double x = xs[key.first], y = ys[key.second], hx = half(xs, key.first), hy = half(ys, key.second);
    r::draw_box(ax, {x - hx, y - hy}, {x + hx, y + hy}, s);
  }
  return fig;
}

int run_figure(const sg::ModeLibrary& lib, const PlotArgs& a, Coords c, r::Figure& fig) {
  sg::PlanRequest req;
  req.from = mode_index(lib, a.from.empty() ? throw ExitWith{kUsage, "--from is required for --what run"} : a.from, "--from");
  req.to = mode_index(lib, a.to.empty() ? throw ExitWith{kUsage, "--to is required for --what run"} : a.to, "--to");
  req.from_ref = as_vector(a.from_ref);
  req.to_ref = as_vector(a.to_ref);
  const sg::BuiltGraph built = build(lib, a.analysis.options(lib));
  std::vector<Box> refs;
  for (const auto& m : lib.modes) refs.push_back(m.references);
  const sg::Planner planner(built.graph, refs);
  const sg::PlanResult res = planner.plan(req);
  if (res.status != sg::PlanStatus::Found) {
    throw ExitWith{res.status == sg::PlanStatus::NoPath ? kNoPlan : kBadReference, fmt::format("no plan: {}", res.message)};
  }
  const sg::Plan& plan = *res.plan;
  const sr::SetpointMode& start = lib.modes[req.from];
  const Eigen::VectorXd x0 = sg::sample_initial_state(start, plan.steps.front().reference, nullptr);
  const sr::SimulationResult run = sg::execute_plan(lib, plan, x0);
  fig = r::make_figure(1, 1, 440, 340);
  r::Axes& ax = fig.at(0, 0);
  std::vector<std::string> seq;
  for (const auto& s : plan.steps) seq.push_back(markup(lib.modes[s.mode].name));
  ax.title = fmt::format("plan {} ({})", fmt::join(seq, " \\to "), run.completed ? "run completed" : "run FAILED");
  ax.xlabel = markup(lib.states[static_cast<std::size_t>(c[0])]);
  ax.ylabel = markup(lib.states[static_cast<std::size_t>(c[1])]);
  for (std::size_t k = 0; k < plan.steps.size(); ++k) {
    const auto& m = lib.modes[plan.steps[k].mode];
    draw_product(ax, initial_set(m, plan.steps[k].reference), c,
                 r::set_style(static_cast<int>(k), "S_{" + markup(m.name) + "}(r_{" + std::to_string(k + 1) + "})"));
  }
  for (std::size_t st = 0; st < plan.steps.size(); ++st) {
    std::vector<Eigen::Vector2d> pts;
    for (std::size_t i = 0; i < run.times.size(); ++i) {
      const bool mine = run.stage_of_sample[i] == st;
      const bool joins = i + 1 < run.times.size() && run.stage_of_sample[i + 1] == st && !mine;  // the switch point
      if (mine || joins) pts.emplace_back(run.states[i](c[0]), run.states[i](c[1]));
    }
    if (pts.size() < 2) continue;
    r::Style s = r::series_style(static_cast<int>(st), "run in " + markup(lib.modes[plan.steps[st].mode].name));
    s.marker = r::Marker::None;
    r::plot_curve(ax, std::move(pts), s);
  }
  std::vector<Eigen::Vector2d> sw;
  for (const auto& x : run.switch_states) sw.emplace_back(x(c[0]), x(c[1]));
  if (!sw.empty()) {
    r::Style s;
    s.marker = r::Marker::Cross;
    s.marker_size = 7;
    s.marker_every = 1;
    s.line = r::black;
    s.line_width = 0;
    s.label = "switch";
    r::scatter(ax, std::move(sw), s);
  }
  return run.completed ? kOk : kRunFailed;
}
#endif

int run_plot(const PlotArgs& a) {
#if !defined(SWITCHYARD_HAVE_RENDER)
  (void)a;
  throw ExitWith{kUsage, "plot: this switchyard was built without the render module (SWITCHYARD_BUILD_RENDER=OFF)"};
#else
  Outputs outputs({a.library});
  const std::string path = a.out.value_or("plot.png");
  r::Format format = r::Format::Png;
  if (path != "-") {
    try {
      format = r::format_of(path);
    } catch (const std::invalid_argument& e) {
      throw ExitWith{kUsage, fmt::format("-o: {}", e.what())};
    }
  }
  sg::OutputFile* file = outputs.add("-o", path);
  const Out out{outputs.any_stdout()};
  const sg::ModeLibrary lib = load(a.library);
  const Coords c = a.what == "sweep" ? Coords{0, 1} : state_dims(lib, a.dims);
  r::Figure fig;
  int code = kOk;
  try {
    if (a.what == "sets") fig = sets_figure(lib, a, c);
    if (a.what == "tube") fig = tube_figure(lib, a, c);
    if (a.what == "sweep") fig = sweep_figure(lib, a);
    if (a.what == "run") code = run_figure(lib, a, c, fig);
  } catch (const std::invalid_argument& e) {
    throw ExitWith{kUsage, fmt::format("plot: {}", e.what())};
  }
  Outputs::write(file, r::render_bytes(fig, format));
  outputs.commit();
  out("wrote {} ({})\n", path, a.what);
  return code;
#endif
}

}  // namespace

Command add_plot_command(CLI::App& app) {
  auto a = std::make_shared<PlotArgs>();
  CLI::App* cmd = app.add_subcommand("plot", "draw a library's initial sets, a mode's tube, a sweep or a planned run (PNG, SVG or PDF)");
  cmd->add_option("library", a->library, "mode library file (TOML)")->required();
  cmd->add_option("--what", a->what, "sets (S_q(r) of every mode, or --mode), tube (--mode), sweep (--from, --to), run (--from, --to)")
      ->required()
      ->check(CLI::IsMember({"sets", "tube", "sweep", "run"}));
  cmd->add_option("--mode", a->mode, "the mode (sets, tube)");
  cmd->add_option("--from", a->from, "start mode (run) or mode i (sweep)");
  cmd->add_option("--to", a->to, "target mode (run) or mode j (sweep)");
  cmd->add_option("--from-ref", a->from_ref, "reference of --mode / --from, comma separated (default: a point of R)")
      ->delimiter(',')
      ->check(kFinite);
  cmd->add_option("--to-ref", a->to_ref, "target reference (run), comma separated")->delimiter(',')->check(kFinite);
  cmd->add_option("--dims", a->dims, "the two state coordinates drawn, names or indices \"x,y\" (default: the first two)");
  cmd->add_option("--grid", a->grid, "sweep: points per reference coordinate")->check(CLI::Range(1, 1000));
  cmd->add_option("--extent", a->extent, "sweep: half-width of the window of an unbounded reference coordinate")->check(kFinitePositive);
  cmd->add_option("-o,--out", a->out, "the figure: FILE.png, FILE.svg or FILE.pdf ('-': PNG on stdout; default plot.png)");
  a->analysis.add(cmd);
  return {cmd, [a] { return run_plot(*a); }};
}

}  // namespace switchyard::cli
