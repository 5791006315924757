// 3-D scenes: geometry projected on the CPU with an orthographic camera, rasterised by OSMesa
// (legacy OpenGL, 2x2 supersampled), labels drawn by Cairo with the same projection.
#include <switchyard/render/figure.hpp>
#include <switchyard/render/scene3d.hpp>

#include "figure_internal.hpp"
#include "text_layout.hpp"

#include <GL/gl.h>
#include <GL/osmesa.h>
#include <cairo.h>
#include <fmt/format.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cstring>
#include <cmath>
#include <limits>
#include <mutex>
#include <numbers>
#include <stdexcept>
#include <utility>

namespace switchyard::render {

void add_line(Scene3D& s, std::vector<Eigen::Vector3d> points, Color c, double width, std::string label) {
  s.lines.push_back(Line3D{std::move(points), c, width, false, std::move(label)});
}
void add_tube(Scene3D& s, std::vector<Eigen::Vector3d> points, Color c, double diameter, std::string label) {
  s.lines.push_back(Line3D{std::move(points), c, diameter, true, std::move(label)});
}
void add_box(Scene3D& s, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, Color fill, Color edge,
             std::string label) {
  if (!(lo.array() <= hi.array()).all())
    throw std::invalid_argument("add_box: expected lo <= hi in every coordinate");
  add_prism(s, {{lo.x(), lo.y()}, {hi.x(), lo.y()}, {hi.x(), hi.y()}, {lo.x(), hi.y()}}, {0, 1}, lo.z(), hi.z(),
            fill, edge, std::move(label));
}
void add_prism(Scene3D& s, std::vector<Eigen::Vector2d> base, std::array<int, 2> base_axes, double lo, double hi,
               Color fill, Color edge, std::string label) {
  if (base.size() < 3) throw std::invalid_argument("add_prism: expected a base of at least 3 points");
  if (base_axes[0] == base_axes[1] || base_axes[0] < 0 || base_axes[0] > 2 || base_axes[1] < 0 || base_axes[1] > 2)
    throw std::invalid_argument("add_prism: expected two different base axes in {0, 1, 2}");
  if (!(lo <= hi)) throw std::invalid_argument("add_prism: expected lo <= hi");
  Prism3D p;
  p.base = std::move(base);
  p.base_axes = base_axes;
  p.extrude_lo = lo;
  p.extrude_hi = hi;
  p.fill = fill;
  p.edge = edge;
  p.label = std::move(label);
  s.prisms.push_back(std::move(p));
}
void add_point(Scene3D& s, const Eigen::Vector3d& at, Color c, double size, std::string label) {
  s.points.push_back(Point3D{at, c, size, std::move(label)});
}

std::array<std::array<double, 2>, 3> scene_limits(const Scene3D& s) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  std::array<std::array<double, 2>, 3> b{{{inf, -inf}, {inf, -inf}, {inf, -inf}}};
  const auto add = [&](int a, double v) {
    if (std::isfinite(v)) {
      b[static_cast<std::size_t>(a)][0] = std::min(b[static_cast<std::size_t>(a)][0], v);
      b[static_cast<std::size_t>(a)][1] = std::max(b[static_cast<std::size_t>(a)][1], v);
    }
  };
  for (const Line3D& l : s.lines)
    for (const auto& p : l.points)
      if (p.allFinite())
        for (int a = 0; a < 3; ++a) add(a, p[a]);
  for (const Point3D& p : s.points)
    for (int a = 0; a < 3; ++a) add(a, p.at[a]);
  for (const Prism3D& p : s.prisms) {
    const int c = 3 - p.base_axes[0] - p.base_axes[1];
    add(c, p.extrude_lo);
    add(c, p.extrude_hi);
    for (const auto& q : p.base) {
      add(p.base_axes[0], q.x());
      add(p.base_axes[1], q.y());
    }
  }
  std::array<std::array<double, 2>, 3> out{};
  for (std::size_t a = 0; a < 3; ++a) {
    if (s.limits[a]) {
      out[a] = *s.limits[a];
      if (!(out[a][1] > out[a][0]))
        throw std::invalid_argument(fmt::format("Scene3D: expected limits lo < hi on axis {}", a));
    } else if (b[a][0] <= b[a][1]) {
      const double pad = 0.02 * (b[a][1] - b[a][0]);
      const Range r = nice_range(b[a][0] - pad, b[a][1] + pad, 5);
      out[a] = {r.lo, r.hi};
    } else {
      out[a] = {0.0, 1.0};
    }
  }
  return out;
}

namespace {

constexpr double kPi = std::numbers::pi;
constexpr int kSS = 2;  // supersampling factor per axis

/// Maps data points to pixels (x right, y down from the top-left) and a depth (larger = nearer).
struct Projector {
  std::array<std::array<double, 2>, 3> lim{};
  Eigen::Vector3d mid, half;  // normalisation: (p - mid) / half in [-h, h]
  Eigen::Vector3d r, u, d;    // view basis
  double s = 1.0, cx = 0.0, cy = 0.0;

