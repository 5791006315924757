#include <switchyard/render/draw.hpp>
#include <switchyard/render/graph_drawing.hpp>

#include <fmt/format.h>
#include <gvc.h>

#include <array>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>
#include <deque>
#include <map>
#include <mutex>
#include <set>
#include <stdexcept>
#include <string>

namespace switchyard::render {

namespace {

/// Graphviz 2.42 takes char* everywhere; keep the strings alive for the call's duration.
class CStrings {
 public:
  char* operator()(std::string s) {
    store_.push_back(std::move(s));
    return store_.back().data();
  }

 private:
  std::deque<std::string> store_;
};

std::mutex& graphviz_mutex() {
  static std::mutex m;
  return m;
}

std::string inches(double pt) { return fmt::format("{:.4f}", pt / 72.0); }

GraphLayout best_layout(const GraphSpec& spec, const std::map<std::string, int>& index);

}  // namespace

GraphLayout layout_graph(const GraphSpec& spec) {
  std::map<std::string, int> index;
  for (std::size_t i = 0; i < spec.nodes.size(); ++i) {
    const GraphNode& n = spec.nodes[i];
    if (!index.emplace(n.id, static_cast<int>(i)).second)
      throw std::invalid_argument(fmt::format("layout_graph: expected unique node ids, \"{}\" repeats", n.id));
    if (n.cluster < -1 || n.cluster >= static_cast<int>(spec.clusters.size()))
      throw std::invalid_argument(fmt::format("layout_graph: node \"{}\" names cluster {}, expected -1 .. {}", n.id,
                                              n.cluster, static_cast<int>(spec.clusters.size()) - 1));
  }
  for (const GraphEdge& e : spec.edges)
    if (!index.count(e.from) || !index.count(e.to))
      throw std::invalid_argument(
          fmt::format("layout_graph: edge {} -> {} names an unknown node", e.from, e.to));
  if (!(spec.font_size > 0.0)) throw std::invalid_argument("layout_graph: expected font_size > 0");

  return best_layout(spec, index);
}

namespace {

Eigen::Vector2d bez(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c,
                    const Eigen::Vector2d& d, double t) {
  const double u = 1.0 - t;
  return u * u * u * a + 3 * u * u * t * b + 3 * u * t * t * c + t * t * t * d;
}

/// One dot layout with the cluster labels at `labelloc` ("t", "b") and `labeljust` ("l", "c",
/// "r"). label_size receives each cluster label's extent (points). Precondition: spec validated.
GraphLayout layout_with_labels(const GraphSpec& spec, const std::map<std::string, int>& index, const char* labelloc,
                               const char* labeljust, std::vector<Eigen::Vector2d>& label_size) {
  const double fs = spec.font_size;
  GraphLayout out;
  out.font_size = fs;
  std::lock_guard<std::mutex> lock(graphviz_mutex());
  CStrings cs;
  agseterr(AGERR);
  // One Graphviz context for the process, never freed: Graphviz 2.42's pango plugin keeps a
  // static pointer to the last font name, which freeing a context's font dictionary leaves
  // dangling (heap-use-after-free in textspan_size on the next layout, seen under ASan).
  static GVC_t* const gvc = gvContext();
  if (gvc == nullptr) throw std::runtime_error("layout_graph: gvContext failed");
  Agraph_t* g = agopen(cs("G"), Agdirected, nullptr);
  agattr(g, AGRAPH, cs("rankdir"), cs(spec.left_to_right ? "LR" : "TB"));
  agattr(g, AGRAPH, cs("nodesep"), cs("0.22"));
  agattr(g, AGRAPH, cs("ranksep"), cs("0.42"));
  agattr(g, AGRAPH, cs("fontname"), cs("Helvetica"));
  agattr(g, AGRAPH, cs("fontsize"), cs(fmt::format("{:.2f}", fs * 1.15)));
  agattr(g, AGRAPH, cs("label"), cs(""));
  agattr(g, AGRAPH, cs("labeljust"), cs(labeljust));
  agattr(g, AGRAPH, cs("labelloc"), cs(labelloc));
  agattr(g, AGNODE, cs("shape"), cs("ellipse"));
  agattr(g, AGNODE, cs("fixedsize"), cs("true"));
  agattr(g, AGNODE, cs("width"), cs("0.75"));
  agattr(g, AGNODE, cs("height"), cs("0.5"));
  agattr(g, AGNODE, cs("label"), cs(""));
  agattr(g, AGEDGE, cs("label"), cs(""));
  agattr(g, AGEDGE, cs("dir"), cs("forward"));
  agattr(g, AGEDGE, cs("fontname"), cs("Helvetica"));
  agattr(g, AGEDGE, cs("fontsize"), cs(fmt::format("{:.2f}", fs)));
  agattr(g, AGEDGE, cs("arrowsize"), cs("0.7"));

  std::vector<Agraph_t*> subs;
  for (std::size_t c = 0; c < spec.clusters.size(); ++c) {
    Agraph_t* s = agsubg(g, cs(fmt::format("cluster_{}", c)), 1);
    // Graphviz sizes the label with its own metrics; the plain text (a little larger) reserves the room.
    agsafeset(s, cs("label"), cs(plain_text(spec.clusters[c].label)), cs(""));
    subs.push_back(s);
  }
  std::vector<Agnode_t*> nodes;
  for (std::size_t i = 0; i < spec.nodes.size(); ++i) {
    const GraphNode& n = spec.nodes[i];
    Agraph_t* parent = n.cluster >= 0 ? subs[static_cast<std::size_t>(n.cluster)] : g;
    Agnode_t* an = agnode(parent, cs(fmt::format("n{}", i)), 1);
    const TextExtent t = measure_text(n.label, fs, spec.font_family);
    const double w = std::max(t.width * 1.3 + 0.9 * fs, 2.6 * fs);
    const double h = std::max((t.ascent + t.descent) * 1.55, 2.0 * fs);
    agsafeset(an, cs("width"), cs(inches(w)), cs(""));
    agsafeset(an, cs("height"), cs(inches(h)), cs(""));
    nodes.push_back(an);
  }
  std::vector<Agedge_t*> edges;
  for (std::size_t i = 0; i < spec.edges.size(); ++i) {
    const GraphEdge& e = spec.edges[i];
    Agedge_t* ae = agedge(g, nodes[static_cast<std::size_t>(index.at(e.from))], nodes[static_cast<std::size_t>(index.at(e.to))],
                          cs(fmt::format("e{}", i)), 1);
    if (!e.label.empty()) agsafeset(ae, cs("label"), cs(plain_text(e.label)), cs(""));
    if (!e.directed) agsafeset(ae, cs("dir"), cs("none"), cs(""));
    edges.push_back(ae);
  }
  if (gvLayout(gvc, g, "dot") != 0) {
    agclose(g);
    throw std::runtime_error("layout_graph: Graphviz dot layout failed (are the Graphviz plugins configured? `dot -c`)");
  }
  const boxf bb = GD_bb(g);
  const Eigen::Vector2d origin(bb.LL.x, bb.LL.y);
  const auto pt = [&](pointf p) { return Eigen::Vector2d(p.x - origin.x(), p.y - origin.y()); };
  out.width = bb.UR.x - bb.LL.x;
  out.height = bb.UR.y - bb.LL.y;
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    GraphLayout::Node n;
    n.center = pt(ND_coord(nodes[i]));
    n.width = ND_width(nodes[i]) * 72.0;
    n.height = ND_height(nodes[i]) * 72.0;
    n.label = spec.nodes[i].label;
    n.cluster = spec.nodes[i].cluster;
    out.nodes.push_back(std::move(n));
  }
  for (std::size_t c = 0; c < subs.size(); ++c) {
    GraphLayout::Cluster cl;
    const boxf b = GD_bb(subs[c]);
    cl.lo = pt(b.LL);
    cl.hi = pt(b.UR);
    const textlabel_t* lab = GD_label(subs[c]);
    cl.label_at = lab != nullptr ? pt(lab->pos) : Eigen::Vector2d(0.5 * (cl.lo.x() + cl.hi.x()), cl.hi.y() - fs);
    label_size.push_back(lab != nullptr ? Eigen::Vector2d(lab->dimen.x, lab->dimen.y) : Eigen::Vector2d::Zero());
    cl.label = spec.clusters[c].label;
    out.clusters.push_back(std::move(cl));
  }
  for (std::size_t i = 0; i < edges.size(); ++i) {
    GraphLayout::Edge e;
    e.kind = spec.edges[i].kind;
    e.label = spec.edges[i].label;
    e.from = index.at(spec.edges[i].from);
    e.to = index.at(spec.edges[i].to);
    const splines* spl = ED_spl(edges[i]);
    if (spl != nullptr) {
      for (int k = 0; k < spl->size; ++k) {
        const bezier& bz = spl->list[k];
        for (int j = 0; j < bz.size; ++j) {
          if (!e.bezier.empty() && j == 0) continue;  // joined pieces share the end point
          e.bezier.push_back(pt(bz.list[j]));
        }
        if (bz.eflag) {
          e.has_head = true;
          e.head_tip = pt(bz.ep);
        }
      }
    }
    const textlabel_t* lab = ED_label(edges[i]);
    if (lab != nullptr) e.label_at = pt(lab->pos);
    out.edges.push_back(std::move(e));
  }
  gvFreeLayout(gvc, g);
  agclose(g);
  return out;
}

/// How many edges run through a cluster label (sampled along each spline).
int label_crossings(const GraphLayout& L, const std::vector<Eigen::Vector2d>& label_size) {
  int crossings = 0;
  for (const auto& e : L.edges) {
    for (std::size_t c = 0; c < L.clusters.size(); ++c) {
      const Eigen::Vector2d half = 0.5 * label_size[c] + Eigen::Vector2d::Constant(2.0);
      const Eigen::Vector2d at = L.clusters[c].label_at;
      bool hit = false;
      for (std::size_t k = 0; k + 3 < e.bezier.size() && !hit; k += 3)
        for (int j = 0; j <= 16 && !hit; ++j) {
          const Eigen::Vector2d p = bez(e.bezier[k], e.bezier[k + 1], e.bezier[k + 2], e.bezier[k + 3], j / 16.0);
          hit = ((p - at).cwiseAbs().array() <= half.array()).all();
        }
      crossings += hit ? 1 : 0;
    }
  }
  return crossings;
}

/// dot routes edges between clusters across the clusters' borders wherever it likes and does
/// not treat the cluster labels as obstacles; an edge through a label reads as if it passed
/// through a node. Try the label placements and keep the first with the fewest crossings
/// (small graphs only: each try is a full layout).
GraphLayout best_layout(const GraphSpec& spec, const std::map<std::string, int>& index) {
  constexpr std::array<std::pair<const char*, const char*>, 6> placements{
      {{"t", "c"}, {"b", "c"}, {"t", "l"}, {"t", "r"}, {"b", "l"}, {"b", "r"}}};
  const std::size_t tries = spec.clusters.empty() || spec.nodes.size() > 300 ? 1 : placements.size();
  GraphLayout best;
  int best_crossings = std::numeric_limits<int>::max();
  for (std::size_t k = 0; k < tries; ++k) {
    std::vector<Eigen::Vector2d> label_size;
    GraphLayout L = layout_with_labels(spec, index, placements[k].first, placements[k].second, label_size);
    const int crossings = label_crossings(L, label_size);
    if (crossings < best_crossings) {
      best_crossings = crossings;
      best = std::move(L);
    }
    if (best_crossings == 0) break;
  }
  return best;
}

}  // namespace

