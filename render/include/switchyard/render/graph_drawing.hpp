#pragma once
// Drawings of graphs whose nodes are grouped in clusters (for instance modes holding their
// submodes). Laid out by Graphviz's "dot" (library calls only), drawn by render itself with
// Cairo, so PNG, SVG and PDF come from the same code.

#include <string>
#include <vector>

#include <Eigen/Core>

#include <switchyard/render/figure.hpp>

namespace switchyard::render {

/// A group of nodes drawn as a labelled box.
struct GraphCluster {
  std::string id;
  std::string label;  ///< markup
};

/// A node; `cluster` is an index into GraphSpec::clusters, or -1 for none.
struct GraphNode {
  std::string id;
  std::string label;  ///< markup, e.g. "q_1^{12}"
  int cluster = -1;
};

/// Primary edges (solid, dark, e.g. transitions between clusters) and secondary edges (dashed,
/// grey, e.g. links inside a cluster).
enum class EdgeKind { Primary, Secondary };

struct GraphEdge {
  std::string from;  ///< node id
  std::string to;    ///< node id
  EdgeKind kind = EdgeKind::Primary;
  std::string label;  ///< markup; may be empty
  bool directed = true;
};

struct GraphSpec {
  std::vector<GraphCluster> clusters;
  std::vector<GraphNode> nodes;
  std::vector<GraphEdge> edges;
  bool left_to_right = true;  ///< rank direction: left to right, else top to bottom
  double font_size = 10.0;    ///< node label size, points
  std::string font_family = "DejaVu Sans";
};

/// Coordinates of a laid-out graph, in points, y up, origin at the lower left of the drawing.
struct GraphLayout {
  struct Node {
    Eigen::Vector2d center;
    double width = 0.0;   ///< ellipse axes
    double height = 0.0;
    std::string label;
    int cluster = -1;
  };
  struct Cluster {
    Eigen::Vector2d lo;
    Eigen::Vector2d hi;
    Eigen::Vector2d label_at;  ///< centre of the label
    std::string label;
  };
  struct Edge {
    /// Cubic Bezier control points: p0, then three per segment.
    std::vector<Eigen::Vector2d> bezier;
    bool has_head = false;
    Eigen::Vector2d head_tip = Eigen::Vector2d::Zero();  ///< arrow tip (the head spans bezier.back() -> tip)
    EdgeKind kind = EdgeKind::Primary;
    std::string label;
    Eigen::Vector2d label_at = Eigen::Vector2d::Zero();
    int from = -1;  ///< node indices
    int to = -1;
  };
  std::vector<Node> nodes;
  std::vector<Cluster> clusters;
  std::vector<Edge> edges;
  double width = 0.0;
  double height = 0.0;
  double font_size = 10.0;
};

/// Lay out with Graphviz dot (clusters kept together). Throws std::invalid_argument on unknown
/// node ids, duplicate ids or bad cluster indices, std::runtime_error if Graphviz fails.
GraphLayout layout_graph(const GraphSpec& spec);

/// Draw a layout into a panel (turns the frame off, equal aspect, limits = the drawing).
void draw_graph(Axes& ax, const GraphLayout& layout);

/// A one-panel figure sized to the drawing (plus a margin of `margin` points).
Figure graph_figure(const GraphLayout& layout, std::string title = {}, double margin = 8.0);

}  // namespace switchyard::render
