#include <switchyard/graph/guard_export_c.hpp>

#include <stdexcept>

#include <fmt/format.h>

#include <switchyard/supervisor/guard_file.hpp>

namespace switchyard::graph {
namespace {

namespace sv = switchyard::supervisor;

std::string c_double(double v) {
  if (std::isinf(v)) return v > 0 ? "INFINITY" : "-INFINITY";
  return sv::hex_double(v);
}
std::string c_index(std::uint32_t v) { return v == sv::kNone ? "SY_NONE" : fmt::format("{}u", v); }

/// `static const TYPE NAME[] = { ... };` with at least one element (C99 has no empty arrays).
template <class T, class F>
void array(std::string& out, const char* type, const char* name, const std::vector<T>& v, F&& element, const char* pad) {
  out += fmt::format("static const {} {}[] = {{\n", type, name);
  for (const T& x : v) out += "  " + element(x) + ",\n";
  if (v.empty()) out += fmt::format("  {}\n", pad);
  out += "};\n";
}

// The queries, operation for operation as supervisor/src/row_sign.hpp and supervisor.cpp.
constexpr const char* kQueries = R"C(
/* The sizes as objects: comparisons with a macro 0 would draw -Wtype-limits. */
static const uint32_t sy_n_modes = SY_MODE_COUNT;
static const uint32_t sy_n_transitions = SY_TRANSITION_COUNT;
static const uint32_t sy_n_steps = SY_PLAN_LENGTH;

static int sy_row_sign(const sy_row* row, const double* x, const double* r) {
  const double* a = sy_coefficients + row->coef;
  double s = 0.0, t = 0.0, rabs = 0.0, terms, e;
  uint32_t i, j;
  for (i = 0; i < SY_STATE_DIM; ++i) {
    const double p = a[i] * x[i];
    s += p;
    t += fabs(p);
  }
  for (j = 0; j < row->ref_count; ++j) {
    const double p = a[SY_STATE_DIM + j] * r[j];
    s += p;
    t += fabs(p);
    rabs += fabs(r[j]);
  }
  s -= row->bound;
  t += fabs(row->bound);
  terms = (double)(SY_STATE_DIM + row->ref_count + 1u);
  e = (terms + 2.0) * 0x1p-52 * t + 2.0 * row->ref_error * rabs + terms * 0x1p-1022;
  if (!(e <= DBL_MAX)) return 0;
  if (row->strict) {
    if (s < -e) return -1;
    if (s >= e) return 1;
  } else {
    if (s <= -e) return -1;
    if (s > e) return 1;
  }
  return 0;
}

static int sy_finite_state(const double* x) {
  uint32_t i;
  for (i = 0; i < SY_STATE_DIM; ++i)
    if (!isfinite(x[i])) return 0;
  return 1;
}

static int sy_box_contains(uint32_t box, const double* r) {
  const sy_box* b = &sy_boxes[box];
  uint32_t k;
  for (k = 0; k < b->dim; ++k) {
    const double lo = sy_box_lower[b->begin + k], hi = sy_box_upper[b->begin + k];
    const int in = b->open ? (lo < r[k] && r[k] < hi) : (lo <= r[k] && r[k] <= hi);
    if (!in) return 0;
  }
  return 1;
}

static int sy_region_membership(uint32_t region, const double* r, const double* x) {
  const sy_region* g = &sy_regions[region];
  int all_hold = 1;
  uint32_t k;
  if (!g->available) return SY_UNDECIDED;
  for (k = g->row_begin; k < g->row_end; ++k) {
    const int sign = sy_row_sign(&sy_rows[k], x, r);
    if (sign > 0) return g->exact ? SY_OUTSIDE : SY_UNDECIDED;
    if (sign == 0) all_hold = 0;
  }
  return all_hold ? SY_INSIDE : SY_UNDECIDED;
}

uint32_t sy_mode_ref_dim(uint32_t mode) { return mode < sy_n_modes ? sy_modes[mode].ref_dim : 0u; }
const char* sy_mode_name(uint32_t mode) { return mode < sy_n_modes ? sy_modes[mode].name : ""; }

int sy_initial_membership(uint32_t mode, const double* r, const double* x) {
  const sy_mode* m;
  uint32_t j;
  if (mode >= sy_n_modes || !sy_finite_state(x)) return SY_UNDECIDED;
  m = &sy_modes[mode];
  for (j = 0; j < m->ref_dim; ++j)
    if (!isfinite(r[j])) return SY_UNDECIDED;
  if (m->initial == SY_NONE) return SY_UNDECIDED;
  return sy_region_membership(m->initial, r, x);
}

int sy_constraint_membership(uint32_t mode, const double* x) {
  if (mode >= sy_n_modes || !sy_finite_state(x)) return SY_UNDECIDED;
  if (sy_modes[mode].constraints == SY_NONE) return SY_INSIDE;
  return sy_region_membership(sy_modes[mode].constraints, 0, x);
}

int sy_reference_allowed(uint32_t mode, const double* r) {
  return mode < sy_n_modes && sy_box_contains(sy_modes[mode].references, r);
}

int sy_check_transition(uint32_t transition, const double* r_from, const double* r_to, const double* x) {
  const sy_transition* tr;
  const sy_mode* target;
  uint32_t j;
  if (transition >= sy_n_transitions || !sy_finite_state(x)) return SY_INVALID_INPUT;
  tr = &sy_transitions[transition];
  for (j = 0; j < sy_modes[tr->from].ref_dim; ++j)
    if (!isfinite(r_from[j])) return SY_INVALID_INPUT;
  for (j = 0; j < sy_modes[tr->to].ref_dim; ++j)
    if (!isfinite(r_to[j])) return SY_INVALID_INPUT;
  if (!sy_box_contains(tr->from_refs, r_from)) return SY_SOURCE_REFERENCE_OUTSIDE;
  if (!sy_box_contains(tr->to_refs, r_to)) return SY_TARGET_REFERENCE_OUTSIDE;
  target = &sy_modes[tr->to];
  if (target->initial == SY_NONE || !sy_regions[target->initial].available) return SY_GUARD_MISSING;
  return sy_region_membership(target->initial, r_to, x) == SY_INSIDE ? SY_PERMITTED : SY_NOT_IN_GUARD;
}

uint32_t sy_transition_from(uint32_t transition) {
  return transition < sy_n_transitions ? sy_transitions[transition].from : SY_NONE;
}
uint32_t sy_transition_to(uint32_t transition) {
  return transition < sy_n_transitions ? sy_transitions[transition].to : SY_NONE;
}

uint32_t sy_plan_mode(uint32_t step) { return step < sy_n_steps ? sy_plan_steps[step].mode : SY_NONE; }
const double* sy_plan_reference(uint32_t step) {
  return step < sy_n_steps ? sy_ref_values + sy_plan_steps[step].reference : 0;
}

int sy_check_plan_switch(uint32_t step, int rule, double time_in_step, const double* x) {
  const sy_mode* target;
  if (step >= sy_n_steps || !sy_finite_state(x) || isnan(time_in_step)) return SY_INVALID_INPUT;
  if (step + 1u == sy_n_steps) return SY_LAST_STEP;
  target = &sy_modes[sy_plan_steps[step + 1u].mode];
  if (target->initial == SY_NONE || !sy_regions[target->initial].available) return SY_GUARD_MISSING;
  if (rule == SY_AFTER_ENTRY_TIME && !(time_in_step >= sy_plan_switches[step].entry_upper)) return SY_TOO_EARLY;
  return sy_region_membership(target->initial, sy_ref_values + sy_plan_steps[step + 1u].reference, x) == SY_INSIDE
             ? SY_PERMITTED
             : SY_NOT_IN_GUARD;
}

int sy_plan_reset(sy_plan_executor* ex, int rule, double t0, const double* x0) {
  ex->step = 0u;
  ex->entered = t0;
  ex->rule = rule;
  if (sy_n_steps == 0u) return SY_UNDECIDED;
  return sy_initial_membership(sy_plan_steps[0].mode, sy_ref_values + sy_plan_steps[0].reference, x0);
}

sy_plan_report sy_plan_step(sy_plan_executor* ex, double t, const double* x) {
  sy_plan_report rep;
  const double in_step = t - ex->entered;
  rep.switched = 0;
  rep.step = ex->step;
  rep.overdue = 0;
  if (sy_n_steps == 0u) {
    rep.refusal = SY_INVALID_INPUT;
    rep.constraints = SY_UNDECIDED;
    return rep;
  }
  rep.constraints = sy_constraint_membership(sy_plan_steps[ex->step].mode, x);
  rep.refusal = sy_check_plan_switch(ex->step, ex->rule, in_step, x);
  if (rep.refusal == SY_PERMITTED) {
    ex->step += 1u;
    ex->entered = t;
    rep.switched = 1;
    rep.step = ex->step;
    return rep;
  }
  if (rep.refusal != SY_LAST_STEP && rep.refusal != SY_INVALID_INPUT)
    rep.overdue = in_step > sy_plan_switches[ex->step].entry_upper;
  return rep;
}
)C";

}  // namespace

