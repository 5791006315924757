#pragma once
// switchyard::render: 2-D figures (Cairo), 3-D scenes (OSMesa), graph drawings (Graphviz
// layout, Cairo drawing). Knows nothing of the paper: it draws sets, polygons, curves, graphs.

#include <switchyard/render/color.hpp>
#include <switchyard/render/draw.hpp>
#include <switchyard/render/draw_sets.hpp>
#include <switchyard/render/figure.hpp>
#include <switchyard/render/graph_drawing.hpp>
#include <switchyard/render/image.hpp>
#include <switchyard/render/output.hpp>
#include <switchyard/render/scene3d.hpp>
#include <switchyard/render/style.hpp>
#include <switchyard/render/text.hpp>
