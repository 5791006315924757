// Reading and validating mode library files (docs/mode-library-format.md).

#include <switchyard/graph/library.hpp>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include <algorithm>
#include <variant>

#include <switchyard/graph/execute.hpp>
#include <switchyard/graph/plan.hpp>
#include <switchyard/model/linear_plant.hpp>
#include <switchyard/reach/hurwitz.hpp>

#include <cmath>
#include <fstream>
#include <initializer_list>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <utility>

#include <Eigen/Eigenvalues>
#include <fmt/format.h>
#include <toml++/toml.h>

#include "toml_prescan.hpp"

namespace switchyard::graph {

namespace {
/// `s`, or its beginning and its length when it is longer than `max` bytes: a message never
/// echoes megabytes of a malformed file.
std::string excerpt(std::string_view s, std::size_t max) {
  if (s.size() <= max) return std::string(s);
  return fmt::format("{}... ({} bytes in all)", s.substr(0, max), s.size());
}
}  // namespace

LoadError::LoadError(std::string file, long line, long column, std::string field, std::string expected)
    : std::invalid_argument(fmt::format("{}:{}:{}: {}: {}", file, line, column, excerpt(field, 200), excerpt(expected, 1000))),
      file_(std::move(file)),
      line_(line),
      column_(column),
      field_(std::move(field)),
      expected_(std::move(expected)) {}

std::vector<std::string> ModeLibrary::mode_names() const {
  std::vector<std::string> names;
  names.reserve(modes.size());
  for (const auto& m : modes) names.push_back(m.name);
  return names;
}

std::size_t ModeLibrary::index_of(std::string_view mode_name) const {
  for (std::size_t i = 0; i < modes.size(); ++i) {
    if (modes[i].name == mode_name) return i;
  }
  std::string known;
  for (const auto& m : modes) known += (known.empty() ? "" : ", ") + m.name;
  throw std::invalid_argument(fmt::format("no mode named '{}' (the library has: {})", mode_name, known));
}

namespace {

using Index = Eigen::Index;

class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void fail(const toml::source_region& at, const std::string& field, const std::string& expected) const {
    throw LoadError(file_, static_cast<long>(at.begin.line), static_cast<long>(at.begin.column), field, expected);
  }
  [[noreturn]] void fail(const toml::node& at, const std::string& field, const std::string& expected) const {
    fail(at.source(), field, expected);
  }