CGuardCode dynamics_c_code(const std::vector<reach::SetpointMode>& modes, std::string_view name) {
  if (modes.empty()) throw std::invalid_argument("dynamics_c_code: expected at least one mode");
  const Eigen::Index n = modes.front().state_dim();
  CGuardCode code;
  const std::string stem = std::string(name) + "_dynamics";
  code.header = fmt::format(
      "/* Written by switchyard export --lang c --dynamics; docs/supervisor.md. Do not edit. */\n"
      "#ifndef SY_DYNAMICS_H\n#define SY_DYNAMICS_H\n\n#include <stdint.h>\n\n"
      "/* The closed-loop error dynamics of mode `mode` with reference r (disturbance zero): on the\n"
      " * tracked coordinates dx = A (x - x*(r)), x*(r) = offset + map r; on the free ones dx = 0. */\n"
      "void sy_error_rate(uint32_t mode, const double* r, const double* x, double* dx);\n\n#endif\n");
  std::string& c = code.source;
  c = fmt::format("/* Written by switchyard export --lang c --dynamics. Do not edit. */\n#include \"{}.h\"\n\n", stem);
  for (std::size_t i = 0; i < modes.size(); ++i) {
    const reach::SetpointMode& m = modes[i];
    if (m.state_dim() != n) throw std::invalid_argument("dynamics_c_code: the modes differ in state dimension");
    const auto k = static_cast<Eigen::Index>(m.tracked.size());
    c += fmt::format("static const uint32_t sy_tracked_{}[] = {{", i);
    for (Eigen::Index a = 0; a < k; ++a) c += fmt::format("{}u, ", m.tracked[static_cast<std::size_t>(a)]);
    c += k == 0 ? "0u};\n" : "};\n";
    c += fmt::format("static const double sy_A_{}[] = {{", i);
    for (Eigen::Index a = 0; a < k; ++a)
      for (Eigen::Index b = 0; b < k; ++b) c += c_double(m.dynamics.A(a, b)) + ", ";
    c += k == 0 ? "0.0};\n" : "};\n";
    c += fmt::format("static const double sy_offset_{}[] = {{", i);
    for (Eigen::Index a = 0; a < n; ++a) c += c_double(m.equilibrium_offset(a)) + ", ";
    c += "};\n";
    c += fmt::format("static const double sy_map_{}[] = {{", i);
    for (Eigen::Index a = 0; a < n; ++a)
      for (Eigen::Index b = 0; b < m.reference_dim(); ++b) c += c_double(m.equilibrium_map(a, b)) + ", ";
    c += m.reference_dim() == 0 ? "0.0};\n" : "};\n";
  }
  c += "typedef struct { uint32_t k, m; const uint32_t* tracked; const double *A, *offset, *map; } sy_linear_mode;\n";
  c += "static const sy_linear_mode sy_linear_modes[] = {\n";
  for (std::size_t i = 0; i < modes.size(); ++i)
    c += fmt::format("  {{{0}u, {1}u, sy_tracked_{2}, sy_A_{2}, sy_offset_{2}, sy_map_{2}}},\n", modes[i].tracked.size(),
                     modes[i].reference_dim(), i);
  c += "};\n\n";
  c += fmt::format("#define SY_N {}u\n#define SY_MODES {}u\n", n, modes.size());
  c += R"C(
void sy_error_rate(uint32_t mode, const double* r, const double* x, double* dx) {
  const sy_linear_mode* md;
  double e[SY_N];
  uint32_t a, b;
  for (a = 0; a < SY_N; ++a) dx[a] = 0.0;
  if (mode >= SY_MODES) return;
  md = &sy_linear_modes[mode];
  for (a = 0; a < md->k; ++a) {
    const uint32_t i = md->tracked[a];
    double star = md->offset[i];
    for (b = 0; b < md->m; ++b) star += md->map[i * md->m + b] * r[b];
    e[a] = x[i] - star;
  }
  for (a = 0; a < md->k; ++a) {
    double s = 0.0;
    for (b = 0; b < md->k; ++b) s += md->A[a * md->k + b] * e[b];
    dx[md->tracked[a]] = s;
  }
}
)C";
  return code;
}

