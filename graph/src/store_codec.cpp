// The store's byte encodings (store_codec.hpp). Little-endian, doubles as their IEEE bits,
// sizes as u64; every decoder reads through Reader, which refuses to run past the end.

#include <switchyard/graph/store_codec.hpp>

#include <bit>
#include <cstring>
#include <limits>
#include <variant>

#include <fmt/format.h>

namespace switchyard::graph {

static_assert(std::endian::native == std::endian::little, "the store's encodings assume a little-endian machine");

namespace {

using Index = Eigen::Index;

class Writer {
 public:
  explicit Writer(std::string_view tag, std::size_t expected_bytes = 0) {
    out_.reserve(tag.size() + expected_bytes);
    out_.append(tag);
  }
  void u8(std::uint8_t v) { out_.push_back(static_cast<char>(v)); }
  void u64(std::uint64_t v) { out_.append(reinterpret_cast<const char*>(&v), sizeof v); }  // NOLINT: little-endian bytes
  void i64(std::int64_t v) { u64(static_cast<std::uint64_t>(v)); }
  void f64(double v) { u64(std::bit_cast<std::uint64_t>(v)); }
  void size(std::size_t n) { u64(static_cast<std::uint64_t>(n)); }
  // n, a bitmap of the entries whose bits are not all zero (-0.0 counts as non-zero), then
  // those entries: tubes of block-diagonal dynamics are two-thirds exact zeros.
  void doubles(const double* p, std::size_t n) {
    size(n);
    const std::size_t at = out_.size();
    out_.append((n + 7) / 8, '\0');
    for (std::size_t i = 0; i < n; ++i) {
      const auto bits = std::bit_cast<std::uint64_t>(p[i]);
      if (bits == 0) continue;
      out_[at + i / 8] = static_cast<char>(static_cast<unsigned char>(out_[at + i / 8]) | (1u << (i % 8)));
      u64(bits);
    }
  }
  void text(std::string_view s) {
    size(s.size());
    out_.append(s);
  }
  void vec(const Eigen::VectorXd& v) { doubles(v.data(), static_cast<std::size_t>(v.size())); }
  void mat(const Eigen::MatrixXd& m) {
    i64(m.rows());
    i64(m.cols());
    doubles(m.data(), static_cast<std::size_t>(m.size()));
  }
  void box(const Box& b) {
    vec(b.lower());
    vec(b.upper());
    u8(b.boundary() == Boundary::Open ? 1 : 0);
  }
  void zonotope(const Zonotope& z) {
    vec(z.center());
    mat(z.generators());
  }
  void product_set(const ProductSet& s) {
    i64(s.dim());
    size(s.blocks().size());
    for (const ProductSet::Entry& e : s.blocks()) {
      size(e.coords.size());
      for (Index c : e.coords) i64(c);
      u8(static_cast<std::uint8_t>(e.set.index()));
      std::visit(
          [&](const auto& set) {
            using T = std::decay_t<decltype(set)>;
            if constexpr (std::is_same_v<T, Box>) {
              box(set);
            } else if constexpr (std::is_same_v<T, Ball>) {
              vec(set.center());
              f64(set.radius());
              u8(set.boundary() == Boundary::Open ? 1 : 0);
            } else if constexpr (std::is_same_v<T, Zonotope>) {
              zonotope(set);
            } else {
              mat(set.A());
              vec(set.b());
              u8(set.boundary() == Boundary::Open ? 1 : 0);
            }
          },
          e.set);
    }
  }
  std::string take() { return std::move(out_); }