  Eigen::Vector3d norm(const Eigen::Vector3d& p) const { return (p - mid).cwiseQuotient(half); }
  Eigen::Vector3d from_norm(const Eigen::Vector3d& q) const { return screen_n(q); }
  Eigen::Vector3d screen_n(const Eigen::Vector3d& q) const {
    return {cx + s * r.dot(q), cy - s * u.dot(q), s * d.dot(q)};
  }
  Eigen::Vector3d screen(const Eigen::Vector3d& p) const { return screen_n(norm(p)); }
  Eigen::Vector3d box_half() const {  // extent of the normalised box
    return (Eigen::Vector3d(lim[0][1] - lim[0][0], lim[1][1] - lim[1][0], lim[2][1] - lim[2][0]) * 0.5)
        .cwiseQuotient(half);
  }
};

Projector make_projector(const Scene3D& sc, const Camera& cam, double W, double H) {
  Projector P;
  P.lim = scene_limits(sc);
  Eigen::Vector3d h;
  for (int a = 0; a < 3; ++a) {
    const auto& l = P.lim[static_cast<std::size_t>(a)];
    P.mid[a] = 0.5 * (l[0] + l[1]);
    h[a] = 0.5 * (l[1] - l[0]);
  }
  P.half = sc.equal_aspect ? Eigen::Vector3d::Constant(h.maxCoeff()) : h;
  const double az = cam.azimuth * kPi / 180.0, el = std::clamp(cam.elevation, -89.9, 89.9) * kPi / 180.0;
  P.d = Eigen::Vector3d(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
  P.r = Eigen::Vector3d(-std::sin(az), std::cos(az), 0.0);
  P.u = P.d.cross(P.r);
  const Eigen::Vector3d bh = P.box_half();
  double ex = 0.0, ey = 0.0;
  for (int k = 0; k < 8; ++k) {
    const Eigen::Vector3d q((k & 1) ? bh.x() : -bh.x(), (k & 2) ? bh.y() : -bh.y(), (k & 4) ? bh.z() : -bh.z());
    ex = std::max(ex, std::abs(P.r.dot(q)));
    ey = std::max(ey, std::abs(P.u.dot(q)));
  }
  // room for the tick labels and axis titles around the box
  const double mx = 0.14 * W + 10.0, my = 0.11 * H + 8.0;
  P.s = std::max(1e-6, std::min((W - 2 * mx) / (2 * ex), (H - 2 * my) / (2 * ey)));
  P.cx = 0.5 * W;
  P.cy = 0.5 * H;
  return P;
}

Eigen::Vector3d light_dir() { return Eigen::Vector3d(-0.35, 0.55, 1.0).normalized(); }

Color shade(Color c, const Eigen::Vector3d& n, double ambient = 0.35) {
  const Eigen::Vector3d l = light_dir();
  const double diff = std::max(0.0, n.dot(l));
  const Eigen::Vector3d hv = (l + Eigen::Vector3d(0, 0, 1)).normalized();
  const double spec = 0.25 * std::pow(std::max(0.0, n.dot(hv)), 24.0);
  const double k = ambient + (1.0 - ambient) * diff;
  return Color{std::min(1.0, c.r * k + spec), std::min(1.0, c.g * k + spec), std::min(1.0, c.b * k + spec), c.a};
}

struct GlVertex {
  Eigen::Vector3d p;  // supersampled pixels, y up, depth
  Color c;
};

void emit(const GlVertex& v) {
  glColor4d(v.c.r, v.c.g, v.c.b, v.c.a);
  glVertex3d(v.p.x(), v.p.y(), v.p.z());
}

/// Sutherland-Hodgman clip of a polygon against [x0,x1] x [y0,y1] (coordinates pre-clamped).
std::vector<Eigen::Vector2d> clip_polygon(std::vector<Eigen::Vector2d> poly, double x0, double x1, double y0, double y1) {
  for (auto& p : poly) {
    p.x() = std::clamp(p.x(), x0 - 1e300, x1 + 1e300);
    if (std::isinf(p.x())) p.x() = p.x() > 0 ? x1 : x0;
    if (std::isinf(p.y())) p.y() = p.y() > 0 ? y1 : y0;
  }
  const auto clip = [](const std::vector<Eigen::Vector2d>& in, int axis, double bound, bool keep_below) {
    std::vector<Eigen::Vector2d> out;
    const auto inside = [&](const Eigen::Vector2d& p) { return keep_below ? p[axis] <= bound : p[axis] >= bound; };
    for (std::size_t i = 0; i < in.size(); ++i) {
      const Eigen::Vector2d& a = in[i];
      const Eigen::Vector2d& b = in[(i + 1) % in.size()];
      const bool ia = inside(a), ib = inside(b);
      if (ia) out.push_back(a);
      if (ia != ib) {
        const double t = (bound - a[axis]) / (b[axis] - a[axis]);
        out.push_back(a + t * (b - a));
      }
    }
    return out;
  };
  poly = clip(poly, 0, x0, false);
  if (!poly.empty()) poly = clip(poly, 0, x1, true);
  if (!poly.empty()) poly = clip(poly, 1, y0, false);
  if (!poly.empty()) poly = clip(poly, 1, y1, true);
  return poly;
}

struct Face {
  std::vector<GlVertex> v;
  double depth = 0.0;
};

class Renderer {
 public:
  Renderer(const Scene3D& sc, const Projector& P, int W, int H, double px_per_pt)
      : sc_(sc), P_(P), W_(W), H_(H), k_(px_per_pt * kSS) {}

  /// Supersampled GL coordinates of a data point.
  Eigen::Vector3d gl(const Eigen::Vector3d& p) const { return gl_n(P_.norm(p)); }
  Eigen::Vector3d gl_n(const Eigen::Vector3d& q) const {
    const Eigen::Vector3d s = P_.screen_n(q);
    return {s.x() * kSS, (H_ - s.y()) * kSS, s.z() * kSS};
  }

  void draw() {
    walls();
    for (const Line3D& l : sc_.lines) {
      if (l.tube) tube(l);
      else line(l);
    }
    for (const Point3D& p : sc_.points) sphere(gl(p.at), 0.5 * p.size * k_, p.color);
    prisms();
  }

 private:
  void walls() {
    const Eigen::Vector3d bh = P_.box_half();
    // the wall of axis a lies on the far side from the viewer
    glEnable(GL_POLYGON_OFFSET_FILL);
    glPolygonOffset(1.0f, 4.0f);
    for (int a = 0; a < 3; ++a) {
      const double w = P_.d[a] > 0 ? -bh[a] : bh[a];
      const int b = (a + 1) % 3, c = (a + 2) % 3;
      std::array<Eigen::Vector3d, 4> q;
      for (int k = 0; k < 4; ++k) {
        q[static_cast<std::size_t>(k)][a] = w;
        q[static_cast<std::size_t>(k)][b] = (k == 1 || k == 2) ? bh[b] : -bh[b];
        q[static_cast<std::size_t>(k)][c] = (k >= 2) ? bh[c] : -bh[c];
      }
      glBegin(GL_QUADS);
      glColor4d(0.955, 0.955, 0.955, 1.0);
      for (const auto& v : q) {
        const Eigen::Vector3d g = gl_n(v);
        glVertex3d(g.x(), g.y(), g.z());
      }
      glEnd();
    }
    glDisable(GL_POLYGON_OFFSET_FILL);
    // grid lines at the ticks, then the wall outlines
    glLineWidth(static_cast<GLfloat>(std::max(1.0, 0.5 * k_)));
    glBegin(GL_LINES);
    glColor4d(0.80, 0.80, 0.80, 1.0);
    if (sc_.grid) {
      for (int a = 0; a < 3; ++a) {
        const double w = P_.d[a] > 0 ? -bh[a] : bh[a];
        for (int t = 1; t <= 2; ++t) {
          const int b = (a + t) % 3;       // the axis whose ticks give lines
          const int c = 3 - a - b;         // the direction the lines run
          for (double v : ticks(Range{P_.lim[static_cast<std::size_t>(b)][0], P_.lim[static_cast<std::size_t>(b)][1]}, 5)) {
            Eigen::Vector3d p0, p1;
            p0[a] = p1[a] = w;
            p0[b] = p1[b] = (v - P_.mid[b]) / P_.half[b];
            p0[c] = -bh[c];
            p1[c] = bh[c];
            const Eigen::Vector3d g0 = gl_n(p0), g1 = gl_n(p1);
            glVertex3d(g0.x(), g0.y(), g0.z());
            glVertex3d(g1.x(), g1.y(), g1.z());
          }
        }
      }
    }
    glEnd();
    glLineWidth(static_cast<GLfloat>(std::max(1.0, 0.8 * k_)));
    glBegin(GL_LINES);
    glColor4d(0.35, 0.35, 0.35, 1.0);
    for (int a = 0; a < 3; ++a) {
      const double w = P_.d[a] > 0 ? -bh[a] : bh[a];
      const int b = (a + 1) % 3, c = (a + 2) % 3;
      for (int e = 0; e < 4; ++e) {
        Eigen::Vector3d p0, p1;
        p0[a] = p1[a] = w;
        if (e < 2) {
          p0[b] = p1[b] = e == 0 ? -bh[b] : bh[b];
          p0[c] = -bh[c];
          p1[c] = bh[c];
        } else {
          p0[c] = p1[c] = e == 2 ? -bh[c] : bh[c];
          p0[b] = -bh[b];
          p1[b] = bh[b];
        }
        const Eigen::Vector3d g0 = gl_n(p0), g1 = gl_n(p1);
        glVertex3d(g0.x(), g0.y(), g0.z());
        glVertex3d(g1.x(), g1.y(), g1.z());
      }
    }
    glEnd();
  }

  void line(const Line3D& l) {
    glLineWidth(static_cast<GLfloat>(std::max(1.0, l.width * k_)));
    glColor4d(l.color.r, l.color.g, l.color.b, 1.0);
    bool open = false;
    for (const auto& p : l.points) {
      if (!p.allFinite()) {
        if (open) glEnd();
        open = false;
        continue;
      }
      if (!open) glBegin(GL_LINE_STRIP);
      open = true;
      const Eigen::Vector3d g = gl(p);
      glVertex3d(g.x(), g.y(), g.z());
    }
    if (open) glEnd();
  }

  void tube(const Line3D& l) {
    std::vector<Eigen::Vector3d> run;
    for (const auto& p : l.points) {
      if (!p.allFinite()) {
        tube_run(run, l);
        run.clear();
        continue;
      }
      const Eigen::Vector3d g = gl(p);
      if (run.empty() || (g - run.back()).norm() > 1e-6) run.push_back(g);
    }
    tube_run(run, l);
  }

  void tube_run(const std::vector<Eigen::Vector3d>& pts, const Line3D& l) {
    const double rad = 0.5 * l.width * k_;
    if (pts.size() < 2 || rad <= 0.0) return;
    constexpr int kSides = 14;
    const std::size_t n = pts.size();
    std::vector<Eigen::Vector3d> tan(n);
    for (std::size_t i = 0; i < n; ++i) {
      const Eigen::Vector3d a = i > 0 ? (pts[i] - pts[i - 1]).normalized() : Eigen::Vector3d::Zero();
      const Eigen::Vector3d b = i + 1 < n ? (pts[i + 1] - pts[i]).normalized() : Eigen::Vector3d::Zero();
      Eigen::Vector3d t = a + b;
      if (t.norm() < 1e-9) t = b.norm() > 0 ? b : a;
      tan[i] = t.normalized();
    }
    // parallel-transported frame
    Eigen::Vector3d nrm = tan[0].unitOrthogonal();
    std::vector<std::array<Eigen::Vector3d, 2>> frames(n);
    for (std::size_t i = 0; i < n; ++i) {
      nrm = (nrm - nrm.dot(tan[i]) * tan[i]);
      if (nrm.norm() < 1e-9) nrm = tan[i].unitOrthogonal();
      nrm.normalize();
      frames[i] = {nrm, tan[i].cross(nrm)};
    }
    const auto ring = [&](std::size_t i, int k, Eigen::Vector3d& pos, Eigen::Vector3d& nn) {
      const double th = 2.0 * kPi * k / kSides;
      nn = std::cos(th) * frames[i][0] + std::sin(th) * frames[i][1];
      pos = pts[i] + rad * nn;
    };
    for (std::size_t i = 0; i + 1 < n; ++i) {
      glBegin(GL_QUAD_STRIP);
      for (int k = 0; k <= kSides; ++k) {
        Eigen::Vector3d p, nn;
        ring(i, k, p, nn);
        emit({p, shade(l.color, nn)});
        ring(i + 1, k, p, nn);
        emit({p, shade(l.color, nn)});
      }
      glEnd();
    }
    for (std::size_t end : {std::size_t{0}, n - 1}) {
      const Eigen::Vector3d capn = end == 0 ? Eigen::Vector3d(-tan[0]) : Eigen::Vector3d(tan[n - 1]);
      glBegin(GL_TRIANGLE_FAN);
      emit({pts[end], shade(l.color, capn)});
      for (int k = 0; k <= kSides; ++k) {
        Eigen::Vector3d p, nn;
        ring(end, k, p, nn);
        emit({p, shade(l.color, capn)});
      }
      glEnd();
    }
  }

  void sphere(const Eigen::Vector3d& c, double rad, Color col) {
    if (!c.allFinite() || rad <= 0.0) return;
    constexpr int kLat = 8, kLon = 14;
    for (int i = 0; i < kLat; ++i) {
      glBegin(GL_QUAD_STRIP);
      for (int j = 0; j <= kLon; ++j) {
        for (int di = 0; di < 2; ++di) {
          const double th = kPi * (i + di) / kLat - 0.5 * kPi;
          const double ph = 2.0 * kPi * j / kLon;
          const Eigen::Vector3d nn(std::cos(th) * std::cos(ph), std::cos(th) * std::sin(ph), std::sin(th));
          emit({c + rad * nn, shade(col, nn, 0.3)});
        }
      }
      glEnd();
    }
  }

  void prisms() {
    std::vector<Face> translucent;
    glLineWidth(1.0f);
    for (const Prism3D& pr : sc_.prisms) {
      const int a0 = pr.base_axes[0], a1 = pr.base_axes[1], ac = 3 - a0 - a1;
      const auto& L = P_.lim;
      const std::vector<Eigen::Vector2d> base =
          clip_polygon(pr.base, L[static_cast<std::size_t>(a0)][0], L[static_cast<std::size_t>(a0)][1],
                       L[static_cast<std::size_t>(a1)][0], L[static_cast<std::size_t>(a1)][1]);
      const double lo = std::max(pr.extrude_lo, L[static_cast<std::size_t>(ac)][0]);
      const double hi = std::min(pr.extrude_hi, L[static_cast<std::size_t>(ac)][1]);
      if (base.size() < 3 || lo > hi) continue;
      const auto point = [&](const Eigen::Vector2d& q, double z) {
        Eigen::Vector3d p;
        p[a0] = q.x();
        p[a1] = q.y();
        p[ac] = z;
        return gl(p);
      };
      std::vector<std::vector<Eigen::Vector3d>> faces;
      std::vector<Eigen::Vector3d> bot, top;
      for (const auto& q : base) {
        bot.push_back(point(q, lo));
        top.push_back(point(q, hi));
      }
      faces.push_back(bot);
      faces.push_back(top);
      for (std::size_t i = 0; i < base.size(); ++i) {
        const std::size_t j = (i + 1) % base.size();
        faces.push_back({bot[i], bot[j], top[j], top[i]});
      }
      for (const auto& f : faces) {
        Eigen::Vector3d nn = (f[1] - f[0]).cross(f[2] - f[0]);
        if (nn.norm() < 1e-12) continue;
        nn.normalize();
        const double k = 0.82 + 0.18 * std::abs(nn.dot(light_dir()));
        const Color c{pr.fill.r * k, pr.fill.g * k, pr.fill.b * k, pr.fill.a};
        Face face;
        for (const auto& v : f) {
          face.v.push_back({v, c});
          face.depth += v.z();
        }
        face.depth /= static_cast<double>(f.size());
        if (pr.fill.a >= 1.0) {
          glBegin(GL_POLYGON);
          for (const auto& v : face.v) emit(v);
          glEnd();
        } else if (pr.fill.a > 0.0) {
          translucent.push_back(std::move(face));
        }
      }
      // edges (a clipped side is still outlined: it is where the view ends)
      if (pr.edge.a > 0.0) {
        glLineWidth(static_cast<GLfloat>(std::max(1.0, pr.edge_width * k_)));
        glColor4d(pr.edge.r, pr.edge.g, pr.edge.b, 1.0);
        for (const auto* ring : {&bot, &top}) {
          glBegin(GL_LINE_LOOP);
          for (const auto& v : *ring) glVertex3d(v.x(), v.y(), v.z());
          glEnd();
        }
        glBegin(GL_LINES);
        for (std::size_t i = 0; i < base.size(); ++i) {
          glVertex3d(bot[i].x(), bot[i].y(), bot[i].z());
          glVertex3d(top[i].x(), top[i].y(), top[i].z());
        }
        glEnd();
      }
    }
    // back to front, blended, tested against the opaque depth but not written
    std::stable_sort(translucent.begin(), translucent.end(), [](const Face& x, const Face& y) { return x.depth < y.depth; });
    glEnable(GL_BLEND);
    glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    glDepthMask(GL_FALSE);
    for (const Face& f : translucent) {
      glBegin(GL_POLYGON);
      for (const auto& v : f.v) emit(v);
      glEnd();
    }
    glDepthMask(GL_TRUE);
    glDisable(GL_BLEND);
  }

  const Scene3D& sc_;
  const Projector& P_;
  int W_, H_;
  double k_;  // supersampled pixels per point
};

std::mutex& gl_mutex() {
  static std::mutex m;
  return m;
}

Image render_with(const Scene3D& sc, const Projector& P, int W, int H, double px_per_pt, Color bg) {
  if (W < 1 || H < 1 || W > 8192 || H > 8192)
    throw std::invalid_argument(fmt::format("render_scene: expected a size in [1, 8192]^2, got {} x {}", W, H));
  const int W2 = W * kSS, H2 = H * kSS;
  std::vector<unsigned char> buf(static_cast<std::size_t>(W2) * static_cast<std::size_t>(H2) * 4);
  std::lock_guard<std::mutex> lock(gl_mutex());
  OSMesaContext ctx = OSMesaCreateContextExt(OSMESA_RGBA, 24, 0, 0, nullptr);
  if (ctx == nullptr) throw std::runtime_error("render_scene: cannot create an OSMesa context");
  if (!OSMesaMakeCurrent(ctx, buf.data(), GL_UNSIGNED_BYTE, W2, H2)) {
    OSMesaDestroyContext(ctx);
    throw std::runtime_error("render_scene: OSMesaMakeCurrent failed");
  }
  glViewport(0, 0, W2, H2);
  glMatrixMode(GL_PROJECTION);
  glLoadIdentity();
  const double Z = 8.0 * P.s * kSS + 100.0;
  glOrtho(0.0, W2, 0.0, H2, -Z, Z);
  glMatrixMode(GL_MODELVIEW);
  glLoadIdentity();
  glClearColor(static_cast<GLclampf>(bg.r), static_cast<GLclampf>(bg.g), static_cast<GLclampf>(bg.b), 1.0f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LEQUAL);
  glShadeModel(GL_SMOOTH);
  glDisable(GL_CULL_FACE);
  glDisable(GL_LIGHTING);
  Renderer(sc, P, W, H, px_per_pt).draw();
  glFinish();
  OSMesaDestroyContext(ctx);
  // box-filter down and flip (GL rows start at the bottom)
  Image img;
  img.width = W;
  img.height = H;
  img.rgba.resize(static_cast<std::size_t>(W) * static_cast<std::size_t>(H) * 4);
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x)
      for (int c = 0; c < 3; ++c) {
        unsigned sum = 0;
        for (int dy = 0; dy < kSS; ++dy)
          for (int dx = 0; dx < kSS; ++dx) {
            const int gy = (H - 1 - y) * kSS + dy, gx = x * kSS + dx;
            sum += buf[(static_cast<std::size_t>(gy) * static_cast<std::size_t>(W2) + static_cast<std::size_t>(gx)) * 4 +
                       static_cast<std::size_t>(c)];
          }
        img.rgba[(static_cast<std::size_t>(y) * static_cast<std::size_t>(W) + static_cast<std::size_t>(x)) * 4 +
                 static_cast<std::size_t>(c)] = static_cast<std::uint8_t>((sum + kSS * kSS / 2) / (kSS * kSS));
      }
  for (std::size_t i = 3; i < img.rgba.size(); i += 4) img.rgba[i] = 255;
  return img;
}

}  // namespace