CGuardCode guard_c_code(const sv::GuardTable& t, std::string_view name) {
  sv::validate(t);
  if (name.empty()) throw std::invalid_argument("guard_c_code: expected a file stem made of [A-Za-z0-9_]");
  for (char c : name)
    if (!((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_'))
      throw std::invalid_argument("guard_c_code: the file stem must be made of [A-Za-z0-9_]");
  std::string guard = "SWITCHYARD_" + std::string(name) + "_H";
  for (char& c : guard) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  CGuardCode code;
  std::string& h = code.header;
  h += fmt::format("/* Written by switchyard export --lang c (guard format {}); docs/supervisor.md. Do not edit. */\n",
                   sv::kGuardFormatVersion);
  h += fmt::format("#ifndef {0}\n#define {0}\n\n#include <stdint.h>\n\n", guard);
  h += fmt::format("#define SY_STATE_DIM {}u\n#define SY_MODE_COUNT {}u\n#define SY_TRANSITION_COUNT {}u\n#define SY_PLAN_LENGTH {}u\n",
                   t.state_dim, t.modes.size(), t.transitions.size(), t.plan_steps.size());
  h += R"H(#define SY_NONE 0xFFFFFFFFu

/* Membership (switchyard::supervisor::Membership). */
#define SY_INSIDE 0
#define SY_OUTSIDE 1
#define SY_UNDECIDED 2
/* Refusal (switchyard::supervisor::Refusal); SY_PERMITTED: the switch is proven safe now. */
#define SY_PERMITTED 0
#define SY_INVALID_INPUT 1
#define SY_SOURCE_REFERENCE_OUTSIDE 2
#define SY_TARGET_REFERENCE_OUTSIDE 3
#define SY_GUARD_MISSING 4
#define SY_NOT_IN_GUARD 5
#define SY_TOO_EARLY 6
#define SY_LAST_STEP 7
/* SwitchRule. */
#define SY_FIRST_ENTRY 0
#define SY_AFTER_ENTRY_TIME 1

/* x points to SY_STATE_DIM doubles, a reference of mode i to sy_mode_ref_dim(i) doubles. */
uint32_t sy_mode_ref_dim(uint32_t mode);
const char* sy_mode_name(uint32_t mode);
int sy_initial_membership(uint32_t mode, const double* r, const double* x);
int sy_constraint_membership(uint32_t mode, const double* x);
int sy_reference_allowed(uint32_t mode, const double* r);
int sy_check_transition(uint32_t transition, const double* r_from, const double* r_to, const double* x);
uint32_t sy_transition_from(uint32_t transition); /* SY_NONE when out of range */
uint32_t sy_transition_to(uint32_t transition);
int sy_check_plan_switch(uint32_t step, int rule, double time_in_step, const double* x);
uint32_t sy_plan_mode(uint32_t step);
const double* sy_plan_reference(uint32_t step);

typedef struct {
  uint32_t step;  /* active plan step */
  double entered; /* time it was entered */
  int rule;       /* SY_FIRST_ENTRY or SY_AFTER_ENTRY_TIME */
} sy_plan_executor;

typedef struct {
  int switched;    /* 1: moved to the next step at this call */
  uint32_t step;   /* active step after the call */
  int refusal;     /* why it did not switch */
  int constraints; /* x in X of the step active before the call */
  int overdue;     /* off-plan: past t* without the guard (reported, never a switch) */
} sy_plan_report;

/* Starts the plan; returns the membership of x0 in S_0(r_0) (the guarantee needs SY_INSIDE). */
int sy_plan_reset(sy_plan_executor* ex, int rule, double t0, const double* x0);
sy_plan_report sy_plan_step(sy_plan_executor* ex, double t, const double* x);

)H";
  h += fmt::format("#endif /* {} */\n", guard);

  std::string& c = code.source;
  c += fmt::format("/* Written by switchyard export --lang c (guard format {}); docs/supervisor.md. Do not edit. */\n",
                   sv::kGuardFormatVersion);
  c += fmt::format("#include \"{}.h\"\n\n#include <float.h>\n#include <math.h>\n\n", name);
  c += R"C(typedef struct { uint32_t coef, ref_count; double bound, ref_error; unsigned char strict; } sy_row;
typedef struct { uint32_t row_begin, row_end; unsigned char exact, available; } sy_region;
typedef struct { uint32_t begin, dim; unsigned char open; } sy_box;
typedef struct { const char* name; uint32_t ref_dim, references, initial, constraints; } sy_mode;
typedef struct { uint32_t from, to, from_refs, to_refs; double entry_lower, entry_upper; uint32_t default_to_ref; } sy_transition;
typedef struct { uint32_t mode, reference, allowed; } sy_plan_step_entry;
typedef struct { double entry_lower, entry_upper; } sy_plan_switch_entry;

)C";
  array(c, "double", "sy_coefficients", t.coefficients, [](double v) { return c_double(v); }, "0.0");
  array(c, "sy_row", "sy_rows", t.rows, [](const sv::GuardRow& r) {
    return fmt::format("{{{}u, {}u, {}, {}, {}}}", r.coef, r.ref_count, c_double(r.bound), c_double(r.ref_error), r.strict);
  }, "{0u, 0u, 0.0, 0.0, 0}");
  array(c, "sy_region", "sy_regions", t.regions, [](const sv::GuardRegion& g) {
    return fmt::format("{{{}u, {}u, {}, {}}}", g.row_begin, g.row_end, g.exact, g.available);
  }, "{0u, 0u, 0, 0}");
  array(c, "sy_box", "sy_boxes", t.boxes, [](const sv::GuardBox& b) { return fmt::format("{{{}u, {}u, {}}}", b.begin, b.dim, b.open); },
        "{0u, 0u, 0}");
  array(c, "double", "sy_box_lower", t.box_lower, [](double v) { return c_double(v); }, "0.0");
  array(c, "double", "sy_box_upper", t.box_upper, [](double v) { return c_double(v); }, "0.0");
  array(c, "double", "sy_ref_values", t.ref_values, [](double v) { return c_double(v); }, "0.0");
  array(c, "sy_mode", "sy_modes", t.modes, [](const sv::GuardMode& m) {
    return fmt::format("{{\"{}\", {}u, {}u, {}, {}}}", m.name, m.ref_dim, m.references, c_index(m.initial), c_index(m.constraints));
  }, "{\"\", 0u, 0u, SY_NONE, SY_NONE}");
  array(c, "sy_transition", "sy_transitions", t.transitions, [](const sv::GuardTransition& x) {
    return fmt::format("{{{}u, {}u, {}u, {}u, {}, {}, {}u}}", x.from, x.to, x.from_refs, x.to_refs, c_double(x.entry_lower),
                       c_double(x.entry_upper), x.default_to_ref);
  }, "{0u, 0u, 0u, 0u, 0.0, 0.0, 0u}");
  array(c, "sy_plan_step_entry", "sy_plan_steps", t.plan_steps, [](const sv::GuardPlanStep& s) {
    return fmt::format("{{{}u, {}u, {}u}}", s.mode, s.reference, s.allowed);
  }, "{0u, 0u, 0u}");
  array(c, "sy_plan_switch_entry", "sy_plan_switches", t.plan_switches, [](const sv::GuardPlanSwitch& s) {
    return fmt::format("{{{}, {}}}", c_double(s.entry_lower), c_double(s.entry_upper));
  }, "{0.0, 0.0}");
  c += kQueries;
  return code;
}

}  // namespace switchyard::graph