 private:
  std::string out_;
};

class Reader {
 public:
  Reader(std::string_view bytes, std::string_view tag, const char* what) : in_(bytes), what_(what) {
    if (in_.substr(0, tag.size()) != tag) fail("unknown tag");
    pos_ = tag.size();
  }
  [[noreturn]] void fail(const char* why) const {
    throw StoreFormatError(fmt::format("a stored {} is not one this switchyard wrote ({} at byte {} of {})", what_, why, pos_, in_.size()));
  }
  std::uint8_t u8() {
    need(1);
    return static_cast<std::uint8_t>(in_[pos_++]);
  }
  std::uint8_t flag() {
    const std::uint8_t v = u8();
    if (v > 1) fail("a flag that is neither 0 nor 1");
    return v;
  }
  std::uint64_t u64() {
    need(8);
    std::uint64_t v;
    std::memcpy(&v, in_.data() + pos_, 8);
    pos_ += 8;
    return v;
  }
  std::int64_t i64() { return static_cast<std::int64_t>(u64()); }
  double f64() { return std::bit_cast<double>(u64()); }
  // A count of items of `item_bytes` bytes each that must fit in the rest of the input.
  std::size_t count(std::size_t item_bytes) {
    const std::uint64_t n = u64();
    if (n > (in_.size() - pos_) / std::max<std::size_t>(item_bytes, 1)) fail("a length beyond the end");
    return static_cast<std::size_t>(n);
  }
  Index dim() {
    const std::int64_t d = i64();
    if (d < 0 || d > (1 << 20)) fail("a dimension out of range");
    return static_cast<Index>(d);
  }
  void doubles(double* p, std::size_t n) {
    if (u64() != n) fail("a size that disagrees with the shape");
    need((n + 7) / 8);
    const std::size_t mask = pos_;
    pos_ += (n + 7) / 8;
    for (std::size_t i = 0; i < n; ++i) {
      const bool set = (static_cast<unsigned char>(in_[mask + i / 8]) >> (i % 8)) & 1u;
      p[i] = set ? f64() : 0.0;
      if (set && std::bit_cast<std::uint64_t>(p[i]) == 0) fail("a zero marked as non-zero");
    }
    if (n % 8 != 0 && (static_cast<unsigned char>(in_[mask + n / 8]) >> (n % 8)) != 0) fail("bits set past the end of a bitmap");
  }
  std::string text() {
    const std::size_t n = count(1);
    std::string s(in_.substr(pos_, n));
    pos_ += n;
    return s;
  }
  Eigen::VectorXd vec() {
    Eigen::VectorXd v(static_cast<Index>(peek_count()));
    doubles(v.data(), static_cast<std::size_t>(v.size()));
    return v;
  }
  Eigen::MatrixXd mat() {
    const Index r = dim(), c = dim();
    if (static_cast<std::size_t>(r) * static_cast<std::size_t>(c) / 8 > in_.size() - pos_) fail("a shape beyond the end");
    Eigen::MatrixXd m(r, c);
    doubles(m.data(), static_cast<std::size_t>(r * c));
    return m;
  }
  Boundary boundary() { return flag() ? Boundary::Open : Boundary::Closed; }
  Box box() {
    Eigen::VectorXd lo = vec(), hi = vec();
    const Boundary b = boundary();
    // An encoded box was a valid one: a box the constructor refuses is bytes no encoder wrote.
    try {
      return Box(std::move(lo), std::move(hi), b);
    } catch (const std::invalid_argument&) {
      fail("an invalid box");
    }
  }
  std::optional<Box> optional_box() {
    if (!flag()) return std::nullopt;
    return box();
  }
  std::optional<Eigen::VectorXd> optional_vec() {
    if (!flag()) return std::nullopt;
    return vec();
  }
  void end() const {
    if (pos_ != in_.size()) fail("bytes after the end");
  }

