#pragma once
// Drawing the sets of switchyard::sets exactly from their 2-D projections: a zonotope as its
// polygon (vertices_2d of the projection), a box as a rectangle (infinite bounds clipped to the
// view and marked "unbounded"), a Euclidean ball as a disc. The same name for every set type.

#include <array>

#include <Eigen/Core>

#include <switchyard/render/figure.hpp>
#include <switchyard/render/scene3d.hpp>
#include <switchyard/sets/ball.hpp>
#include <switchyard/sets/box.hpp>
#include <switchyard/sets/zonotope.hpp>

namespace switchyard::render {

/// The two coordinates of a set that go on the x and y axes.
using Coords2 = std::array<Eigen::Index, 2>;
using Coords3 = std::array<Eigen::Index, 3>;

/// The projection of `z` on `coords`: a polygon, or a segment / point (drawn as a curve with
/// the style's line, and a marker for a point) when the projection is degenerate.
/// Throws std::invalid_argument when a coordinate is outside [0, dim).
void draw_set(Axes& ax, const Zonotope& z, const Style& style, Coords2 coords = {0, 1});
/// The projection of `b` on `coords`; infinite bounds are clipped to the view and marked.
void draw_set(Axes& ax, const Box& b, const Style& style, Coords2 coords = {0, 1});
/// The projection of the Euclidean ball `b` on `coords`: the disc of the same radius.
void draw_set(Axes& ax, const Ball& b, const Style& style, Coords2 coords = {0, 1});

/// The projection of `b` on three coordinates as a translucent box in a 3-D scene (infinite
/// bounds clipped to the scene limits).
void add_set(Scene3D& s, const Box& b, Color fill, Color edge, std::string label = {},
             Coords3 coords = {0, 1, 2});
/// A prism over the polygon of the projection of `z` on (coords[0], coords[1]), extruded over
/// the range of z along coords[2]: an outer approximation of the 3-D projection (exact when z
/// is a product of a 2-D zonotope and an interval).
void add_set(Scene3D& s, const Zonotope& z, Color fill, Color edge, std::string label = {},
             Coords3 coords = {0, 1, 2});

}  // namespace switchyard::render