  /// Every key of `t` must be one of `allowed`.
  void check_keys(const toml::table& t, const std::string& prefix, std::initializer_list<std::string_view> allowed) const {
    for (auto&& [key, node] : t) {
      bool ok = false;
      for (auto a : allowed) ok = ok || key.str() == a;
      if (!ok) {
        std::string list;
        for (auto a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
        fail(key.source().begin.line != 0 ? key.source() : node.source(), join(prefix, key.str()),
             fmt::format("unknown key (expected one of: {})", list));
      }
    }
  }

  static std::string join(const std::string& prefix, std::string_view key) {
    return prefix.empty() ? std::string(key) : prefix + "." + std::string(key);
  }

  const toml::node& require(const toml::table& t, std::string_view key, const std::string& prefix,
                            std::string_view what) const {
    const toml::node* n = t.get(key);
    if (n == nullptr) fail(t, join(prefix, key), fmt::format("missing; expected {}", what));
    return *n;
  }

  const toml::table& table(const toml::node& n, const std::string& field) const {
    const toml::table* t = n.as_table();
    if (t == nullptr) fail(n, field, fmt::format("expected a table, found {}", type_name(n)));
    return *t;
  }

  const toml::array& array(const toml::node& n, const std::string& field) const {
    const toml::array* a = n.as_array();
    if (a == nullptr) fail(n, field, fmt::format("expected an array, found {}", type_name(n)));
    return *a;
  }

  std::string string(const toml::node& n, const std::string& field) const {
    const auto* s = n.as_string();
    if (s == nullptr) fail(n, field, fmt::format("expected a string, found {}", type_name(n)));
    return s->get();
  }

  bool boolean(const toml::node& n, const std::string& field) const {
    const auto* b = n.as_boolean();
    if (b == nullptr) fail(n, field, fmt::format("expected true or false, found {}", type_name(n)));
    return b->get();
  }

  double number(const toml::node& n, const std::string& field, bool allow_inf) const {
    double v = 0.0;
    if (const auto* i = n.as_integer()) {
      v = static_cast<double>(i->get());
    } else if (const auto* f = n.as_floating_point()) {
      v = f->get();
    } else {
      fail(n, field, fmt::format("expected a number, found {}", type_name(n)));
    }
    if (std::isnan(v)) fail(n, field, "expected a number, found nan");
    if (!allow_inf && std::isinf(v)) fail(n, field, fmt::format("expected a finite number, found {}", v));
    if (std::isfinite(v) && std::abs(v) > reach::kMaxModeMagnitude) {
      fail(n, field, fmt::format("expected a number of at most {:.0e} in absolute value (rescale the units), found {}", reach::kMaxModeMagnitude, v));
    }
    return v;
  }

  long integer(const toml::node& n, const std::string& field) const {
    const auto* i = n.as_integer();
    if (i == nullptr) fail(n, field, fmt::format("expected an integer, found {}", type_name(n)));
    return static_cast<long>(i->get());
  }

  /// An array of numbers, of length `size` when size >= 0.
  Eigen::VectorXd vector(const toml::node& n, const std::string& field, Index size, bool allow_inf) const {
    const toml::array& a = array(n, field);
    if (size >= 0 && static_cast<Index>(a.size()) != size) {
      fail(n, field, fmt::format("expected an array of {} numbers, found {}", size, a.size()));
    }
    Eigen::VectorXd v(static_cast<Index>(a.size()));
    for (std::size_t i = 0; i < a.size(); ++i) {
      v(static_cast<Index>(i)) = number(a[i], fmt::format("{}[{}]", field, i), allow_inf);
    }
    return v;
  }

  /// A matrix written as an array of rows.
  Eigen::MatrixXd matrix(const toml::node& n, const std::string& field, Index rows, Index cols) const {
    const toml::array& a = array(n, field);
    const std::string shape = fmt::format("{} x {}", rows >= 0 ? std::to_string(rows) : std::string("r"),
                                          cols >= 0 ? std::to_string(cols) : std::string("c"));
    if (rows >= 0 && static_cast<Index>(a.size()) != rows) {
      fail(n, field, fmt::format("expected a {} matrix (an array of {} rows), found {} rows", shape, rows, a.size()));
    }
    Index c = cols;
    if (c < 0) {
      if (a.empty()) fail(n, field, "expected a matrix (an array of rows), found an empty array");
      const toml::array& first = array(a[0], field + "[0]");
      c = static_cast<Index>(first.size());
    }
    Eigen::MatrixXd m(static_cast<Index>(a.size()), c);
    for (std::size_t i = 0; i < a.size(); ++i) {
      const std::string rf = fmt::format("{}[{}]", field, i);
      const toml::array& row = array(a[i], rf);
      if (static_cast<Index>(row.size()) != c) {
        fail(a[i], rf, fmt::format("expected a row of {} numbers ({} matrix), found {}", c, shape, row.size()));
      }
      for (std::size_t j = 0; j < row.size(); ++j) {
        m(static_cast<Index>(i), static_cast<Index>(j)) = number(row[j], fmt::format("{}[{}]", rf, j), false);
      }
    }
    return m;
  }

  Boundary boundary(const toml::table& t, const std::string& prefix) const {
    const toml::node* n = t.get("boundary");
    if (n == nullptr) return Boundary::Closed;
    const std::string s = string(*n, join(prefix, "boundary"));
    if (s == "open") return Boundary::Open;
    if (s == "closed") return Boundary::Closed;
    fail(*n, join(prefix, "boundary"), fmt::format("expected \"open\" or \"closed\", found \"{}\"", s));
  }

  static std::string type_name(const toml::node& n) {
    switch (n.type()) {
      case toml::node_type::table: return "a table";
      case toml::node_type::array: return "an array";
      case toml::node_type::string: return "a string";
      case toml::node_type::integer: return "an integer";
      case toml::node_type::floating_point: return "a float";
      case toml::node_type::boolean: return "a boolean";
      case toml::node_type::date: return "a date";
      case toml::node_type::time: return "a time";
      case toml::node_type::date_time: return "a date-time";
      default: return "nothing";
    }
  }

  /// A box, checked non-empty here so that the message points at the file.
  Box box(const toml::table& t, const std::string& prefix, Index dim, bool allow_inf) const {
    const Eigen::VectorXd lo = vector(require(t, "lower", prefix, "an array of lower bounds"), join(prefix, "lower"),
                                      dim, allow_inf);
    const Eigen::VectorXd hi = vector(require(t, "upper", prefix, "an array of upper bounds"), join(prefix, "upper"),
                                      lo.size(), allow_inf);
    const Boundary b = boundary(t, prefix);
    if (lo.size() == 0) fail(t, join(prefix, "lower"), "expected at least one coordinate");
    for (Index i = 0; i < lo.size(); ++i) {
      const bool empty = b == Boundary::Open ? !(lo(i) < hi(i)) : !(lo(i) <= hi(i));
      if (empty || lo(i) == std::numeric_limits<double>::infinity() || hi(i) == -std::numeric_limits<double>::infinity()) {
        fail(*t.get("lower"), prefix, fmt::format("expected a non-empty box, but coordinate {} has lower {} and upper {} ({})", i, lo(i),
                                    hi(i), b == Boundary::Open ? "open" : "closed"));
      }
    }
    return Box(lo, hi, b);
  }

  Zonotope zonotope(const toml::table& t, const std::string& prefix, Index dim) const {
    const Eigen::VectorXd c = vector(require(t, "center", prefix, "the zonotope's center"), join(prefix, "center"), dim, false);
    Eigen::MatrixXd g(c.size(), 0);
    if (const toml::node* gn = t.get("generators")) {
      const std::string gf = join(prefix, "generators");
      const toml::array& ga = array(*gn, gf);
      g.resize(c.size(), static_cast<Index>(ga.size()));
      for (std::size_t k = 0; k < ga.size(); ++k) {
        g.col(static_cast<Index>(k)) = vector(ga[k], fmt::format("{}[{}]", gf, k), c.size(), false);
      }
    }
    return Zonotope(c, g);
  }

  /// One block of a product set: `coords` plus a set of the given type.
  ProductSet::Entry block(const toml::table& t, const std::string& prefix, const std::vector<std::string>& states,
                          bool constraints) const {
    const toml::node& cn = require(t, "coords", prefix, "an array of state coordinate names");
    const toml::array& ca = array(cn, join(prefix, "coords"));
    if (ca.empty()) fail(cn, join(prefix, "coords"), "expected at least one state coordinate name");
    std::vector<Index> coords;
    for (std::size_t k = 0; k < ca.size(); ++k) {
      const std::string f = fmt::format("{}.coords[{}]", prefix, k);
      coords.push_back(state_index(ca[k], f, states));
    }
    const Index d = static_cast<Index>(coords.size());
    const std::string type = string(require(t, "type", prefix, constraints ? "\"box\" or \"hpolytope\"" : "\"box\", \"ball\" or \"zonotope\""),
                                    join(prefix, "type"));
    if (type == "box") {
      check_keys(t, prefix, {"coords", "type", "lower", "upper", "boundary"});
      return {coords, box(t, prefix, d, true)};
    }
    if (type == "hpolytope" && !constraints) {
      fail(*t.get("type"), join(prefix, "type"),
           "expected \"box\", \"ball\" or \"zonotope\" for an initial-set block, found \"hpolytope\" (H-polytopes are "
           "allowed in constraints; a tube starts from a zonotope enclosure of S_i)");
    }
    if (type == "hpolytope") {
      check_keys(t, prefix, {"coords", "type", "A", "b", "boundary"});
      const Eigen::MatrixXd A = matrix(require(t, "A", prefix, "the halfspace normals, an array of rows"), join(prefix, "A"), -1, d);
      const Eigen::VectorXd b = vector(require(t, "b", prefix, "the halfspace offsets"), join(prefix, "b"), A.rows(), false);
      return {coords, HPolytope(A, b, boundary(t, prefix))};
    }
    if (constraints) {
      fail(*t.get("type"), join(prefix, "type"), fmt::format("expected \"box\" or \"hpolytope\" for a constraint block, found \"{}\"", type));
    }
    if (type == "ball") {
      check_keys(t, prefix, {"coords", "type", "center", "radius", "boundary"});
      const Eigen::VectorXd c = vector(require(t, "center", prefix, "the ball's center"), join(prefix, "center"), d, false);
      const toml::node& rn = require(t, "radius", prefix, "the ball's radius");
      const double r = number(rn, join(prefix, "radius"), false);
      const Boundary b = boundary(t, prefix);
      if (r < 0.0 || (r == 0.0 && b == Boundary::Open)) {
        fail(rn, join(prefix, "radius"), fmt::format("expected a radius > 0 (>= 0 when closed), found {}", r));
      }
      return {coords, Ball(c, r, b)};
    }
    if (type == "zonotope") {
      check_keys(t, prefix, {"coords", "type", "center", "generators"});
      return {coords, zonotope(t, prefix, d)};
    }
    fail(*t.get("type"), join(prefix, "type"),
         fmt::format("expected \"box\", \"ball\" or \"zonotope\", found \"{}\"", type));
  }

  /// Disturbance pieces (an array of tables) in R^p, in increasing order of `until`.
  std::vector<reach::DisturbancePiece> pieces(const toml::node& wn, const std::string& wf, Index p) const {
    std::vector<reach::DisturbancePiece> out;
    const toml::array& wa = array(wn, wf);
    {
      double last = -std::numeric_limits<double>::infinity();
      for (std::size_t q = 0; q < wa.size(); ++q) {
        const std::string pf = fmt::format("{}[{}]", wf, q);
        const toml::table& pt = table(wa[q], pf);
        double until = std::numeric_limits<double>::infinity();
        const toml::node* un = pt.get("until");
        if (un != nullptr) until = number(*un, pf + ".until", true);
        if (!(until > last)) fail(un != nullptr ? *un : static_cast<const toml::node&>(pt), pf + ".until",
                                  fmt::format("expected pieces in increasing order of `until`, found {} after {}", until, last));
        if (q + 1 == wa.size() && until != std::numeric_limits<double>::infinity()) {
          fail(un != nullptr ? *un : static_cast<const toml::node&>(pt), pf + ".until",
               "expected the last piece to last forever (omit `until` or write inf)");
        }
        if (q + 1 < wa.size() && !(until > 0.0 && std::isfinite(until))) {
          fail(un != nullptr ? *un : static_cast<const toml::node&>(pt), pf + ".until", "expected a finite time > 0 on every piece but the last");
        }
        last = until;
        const std::string type = string(require(pt, "type", pf, "\"box\" or \"zonotope\""), pf + ".type");
        if (type == "box") {
          check_keys(pt, pf, {"until", "type", "lower", "upper"});
          const Box w = box(pt, pf, p, false);
          const Eigen::VectorXd c = (w.lower() + w.upper()) / 2.0;
          const Eigen::VectorXd h = (w.upper() - w.lower()) / 2.0;
          out.push_back({until, Zonotope(c, Eigen::MatrixXd(h.asDiagonal()))});
        } else if (type == "zonotope") {
          check_keys(pt, pf, {"until", "type", "center", "generators"});
          out.push_back({until, zonotope(pt, pf, p)});
        } else {
          fail(*pt.get("type"), pf + ".type", fmt::format("expected \"box\" or \"zonotope\", found \"{}\"", type));
        }
      }
    }
    return out;
  }

  Index state_index(const toml::node& n, const std::string& field, const std::vector<std::string>& states) const {
    const std::string s = string(n, field);
    for (std::size_t i = 0; i < states.size(); ++i) {
      if (states[i] == s) return static_cast<Index>(i);
    }
    std::string list;
    for (const auto& x : states) list += (list.empty() ? "" : ", ") + x;
    fail(n, field, fmt::format("expected a state name (one of: {}), found \"{}\"", list, s));
  }

  /// The blocks of an initial set or a constraint set.
  ProductSet product(const toml::table& t, const std::string& prefix, const std::vector<std::string>& states,
                     const std::vector<bool>& tracked, bool constraints) const {
    ProductSet p(static_cast<Index>(states.size()));
    const toml::node* bn = t.get("block");
    if (bn == nullptr) return p;
    const toml::array& ba = array(*bn, join(prefix, "block"));
    std::vector<bool> used(states.size(), false);
    for (std::size_t k = 0; k < ba.size(); ++k) {
      const std::string f = fmt::format("{}.block[{}]", prefix, k);
      const toml::table& bt = table(ba[k], f);
      ProductSet::Entry e = block(bt, f, states, constraints);
      for (std::size_t c = 0; c < e.coords.size(); ++c) {
        const auto i = static_cast<std::size_t>(e.coords[c]);
        if (used[i]) fail(bt, f + ".coords", fmt::format("expected coordinates in no other block, but {} is already used", states[i]));
        used[i] = true;
        if (!tracked[i]) {
          fail(bt, f + ".coords",
               fmt::format("expected tracked coordinates only: {} is free in this mode (not in `tracked`), so the {} "
                           "must leave it unbounded",
                           states[i], constraints ? "constraints" : "initial set"));
        }
      }
      p.add(e.coords, e.set);
    }
    return p;
  }

  static bool valid_name(const std::string& s) { return valid_library_name(s); }

  /// [mode.plant]: the dynamics of `sets` (empty so far) from a linear plant and a gain
  /// (model::regulator_mode); `report` receives what was computed.
  reach::SetpointMode plant_mode(const toml::table& t, const toml::node& node, const std::string& prefix, reach::SetpointMode sets,
                                 const AnalysisSettings& settings, std::string& report) const {
    const std::string pp = prefix + ".plant";
    const toml::table& pt = table(node, pp);
    check_keys(pt, pp, {"A", "B", "K", "E", "disturbance", "feedforward"});
    const Index n = sets.state_dim();
    model::LinearPlant plant;
    plant.A = matrix(require(pt, "A", pp, fmt::format("the {} x {} plant matrix of x' = A x + B u + E w", n, n)), pp + ".A", n, n);
    plant.B = matrix(require(pt, "B", pp, fmt::format("the {} x m_u input matrix of x' = A x + B u + E w", n)), pp + ".B", n, -1);
    const Index mu = plant.B.cols();
    model::StateFeedback gain;
    gain.K = matrix(require(pt, "K", pp, fmt::format("the {} x {} gain of u = u*(r) - K (x - x*(r))", mu, n)), pp + ".K", mu, n);
    plant.E = Eigen::MatrixXd(0, 0);
    const toml::node* en = pt.get("E");
    if (en != nullptr) plant.E = matrix(*en, pp + ".E", n, -1);
    if (const toml::node* wn = pt.get("disturbance")) {
      if (en == nullptr && !array(*wn, pp + ".disturbance").empty())
        fail(*wn, pp + ".disturbance", fmt::format("expected E (a {} x d matrix, the disturbance input) to be given with a disturbance", n));
      plant.disturbance = pieces(*wn, pp + ".disturbance", plant.E.cols());
    }
    if (const toml::node* fn = pt.get("feedforward")) {
      const std::string fp = pp + ".feedforward";
      const toml::table& ft = table(*fn, fp);
      check_keys(ft, fp, {"offset", "map"});
      model::FeedForward ff{Eigen::VectorXd::Zero(mu), Eigen::MatrixXd()};
      if (const toml::node* o = ft.get("offset")) ff.offset = vector(*o, fp + ".offset", mu, false);
      ff.map = matrix(require(ft, "map", fp, fmt::format("the {} x {} matrix of u*(r) = offset + map r", mu, sets.reference_dim())),
                      fp + ".map", mu, sets.reference_dim());
      gain.feedforward = ff;
    }
    model::FixedPointOptions rounding;
    rounding.tube = settings.tube;
    try {
      model::LinearRegulator reg = model::regulator_mode(plant, gain, sets, rounding);
      report = std::move(reg.report);
      return std::move(reg.mode);
    } catch (const model::PlantError& e) {
      const std::string& f = e.field();
      const toml::node* at = f == "equilibrium" ? t.get("equilibrium") : f == "tracked" ? t.get("tracked") : pt.get(f);
      const std::string field = f == "equilibrium" || f == "tracked" ? prefix + "." + f : (pt.get(f) != nullptr ? pp + "." + f : pp);
      fail(at != nullptr ? *at : node, field, e.message());
    }
  }

  reach::SetpointMode mode(const toml::table& t, std::size_t index, const std::vector<std::string>& states,
                           const AnalysisSettings& settings, std::string& name_out, std::string& derivation_out) const {
    std::string prefix = fmt::format("mode[{}]", index);
    const toml::node& nn = require(t, "name", prefix, "the mode's name, a string of [A-Za-z0-9_]");
    const std::string name = string(nn, prefix + ".name");
    if (!valid_name(name)) fail(nn, prefix + ".name", fmt::format("expected a name of 1 to {} characters [A-Za-z0-9_], found \"{}\"", kMaxNameLength, name));
    name_out = name;
    prefix = fmt::format("mode[{}]", name);
    check_keys(t, prefix, {"name", "description", "tracked", "references", "equilibrium", "dynamics", "plant", "initial", "constraints"});
    if (const toml::node* d = t.get("description")) (void)string(*d, prefix + ".description");

    const auto n = static_cast<Index>(states.size());
    // tracked
    const toml::node& tn = require(t, "tracked", prefix, "the tracked state coordinates, an array of names");
    const toml::array& ta = array(tn, prefix + ".tracked");
    if (ta.empty()) fail(tn, prefix + ".tracked", "expected at least one tracked coordinate");
    std::vector<Index> tracked;
    std::vector<bool> is_tracked(states.size(), false);
    for (std::size_t k = 0; k < ta.size(); ++k) {
      const std::string f = fmt::format("{}.tracked[{}]", prefix, k);
      const Index i = state_index(ta[k], f, states);
      if (is_tracked[static_cast<std::size_t>(i)]) fail(ta[k], f, fmt::format("expected distinct coordinates, {} appears twice", states[static_cast<std::size_t>(i)]));
      is_tracked[static_cast<std::size_t>(i)] = true;
      tracked.push_back(i);
    }
    const auto k = static_cast<Index>(tracked.size());

    // references R_i
    const std::string rp = prefix + ".references";
    const toml::table& rt = table(require(t, "references", prefix, "the reference box R_i, a table with lower and upper"), rp);
    check_keys(rt, rp, {"lower", "upper", "boundary"});
    Box refs = box(rt, rp, -1, true);
    const Index m = refs.dim();

    // equilibrium
    const std::string ep = prefix + ".equilibrium";
    const toml::table& et = table(require(t, "equilibrium", prefix, "the equilibrium map, a table with map (and offset)"), ep);
    check_keys(et, ep, {"offset", "map"});
    Eigen::VectorXd offset = Eigen::VectorXd::Zero(n);
    if (const toml::node* o = et.get("offset")) offset = vector(*o, ep + ".offset", n, false);
    const Eigen::MatrixXd map = matrix(require(et, "map", ep, fmt::format("the {} x {} matrix of x*(r) = offset + map r", n, m)),
                                       ep + ".map", n, m);

    // dynamics: given ([mode.dynamics]) or computed from a plant and a gain ([mode.plant])
    const toml::node* dyn_node = t.get("dynamics");
    const toml::node* plant_node = t.get("plant");
    if (dyn_node != nullptr && plant_node != nullptr)
      fail(*plant_node, prefix + ".plant", "expected either [mode.dynamics] or [mode.plant], not both");
    if (dyn_node == nullptr && plant_node == nullptr)
      fail(t, prefix + ".dynamics", "missing; expected the closed-loop error dynamics [mode.dynamics] (A, B, disturbance) or a plant "
                                    "and gain [mode.plant] (A, B, K, E, disturbance)");
    reach::ErrorDynamics dynamics;
    if (dyn_node != nullptr) {
      const std::string dp = prefix + ".dynamics";
      const toml::table& dt = table(*dyn_node, dp);
      check_keys(dt, dp, {"A", "B", "disturbance"});
      const toml::node& an = require(dt, "A", dp, fmt::format("the {} x {} error dynamics matrix", k, k));
      dynamics.A = matrix(an, dp + ".A", k, k);
      if (const reach::HurwitzProof hp = reach::prove_hurwitz(dynamics.A); !hp.proven()) {
        fail(an, dp + ".A",
             fmt::format("expected a Hurwitz matrix (every eigenvalue with negative real part); {}", reach::hurwitz_failure_message(hp)));
      }
      dynamics.B = Eigen::MatrixXd(k, 0);
      const toml::node* bn = dt.get("B");
      if (bn != nullptr) dynamics.B = matrix(*bn, dp + ".B", k, -1);
      if (const toml::node* wn = dt.get("disturbance")) {
        if (bn == nullptr && !array(*wn, dp + ".disturbance").empty())
          fail(*wn, dp + ".disturbance", fmt::format("expected B (a {} x p matrix) to be given with a disturbance", k));
        dynamics.disturbance = pieces(*wn, dp + ".disturbance", dynamics.B.cols());
      }
    }

    // initial set
    const std::string ip = prefix + ".initial";
    const toml::table& it = table(require(t, "initial", prefix, "the initial set S_i(r), a table with shift and blocks"), ip);
    check_keys(it, ip, {"shift", "block"});
    Eigen::MatrixXd shift;
    const toml::node& sn = require(it, "shift", ip, "\"equilibrium\", \"fixed\" or an n x m matrix");
    if (sn.is_string()) {
      const std::string s = string(sn, ip + ".shift");
      if (s == "equilibrium") {
        shift = map;
      } else if (s == "fixed") {
        shift = Eigen::MatrixXd::Zero(n, m);
      } else {
        fail(sn, ip + ".shift", fmt::format("expected \"equilibrium\", \"fixed\" or a {} x {} matrix, found \"{}\"", n, m, s));
      }
    } else {
      shift = matrix(sn, ip + ".shift", n, m);
    }
    ProductSet initial = product(it, ip, states, is_tracked, false);
    if (initial.blocks().empty()) fail(it, ip + ".block", "expected at least one block (an initial set that bounds the tracked coordinates)");

    // constraints
    const std::string cp = prefix + ".constraints";
    ProductSet constraints(n);
    if (const toml::node* cn = t.get("constraints")) {
      const toml::table& ct = table(*cn, cp);
      check_keys(ct, cp, {"block"});
      constraints = product(ct, cp, states, is_tracked, true);
    }

    reach::SetpointMode mode{name,
                             states,
                             std::move(refs),
                             offset,
                             map,
                             tracked,
                             std::move(dynamics),
                             std::move(initial),
                             shift,
                             std::move(constraints)};
    if (plant_node != nullptr) mode = plant_mode(t, *plant_node, prefix, std::move(mode), settings, derivation_out);
    try {
      validate_library_mode(mode, settings);
    } catch (const std::invalid_argument& e) {
      fail(t, prefix, fmt::format("expected a valid mode: {}", e.what()));
    }
    // Assumption 1 needs S_i(r) ⊆ X_i: the centre of S_i(r) at one reference must be in X_i.
    // This also rejects an empty X_i (an H-polytope whose halfspaces exclude each other).
    const bool sampled = std::none_of(mode.initial_base.blocks().begin(), mode.initial_base.blocks().end(),
                                      [](const ProductSet::Entry& e) { return std::holds_alternative<HPolytope>(e.set); });
    if (sampled) {
      const Eigen::VectorXd r = choose_reference(mode.references);
      const Eigen::VectorXd x = sample_initial_state(mode, r);
      if (!in_constraints(mode, x)) {
        const toml::node* at = t.get("constraints");
        fail(at != nullptr ? *at : static_cast<const toml::node&>(t), prefix + ".constraints",
             fmt::format("expected X_i to contain S_i(r) (Assumption 1), but the centre {} of S_i(r) for r = {} is outside X_i "
                         "(is X_i empty?)",
                         format_vector(x), format_vector(r)));
      }
    }
    return mode;
  }

  ModeLibrary library(const toml::table& root) const {
    check_keys(root, "", {"format", "name", "description", "states", "analysis", "mode"});
    ModeLibrary lib;
    const toml::node& fn = require(root, "format", "", "format = 1 (the version of this file format)");
    if (integer(fn, "format") != 1) fail(fn, "format", fmt::format("expected 1 (the only version so far), found {}", integer(fn, "format")));
    if (const toml::node* n = root.get("name")) lib.name = string(*n, "name");
    if (const toml::node* n = root.get("description")) lib.description = string(*n, "description");
    const toml::node& sn = require(root, "states", "", "the state coordinate names, an array of strings");
    const toml::array& sa = array(sn, "states");
    if (sa.empty()) fail(sn, "states", "expected at least one state coordinate name");
    for (std::size_t i = 0; i < sa.size(); ++i) {
      const std::string f = fmt::format("states[{}]", i);
      const std::string s = string(sa[i], f);
      if (!valid_name(s)) fail(sa[i], f, fmt::format("expected a name of 1 to {} characters [A-Za-z0-9_], found \"{}\"", kMaxNameLength, s));
      for (const auto& prev : lib.states) {
        if (prev == s) fail(sa[i], f, fmt::format("expected distinct state names, \"{}\" appears twice", s));
      }
      lib.states.push_back(s);
    }
    if (const toml::node* an = root.get("analysis")) {
      const toml::table& at = table(*an, "analysis");
      check_keys(at, "analysis", {"step", "horizon", "max_order", "pair_horizon", "product_cover"});
      auto positive = [&](std::string_view key, double& out, bool allow_inf) {
        if (const toml::node* x = at.get(key)) {
          const std::string f = fmt::format("analysis.{}", key);
          const double v = number(*x, f, allow_inf);
          if (!(v > 0.0)) fail(*x, f, fmt::format("expected a number > 0, found {}", v));
          out = v;
        }
      };
      positive("step", lib.analysis.tube.step, false);
      positive("horizon", lib.analysis.tube.horizon, false);
      positive("pair_horizon", lib.analysis.pair_horizon, true);
      if (const toml::node* x = at.get("max_order")) {
        const long v = integer(*x, "analysis.max_order");
        if (v < kMinMaxOrder || v > kMaxMaxOrder) {
          fail(*x, "analysis.max_order", fmt::format("expected an integer in [{}, {}], found {}", kMinMaxOrder, kMaxMaxOrder, v));
        }
        lib.analysis.tube.max_order = static_cast<int>(v);
      }
      if (const toml::node* x = at.get("product_cover")) lib.analysis.product_cover = boolean(*x, "analysis.product_cover");
    }
    const toml::node& mn = require(root, "mode", "", "at least one [[mode]] table");
    const toml::array& ma = array(mn, "mode");
    if (ma.empty()) fail(mn, "mode", "expected at least one [[mode]] table");
    std::map<std::string, std::size_t> seen;
    for (std::size_t i = 0; i < ma.size(); ++i) {
      const toml::table& mt = table(ma[i], fmt::format("mode[{}]", i));
      std::string name, derivation;
      reach::SetpointMode m = mode(mt, i, lib.states, lib.analysis, name, derivation);
      if (auto it = seen.find(name); it != seen.end()) {
        fail(*mt.get("name"), fmt::format("mode[{}].name", name),
             fmt::format("expected a unique mode name, \"{}\" is already mode number {}", name, it->second + 1));
      }
      seen.emplace(name, i);
      if (!derivation.empty()) lib.derivations.emplace(name, std::move(derivation));
      lib.modes.push_back(std::move(m));
    }
    return lib;
  }

 private:
  std::string file_;
};

}  // namespace

ModeLibrary load_library_from_string(std::string_view toml_text, std::string_view source_name) {
  const std::string file(source_name);
  // A UTF-8 byte-order mark is allowed by TOML and written by some editors.
  constexpr std::string_view kBom = "\xEF\xBB\xBF";
  if (toml_text.substr(0, kBom.size()) == kBom) toml_text.remove_prefix(kBom.size());
  if (toml_text.size() > kMaxLibraryBytes) {
    throw LoadError(file, 0, 0, "file", fmt::format("expected a mode library of at most {} MiB, found {} bytes", kMaxLibraryBytes >> 20,
                                                    toml_text.size()));
  }
  detail::prescan_toml(toml_text, file);
  toml::table root;
  try {
    root = toml::parse(toml_text, source_name);
  } catch (const toml::parse_error& e) {
    throw LoadError(file, static_cast<long>(e.source().begin.line), static_cast<long>(e.source().begin.column), "syntax",
                    fmt::format("expected valid TOML: {}", e.description()));
  }
  return Reader(file).library(root);
}

ModeLibrary load_library(const std::filesystem::path& path) {
  const std::string file = path.string();
  auto fail = [&](const std::string& what) -> void { throw LoadError(file, 0, 0, "file", what); };
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) fail(fmt::format("expected a readable mode library file: {}", std::strerror(errno)));
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  struct stat st {};
  if (::fstat(fd, &st) != 0) fail(fmt::format("expected a readable mode library file: {}", std::strerror(errno)));
  if (S_ISDIR(st.st_mode)) fail("expected a mode library file, found a directory");
  if (!S_ISREG(st.st_mode)) fail("expected a regular mode library file, found a device, FIFO or socket");
  if (static_cast<std::uintmax_t>(st.st_size) > kMaxLibraryBytes) {
    fail(fmt::format("expected a mode library of at most {} MiB, found {} bytes", kMaxLibraryBytes >> 20, st.st_size));
  }
  std::string text(static_cast<std::size_t>(st.st_size), '\0');
  std::size_t got = 0;
  while (got < text.size()) {
    const ssize_t r = ::read(fd, text.data() + got, text.size() - got);
    if (r < 0 && errno == EINTR) continue;
    if (r < 0) fail(fmt::format("expected a readable mode library file (read error: {})", std::strerror(errno)));
    if (r == 0) break;
    got += static_cast<std::size_t>(r);
  }
  text.resize(got);
  return load_library_from_string(text, file);
}

}  // namespace switchyard::graph