 private:
  void need(std::size_t n) const {
    if (in_.size() - pos_ < n) fail("truncated");
  }
  // The next size, not consumed; at most 8 entries per remaining bitmap byte.
  std::size_t peek_count() {
    need(8);
    std::uint64_t n;
    std::memcpy(&n, in_.data() + pos_, 8);
    if (n / 8 > in_.size() - pos_ - 8) fail("a length beyond the end");
    return static_cast<std::size_t>(n);
  }
  std::string_view in_;
  std::size_t pos_ = 0;
  const char* what_;
};

template <class Plain>
void write_per_sample(Writer& w, const reach::PerSample<Plain>& p) {
  w.i64(p.rows());
  w.i64(p.cols());
  w.size(p.size());
  for (std::size_t s = 0; s < p.size(); ++s) {
    const auto m = p[s];
    w.doubles(m.data(), static_cast<std::size_t>(m.size()));
  }
}

template <class Plain>
reach::PerSample<Plain> read_per_sample(Reader& r) {
  const Index rows = r.dim(), cols = r.dim();
  if (Plain::ColsAtCompileTime == 1 && cols != 1) r.fail("a vector sample with more than one column");
  if (static_cast<std::size_t>(rows) * static_cast<std::size_t>(cols) > (std::size_t{1} << 20)) r.fail("a sample shape out of range");
  reach::PerSample<Plain> p(rows, cols);
  const std::size_t n = r.count(8 + static_cast<std::size_t>(rows * cols + 7) / 8);
  p.reserve(n);
  for (std::size_t s = 0; s < n; ++s) {
    auto m = p.push_back_zero();
    r.doubles(m.data(), static_cast<std::size_t>(rows * cols));
  }
  return p;
}

}  // namespace

std::uint64_t store_hash(std::string_view bytes, std::uint64_t seed) {
  // MurmurHash64A (Austin Appleby, public domain).
  constexpr std::uint64_t m = 0xc6a4a7935bd1e995ULL;
  constexpr int r = 47;
  std::uint64_t h = seed ^ (bytes.size() * m);
  const std::size_t blocks = bytes.size() / 8;
  for (std::size_t i = 0; i < blocks; ++i) {
    std::uint64_t k;
    std::memcpy(&k, bytes.data() + 8 * i, 8);
    k *= m;
    k ^= k >> r;
    k *= m;
    h ^= k;
    h *= m;
  }
  const std::size_t tail = bytes.size() & 7;
  if (tail != 0) {
    std::uint64_t k = 0;
    for (std::size_t i = 0; i < tail; ++i) k |= static_cast<std::uint64_t>(static_cast<unsigned char>(bytes[8 * blocks + i])) << (8 * i);
    h ^= k;
    h *= m;
  }
  h ^= h >> r;
  h *= m;
  h ^= h >> r;
  return h;
}

std::string mode_canonical_bytes(const reach::SetpointMode& mode) {
  Writer w("swmode1");
  w.box(mode.references);
  w.vec(mode.equilibrium_offset);
  w.mat(mode.equilibrium_map);
  w.size(mode.tracked.size());
  for (Index c : mode.tracked) w.i64(c);
  w.mat(mode.dynamics.A);
  w.mat(mode.dynamics.B);
  w.size(mode.dynamics.disturbance.size());
  for (const reach::DisturbancePiece& p : mode.dynamics.disturbance) {
    w.f64(p.until);
    w.zonotope(p.set);
  }
  w.product_set(mode.initial_base);
  w.mat(mode.initial_shift);
  w.product_set(mode.constraints);
  w.size(mode.state_names.size());
  for (const std::string& s : mode.state_names) w.u8(s.empty() ? 0 : 1);
  return w.take();
}

std::string settings_canonical_bytes(const BuildOptions& options, std::string_view code_version) {
  Writer w("swsettings1");
  w.u64(kResultFormatVersion);
  w.text(code_version);
  const reach::TubeOptions& t = options.tube;
  w.f64(t.step);
  w.f64(t.horizon);
  w.i64(t.max_order);
  w.u8(t.stop_when_converged ? 1 : 0);
  w.f64(t.convergence_tolerance);
  w.f64(t.disturbance_tolerance);
  w.i64(t.ball_generators);
  const reach::PairOptions& p = options.pair;
  w.u8(p.largest_product_when_not_product ? 1 : 0);
  w.f64(p.horizon);
  w.i64(p.grid_points);
  w.u64(p.grid_budget);
  w.f64(p.unbounded_cap);
  // keep_table is left out: it only decides what stays cached, never a result.
  return w.take();
}

namespace {

void write_std_vector(Writer& w, const std::vector<double>& v) { w.doubles(v.data(), v.size()); }

std::vector<double> read_std_vector(Reader& r) {
  const Eigen::VectorXd v = r.vec();
  return std::vector<double>(v.data(), v.data() + v.size());
}

void write_explanation(Writer& w, const reach::Explanation& e, const TextMap& text) {
  w.u8(static_cast<std::uint8_t>(e.set));
  w.text(text(e.inequality));
  w.i64(e.coordinate);
  w.i64(e.face);
  for (const auto* v : {&e.from_ref_lower, &e.from_ref_upper, &e.to_ref_lower, &e.to_ref_upper}) write_std_vector(w, *v);
  w.f64(e.time_lower);
  w.f64(e.time_upper);
  w.f64(e.margin);
  w.f64(e.cover_loss);
  w.u8(static_cast<std::uint8_t>(e.hint));
}

reach::Explanation read_explanation(Reader& r, const TextMap& text) {
  reach::Explanation e;
  const std::uint8_t set = r.u8();
  if (set > static_cast<std::uint8_t>(reach::DecidingSet::Horizon)) r.fail("an unknown deciding set");
  e.set = static_cast<reach::DecidingSet>(set);
  e.inequality = text(r.text());
  const std::int64_t coordinate = r.i64(), face = r.i64();
  if (coordinate < -1 || coordinate > (1 << 20) || face < -1 || face > (1 << 30)) r.fail("an index out of range");
  e.coordinate = static_cast<int>(coordinate);
  e.face = static_cast<int>(face);
  for (auto* v : {&e.from_ref_lower, &e.from_ref_upper, &e.to_ref_lower, &e.to_ref_upper}) *v = read_std_vector(r);
  e.time_lower = r.f64();
  e.time_upper = r.f64();
  e.margin = r.f64();
  e.cover_loss = r.f64();
  const std::uint8_t hint = r.u8();
  if (hint > static_cast<std::uint8_t>(reach::Hint::SplitStates)) r.fail("an unknown hint");
  e.hint = static_cast<reach::Hint>(hint);
  return e;
}

}  // namespace

std::string encode_pair_analysis(const reach::PairAnalysis& p, const TextMap& text) {
  Writer w("swpair2");
  w.u8(static_cast<std::uint8_t>(p.verdict));
  w.u8(static_cast<std::uint8_t>(p.shape));
  for (const std::optional<Box>* b : {&p.from_refs, &p.to_refs}) {
    w.u8(b->has_value() ? 1 : 0);
    if (b->has_value()) w.box(**b);
  }
  w.u8(p.largest_product ? 1 : 0);
  if (p.largest_product) {
    w.box(p.largest_product->first);
    w.box(p.largest_product->second);
  }
  w.f64(p.entry_lower);
  w.f64(p.entry_upper);
  w.u8(p.inside_at_t_star ? 1 : 0);
  w.text(text(p.reason));
  w.u8(p.witness ? 1 : 0);
  if (p.witness) w.vec(*p.witness);
  write_explanation(w, p.explanation, text);
  return w.take();
}

reach::PairAnalysis decode_pair_analysis(std::string_view bytes, const TextMap& text) {
  Reader r(bytes, "swpair2", "pair analysis");
  reach::PairAnalysis p;
  const std::uint8_t verdict = r.u8(), shape = r.u8();
  if (verdict > static_cast<std::uint8_t>(reach::Consistency::Unknown)) r.fail("an unknown verdict");
  if (shape > static_cast<std::uint8_t>(reach::ProductShape::Empty)) r.fail("an unknown shape");
  p.verdict = static_cast<reach::Consistency>(verdict);
  p.shape = static_cast<reach::ProductShape>(shape);
  p.from_refs = r.optional_box();
  p.to_refs = r.optional_box();
  if (r.flag()) {
    Box a = r.box();
    Box b = r.box();
    p.largest_product.emplace(std::move(a), std::move(b));
  }
  p.entry_lower = r.f64();
  p.entry_upper = r.f64();
  p.inside_at_t_star = r.flag() != 0;
  p.reason = text(r.text());
  p.witness = r.optional_vec();
  p.explanation = read_explanation(r, text);
  r.end();
  return p;
}

std::string encode_mode_tube(const reach::ModeTube& t) {
  // About the encoded size (every double non-zero), so that the string grows once.
  const auto per_sample = static_cast<std::size_t>(3 * t.k * t.k + 3 * t.k + 1);
  Writer w("swtube1", t.times.size() * (8 * per_sample + 64) + 4096);
  w.doubles(t.times.data(), t.times.size());
  w.u8(t.converged ? 1 : 0);
  w.text(t.initial_approximation);
  const reach::TubeOptions& o = t.options;
  w.f64(o.step);
  w.f64(o.horizon);
  w.i64(o.max_order);
  w.u8(o.stop_when_converged ? 1 : 0);
  w.f64(o.convergence_tolerance);
  w.f64(o.disturbance_tolerance);
  w.i64(o.ball_generators);
  w.i64(t.k);
  w.i64(t.m);
  w.size(t.tracked.size());
  for (Index c : t.tracked) w.i64(c);
  for (const Eigen::VectorXd* v : {&t.offset, &t.reference_origin, &t.center_offset, &t.center_offset_err}) w.vec(*v);
  w.mat(t.E);
  w.mat(t.S);
  w.vec(t.y0_center);
  w.mat(t.y0_generators);
  write_per_sample(w, t.phi_mid);
  write_per_sample(w, t.phi_rad);
  write_per_sample(w, t.v_center);
  write_per_sample(w, t.v_box);
  write_per_sample(w, t.phi_seg_extra);
  write_per_sample(w, t.v_seg_extra);
  w.u8(t.zero_disturbance_admissible ? 1 : 0);
  return w.take();
}

reach::ModeTube decode_mode_tube(std::string_view bytes, const std::string& mode_name) {
  Reader r(bytes, "swtube1", "tube");
  reach::ModeTube t;
  t.mode_name = mode_name;
  const Eigen::VectorXd times = r.vec();
  t.times.assign(times.data(), times.data() + times.size());
  t.converged = r.flag() != 0;
  t.initial_approximation = r.text();
  reach::TubeOptions& o = t.options;
  o.step = r.f64();
  o.horizon = r.f64();
  auto small_int = [&r] {
    const std::int64_t v = r.i64();
    if (v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max()) r.fail("an integer out of range");
    return static_cast<int>(v);
  };
  o.max_order = small_int();
  o.stop_when_converged = r.flag() != 0;
  o.convergence_tolerance = r.f64();
  o.disturbance_tolerance = r.f64();
  o.ball_generators = small_int();
  t.k = r.dim();
  t.m = r.dim();
  t.tracked.resize(r.count(8));
  for (Index& c : t.tracked) c = r.dim();
  for (Eigen::VectorXd* v : {&t.offset, &t.reference_origin, &t.center_offset, &t.center_offset_err}) *v = r.vec();
  t.E = r.mat();
  t.S = r.mat();
  t.y0_center = r.vec();
  t.y0_generators = r.mat();
  t.phi_mid = read_per_sample<Eigen::MatrixXd>(r);
  t.phi_rad = read_per_sample<Eigen::MatrixXd>(r);
  t.v_center = read_per_sample<Eigen::VectorXd>(r);
  t.v_box = read_per_sample<Eigen::VectorXd>(r);
  t.phi_seg_extra = read_per_sample<Eigen::MatrixXd>(r);
  t.v_seg_extra = read_per_sample<Eigen::VectorXd>(r);
  t.zero_disturbance_admissible = r.flag() != 0;
  r.end();
  const std::size_t n = t.times.size();
  if (t.phi_mid.size() != n || t.phi_rad.size() != n || t.v_center.size() != n || t.v_box.size() != n ||
      static_cast<Index>(t.tracked.size()) != t.k)
    r.fail("per-sample sizes that disagree");
  t.clear_cache();
  return t;
}

}  // namespace switchyard::graph