void draw_graph(Axes& ax, const GraphLayout& L) {
  ax.frame = false;
  ax.equal_aspect = true;
  ax.legend = LegendPosition::None;
  if (!ax.xlim) ax.xlim = Range{-4.0, L.width + 4.0};
  if (!ax.ylim) ax.ylim = Range{-4.0, L.height + 4.0};
  const double fs = L.font_size;
  for (const auto& c : L.clusters) {
    Style s;
    s.fill = Color{0.92, 0.92, 0.92, 1.0};
    s.line = Color{0.3, 0.3, 0.3, 1.0};
    s.line_width = 0.8;
    // rounded rectangle
    const double r = std::min({6.0, 0.3 * (c.hi.x() - c.lo.x()), 0.3 * (c.hi.y() - c.lo.y())});
    std::vector<Eigen::Vector2d> pts;
    const std::array<Eigen::Vector2d, 4> centres{Eigen::Vector2d(c.hi.x() - r, c.hi.y() - r),
                                                 Eigen::Vector2d(c.lo.x() + r, c.hi.y() - r),
                                                 Eigen::Vector2d(c.lo.x() + r, c.lo.y() + r),
                                                 Eigen::Vector2d(c.hi.x() - r, c.lo.y() + r)};
    for (int q = 0; q < 4; ++q)
      for (int k = 0; k <= 6; ++k) {
        const double th = (q + k / 6.0) * 0.5 * 3.14159265358979323846;
        pts.push_back(centres[static_cast<std::size_t>(q)] + r * Eigen::Vector2d(std::cos(th), std::sin(th)));
      }
    ax.items.emplace_back(PolygonItem{std::move(pts), s});
  }
  for (const auto& e : L.edges) {
    if (e.bezier.empty()) continue;
    Style s;
    if (e.kind == EdgeKind::Primary) {
      s.line = black;
      s.line_width = 1.1;
    } else {
      s.line = Color{0.35, 0.35, 0.35, 1.0};
      s.line_width = 0.9;
      s.dash = Dash::Dashed;
    }
    std::vector<Eigen::Vector2d> pts{e.bezier.front()};
    for (std::size_t k = 0; k + 3 < e.bezier.size(); k += 3)
      for (int j = 1; j <= 16; ++j)
        pts.push_back(bez(e.bezier[k], e.bezier[k + 1], e.bezier[k + 2], e.bezier[k + 3], j / 16.0));
    ax.items.emplace_back(CurveItem{std::move(pts), s});
    if (e.has_head) {
      const Eigen::Vector2d b = e.bezier.back(), tip = e.head_tip;
      const Eigen::Vector2d d = tip - b;
      const Eigen::Vector2d n(-d.y(), d.x());
      Style hs;
      hs.fill = s.line;
      hs.line = s.line;
      hs.line_width = 0.5;
      ax.items.emplace_back(PolygonItem{{tip, b + 0.38 * n, b + 0.15 * d, b - 0.38 * n}, hs});
    }
    if (!e.label.empty()) {
      TextItem t;
      t.at = e.label_at;
      t.text = e.label;
      t.size = fs * 0.9;
      t.background = with_alpha(white, 0.85);
      ax.items.emplace_back(std::move(t));
    }
  }
  // cluster labels after the edges, on the cluster colour, so that no edge runs through them
  for (const auto& c : L.clusters) {
    TextItem t;
    t.at = c.label_at;
    t.text = c.label;
    t.size = fs * 1.1;
    t.background = Color{0.92, 0.92, 0.92, 1.0};
    ax.items.emplace_back(std::move(t));
  }
  for (const auto& n : L.nodes) {
    Style s;
    s.fill = white;
    s.line = black;
    s.line_width = 0.9;
    ax.items.emplace_back(EllipseItem{n.center, 0.5 * n.width, 0.5 * n.height, s});
    TextItem t;
    t.at = n.center;
    t.text = n.label;
    t.size = fs;
    ax.items.emplace_back(std::move(t));
  }
}

Figure graph_figure(const GraphLayout& layout, std::string title, double margin) {
  const double tfs = layout.font_size * 1.1;
  const double title_h = title.empty() ? 0.0 : tfs * 1.25 + 4.0;
  Figure f = make_figure(1, 1, layout.width + 2 * margin + 18.0, layout.height + 2 * margin + 16.0 + title_h);
  f.font_size = layout.font_size;
  f.title = std::move(title);
  Axes& ax = f.panels[0];
  ax.xlim = Range{-margin, layout.width + margin};
  ax.ylim = Range{-margin, layout.height + margin};
  draw_graph(ax, layout);
  return f;
}

}  // namespace switchyard::render