Image render_scene(const Scene3D& s, const Camera& cam, int width, int height, double px_per_pt, Color background) {
  const Projector P = make_projector(s, cam, width, height);
  return render_with(s, P, width, height, px_per_pt, background);
}

Eigen::Vector3d project_point(const Scene3D& s, const Camera& cam, int width, int height, const Eigen::Vector3d& p) {
  return make_projector(s, cam, width, height).screen(p);
}

namespace detail {

void draw_scene_panel(cairo_t* cr, const Scene3D& sc, const Camera& cam, double x, double y, double w, double h,
                      double px_per_pt, const Figure& fig, double legend_x, double legend_w) {
  const int W = std::max(1, static_cast<int>(std::lround(w * px_per_pt)));
  const int H = std::max(1, static_cast<int>(std::lround(h * px_per_pt)));
  const double kx = w / W, ky = h / H;  // points per pixel
  const Projector P = make_projector(sc, cam, W, H);
  const Image img = render_with(sc, P, W, H, px_per_pt, fig.background);
  cairo_surface_t* surf = cairo_image_surface_create(CAIRO_FORMAT_RGB24, W, H);
  cairo_surface_flush(surf);
  unsigned char* data = cairo_image_surface_get_data(surf);
  const int stride = cairo_image_surface_get_stride(surf);
  for (int j = 0; j < H; ++j)
    for (int i = 0; i < W; ++i) {
      const std::size_t k = (static_cast<std::size_t>(j) * static_cast<std::size_t>(W) + static_cast<std::size_t>(i)) * 4;
      const std::uint32_t px = 0xFF000000u | (static_cast<std::uint32_t>(img.rgba[k]) << 16) |
                               (static_cast<std::uint32_t>(img.rgba[k + 1]) << 8) | img.rgba[k + 2];
      std::memcpy(data + static_cast<std::ptrdiff_t>(j) * stride + 4 * i, &px, 4);
    }
  cairo_surface_mark_dirty(surf);
  cairo_save(cr);
  cairo_translate(cr, x, y);
  cairo_scale(cr, kx, ky);
  cairo_set_source_surface(cr, surf, 0, 0);
  cairo_pattern_set_filter(cairo_get_source(cr), CAIRO_FILTER_GOOD);
  cairo_rectangle(cr, 0, 0, W, H);
  cairo_fill(cr);
  cairo_restore(cr);
  cairo_surface_destroy(surf);

  // --- axis labels, projected with the same camera -----------------------------------------
  const double fs = fig.font_size;
  const auto to_pt = [&](const Eigen::Vector3d& q) { return Eigen::Vector2d(x + P.screen_n(q).x() * kx, y + P.screen_n(q).y() * ky); };
  const Eigen::Vector3d bh = P.box_half();
  const Eigen::Vector2d centre = to_pt(Eigen::Vector3d::Zero());
  const double zbot = cam.elevation >= 0 ? -bh.z() : bh.z();
  // edges: x along the front-bottom, y along the other front-bottom, z the leftmost vertical
  std::array<std::array<Eigen::Vector3d, 2>, 3> edge;
  {
    const double ys = P.d.y() > 0 ? bh.y() : -bh.y();
    const double xs = P.d.x() > 0 ? bh.x() : -bh.x();
    edge[0] = {Eigen::Vector3d(-bh.x(), ys, zbot), Eigen::Vector3d(bh.x(), ys, zbot)};
    edge[1] = {Eigen::Vector3d(xs, -bh.y(), zbot), Eigen::Vector3d(xs, bh.y(), zbot)};
    double best = std::numeric_limits<double>::infinity();
    for (int k = 0; k < 4; ++k) {
      const Eigen::Vector3d b((k & 1) ? bh.x() : -bh.x(), (k & 2) ? bh.y() : -bh.y(), 0.0);
      const double sx = to_pt(b).x();
      if (sx < best - 1e-9) {
        best = sx;
        edge[2] = {Eigen::Vector3d(b.x(), b.y(), -bh.z()), Eigen::Vector3d(b.x(), b.y(), bh.z())};
      }
    }
  }
  const std::array<const std::string*, 3> titles{&sc.xlabel, &sc.ylabel, &sc.zlabel};
  std::vector<Rect> taken;
  const auto overlaps = [&](const Rect& b) {
    for (const Rect& o : taken)
      if (b.overlaps(o)) return true;
    return false;
  };
  cairo_set_source_rgb(cr, 0, 0, 0);
  for (int a = 0; a < 3; ++a) {
    const auto& e = edge[static_cast<std::size_t>(a)];
    const Eigen::Vector2d m = 0.5 * (to_pt(e[0]) + to_pt(e[1]));
    Eigen::Vector2d dir = m - centre;
    if (a == 2) dir = Eigen::Vector2d(-1.0, 0.0);
    if (dir.norm() < 1e-9) dir = Eigen::Vector2d(0.0, 1.0);
    dir.normalize();
    const Range r{P.lim[static_cast<std::size_t>(a)][0], P.lim[static_cast<std::size_t>(a)][1]};
    // fewer ticks on an axis that the view foreshortens
    const double plen = (to_pt(e[1]) - to_pt(e[0])).norm();
    const std::vector<double> tk = ticks(r, std::clamp(static_cast<int>(plen / 26.0), 2, 5));
    const int dec = tk.size() >= 2 ? tick_decimals(tk[1] - tk[0]) : 0;
    double reach = 0.0;
    for (double v : tk) {
      Eigen::Vector3d q = e[0];
      q[a] = (v - P.mid[a]) / P.half[a];
      const Eigen::Vector2d p = to_pt(q);
      cairo_move_to(cr, p.x(), p.y());
      cairo_line_to(cr, p.x() + 3.0 * dir.x(), p.y() + 3.0 * dir.y());
      cairo_set_line_width(cr, 0.6);
      cairo_stroke(cr);
      const std::string lab = tick_label(v, dec);
      const TextLayout t = layout_text(cr, lab, fs * 0.9, fig.font_family);
      const double dist = 4.5 + 0.5 * (std::abs(dir.x()) * t.width + std::abs(dir.y()) * (t.ascent + t.descent));
      reach = std::max(reach, dist + 0.5 * (std::abs(dir.x()) * t.width + std::abs(dir.y()) * (t.ascent + t.descent)));
      const Eigen::Vector2d c = p + dist * dir;
      const Rect box{c.x() - 0.5 * t.width - 1.0, c.y() - 0.5 * (t.ascent + t.descent) - 1.0, t.width + 2.0,
                     t.ascent + t.descent + 2.0};
      if (overlaps(box)) continue;  // a label that would collide with another is left out
      taken.push_back(box);
      draw_text(cr, lab, fs * 0.9, fig.font_family, c.x(), c.y(), Anchor::Center, black);
    }
    const std::string& title = *titles[static_cast<std::size_t>(a)];
    if (!title.empty()) {
      const TextLayout t = layout_text(cr, title, fs, fig.font_family);
      double dist = reach + 3.0 + 0.5 * (std::abs(dir.x()) * t.width + std::abs(dir.y()) * (t.ascent + t.descent));
      Rect box{};
      for (int attempt = 0; attempt < 8; ++attempt, dist += 0.5 * (t.ascent + t.descent)) {
        const Eigen::Vector2d c = m + dist * dir;
        box = Rect{c.x() - 0.5 * t.width, c.y() - 0.5 * (t.ascent + t.descent), t.width, t.ascent + t.descent};
        if (!overlaps(box)) break;
      }
      taken.push_back(box);
      draw_text(cr, title, fs, fig.font_family, box.x + 0.5 * box.w, box.y + 0.5 * box.h, Anchor::Center, black);
    }
  }

  // --- legend (top right of the panel) --------------------------------------------------------
  struct Entry {
    int kind;  // 0 line, 1 area, 2 point
    Color c, edge;
    double width;
    const std::string* label;
  };
  std::vector<Entry> entries;
  for (const Line3D& l : sc.lines)
    if (!l.label.empty()) entries.push_back({0, l.color, l.color, l.width, &l.label});
  for (const Prism3D& p : sc.prisms)
    if (!p.label.empty()) entries.push_back({1, p.fill, p.edge, p.edge_width, &p.label});
  for (const Point3D& p : sc.points)
    if (!p.label.empty()) entries.push_back({2, p.color, p.color, p.size, &p.label});
  if (entries.empty()) return;
  const double lfs = fs * 0.9, sw = 16.0, pad = 3.5, gap = 4.0;
  std::vector<TextLayout> ts;
  double tw = 0.0, th = pad;
  for (const Entry& e : entries) {
    ts.push_back(layout_text(cr, *e.label, lfs, fig.font_family));
    tw = std::max(tw, ts.back().width);
    th += std::max(ts.back().ascent + ts.back().descent, lfs) + 2.0;
  }
  th += pad - 2.0;
  tw += 2 * pad + sw + gap;
  // the corner that hides the fewest projected scene points and labels
  std::vector<Eigen::Vector2d> occ;
  for (const Line3D& l : sc.lines)
    for (const auto& p : l.points)
      if (p.allFinite()) occ.push_back(to_pt(P.norm(p)));
  for (const Point3D& p : sc.points) occ.push_back(to_pt(P.norm(p.at)));
  for (int k = 0; k < 8; ++k)
    for (int j = 0; j <= 8; ++j) {  // the box frame, sampled along its edges
      const double t = -1.0 + 0.25 * j;
      occ.push_back(to_pt(Eigen::Vector3d((k & 1) ? bh.x() : -bh.x(), (k & 2) ? bh.y() : -bh.y(), t * bh.z())));
      occ.push_back(to_pt(Eigen::Vector3d(t * bh.x(), (k & 1) ? bh.y() : -bh.y(), (k & 2) ? bh.z() : -bh.z())));
      occ.push_back(to_pt(Eigen::Vector3d((k & 1) ? bh.x() : -bh.x(), t * bh.y(), (k & 2) ? bh.z() : -bh.z())));
    }
  for (const Rect& r : taken) occ.emplace_back(r.x + 0.5 * r.w, r.y + 0.5 * r.h);
  const double lx0 = std::min(x, legend_x), lx1 = std::max(x + w, legend_x + legend_w);
  const std::array<std::array<double, 2>, 4> corners{{{lx1 - tw - 2.0, y + 2.0},
                                                      {lx0 + 2.0, y + 2.0},
                                                      {lx0 + 2.0, y + h - th - 2.0},
                                                      {lx1 - tw - 2.0, y + h - th - 2.0}}};
  std::size_t pick = 0, best = std::numeric_limits<std::size_t>::max();
  for (std::size_t c = 0; c < 4; ++c) {
    std::size_t n = 0;
    for (const auto& p : occ)
      if (p.x() >= corners[c][0] && p.x() <= corners[c][0] + tw && p.y() >= corners[c][1] && p.y() <= corners[c][1] + th) ++n;
    if (n < best) {
      best = n;
      pick = c;
    }
  }
  const double lx = corners[pick][0], ly = corners[pick][1];
  cairo_rectangle(cr, lx, ly, tw, th);
  cairo_set_source_rgba(cr, 1, 1, 1, 0.88);
  cairo_fill_preserve(cr);
  cairo_set_source_rgb(cr, 0.45, 0.45, 0.45);
  cairo_set_line_width(cr, 0.5);
  cairo_stroke(cr);
  double yy = ly + pad;
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const Entry& e = entries[i];
    const double rh = std::max(ts[i].ascent + ts[i].descent, lfs);
    const double cy = yy + 0.5 * rh, sx = lx + pad;
    if (e.kind == 0) {
      cairo_move_to(cr, sx, cy);
      cairo_line_to(cr, sx + sw, cy);
      cairo_set_source_rgba(cr, e.c.r, e.c.g, e.c.b, 1.0);
      cairo_set_line_width(cr, std::min(3.0, e.width));
      cairo_stroke(cr);
    } else if (e.kind == 1) {
      cairo_rectangle(cr, sx + 1, cy - 0.3 * rh, sw - 2, 0.6 * rh);
      cairo_set_source_rgba(cr, e.c.r, e.c.g, e.c.b, std::max(e.c.a, 0.15));
      cairo_fill_preserve(cr);
      cairo_set_source_rgba(cr, e.edge.r, e.edge.g, e.edge.b, 1.0);
      cairo_set_line_width(cr, 0.7);
      cairo_stroke(cr);
    } else {
      cairo_arc(cr, sx + 0.5 * sw, cy, 2.5, 0, 2 * kPi);
      cairo_set_source_rgba(cr, e.c.r, e.c.g, e.c.b, 1.0);
      cairo_fill(cr);
    }
    draw_layout(cr, ts[i], sx + sw + gap, cy + 0.5 * (ts[i].ascent - ts[i].descent), black, fig.font_family);
    yy += rh + 2.0;
  }
}

}  // namespace detail
}  // namespace switchyard::render
