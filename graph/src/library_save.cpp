// Writing mode libraries in the TOML format of docs/mode-library-format.md.

#include <switchyard/graph/library.hpp>
#include <switchyard/graph/output_file.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <random>
#include <string>
#include <type_traits>

#include <fmt/format.h>

namespace switchyard::graph {

namespace {

using Index = Eigen::Index;

std::string num(double v) {
  if (std::isnan(v)) throw std::invalid_argument("save_library: NaN cannot be written (the library must be valid)");
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  std::string s = fmt::format("{}", v);
  if (s.find_first_of(".eE") == std::string::npos) s += ".0";
  return s;
}

std::string toml_string(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) {
      out += fmt::format("\\u{:04X}", static_cast<unsigned>(static_cast<unsigned char>(c)));
    } else {
      out += c;
    }
  }
  return out + "\"";
}

std::string vec(const Eigen::VectorXd& v) {
  std::string s = "[";
  for (Index i = 0; i < v.size(); ++i) s += (i ? ", " : "") + num(v(i));
  return s + "]";
}

std::string rows(const Eigen::MatrixXd& m) {
  std::string s = "[";
  for (Index i = 0; i < m.rows(); ++i) s += (i ? ", " : "") + vec(m.row(i).transpose());
  return s + "]";
}

std::string names(const std::vector<Index>& coords, const std::vector<std::string>& states) {
  std::string s = "[";
  for (std::size_t i = 0; i < coords.size(); ++i) s += (i ? ", " : "") + toml_string(states.at(static_cast<std::size_t>(coords[i])));
  return s + "]";
}

const char* bnd(Boundary b) { return b == Boundary::Open ? "open" : "closed"; }

void blocks(std::string& out, const std::string& table, const ProductSet& p, const std::vector<std::string>& states,
            bool constraints) {
  for (const auto& e : p.blocks()) {
    out += fmt::format("\n[[{}]]\ncoords = {}\n", table, names(e.coords, states));
    std::visit(
        [&](const auto& s) {
          using T = std::decay_t<decltype(s)>;
          if constexpr (std::is_same_v<T, Box>) {
            out += fmt::format("type = \"box\"\nlower = {}\nupper = {}\nboundary = \"{}\"\n", vec(s.lower()), vec(s.upper()),
                               bnd(s.boundary()));
          } else if constexpr (std::is_same_v<T, HPolytope>) {
            out += fmt::format("type = \"hpolytope\"\nA = {}\nb = {}\nboundary = \"{}\"\n", rows(s.A()), vec(s.b()),
                               bnd(s.boundary()));
          } else if constexpr (std::is_same_v<T, Ball>) {
            if (constraints) throw std::invalid_argument("save_library: a constraint block must be a Box or an HPolytope");
            out += fmt::format("type = \"ball\"\ncenter = {}\nradius = {}\nboundary = \"{}\"\n", vec(s.center()), num(s.radius()),
                               bnd(s.boundary()));
          } else {
            if (constraints) throw std::invalid_argument("save_library: a constraint block must be a Box or an HPolytope");
            out += fmt::format("type = \"zonotope\"\ncenter = {}\ngenerators = {}\n", vec(s.center()),
                               rows(s.generators().transpose()));
          }
        },
        e.set);
  }
}

}  // namespace

std::string library_to_toml(const ModeLibrary& lib) {
  if (lib.modes.empty()) throw std::invalid_argument("save_library: expected at least one mode");
  validate_analysis(lib.analysis);
  std::vector<std::string> states = lib.states.empty() ? lib.modes.front().state_names : lib.states;
  std::string out;
  out += "# switchyard mode library, format 1 (docs/mode-library-format.md).\n";
  out += "# Written by switchyard::graph::save_library; every field is explicit.\n";
  out += "format = 1\n";
  if (!lib.name.empty()) out += fmt::format("name = {}\n", toml_string(lib.name));
  if (!lib.description.empty()) out += fmt::format("description = {}\n", toml_string(lib.description));
  {
    std::string s = "[";
    for (std::size_t i = 0; i < states.size(); ++i) s += (i ? ", " : "") + toml_string(states[i]);
    out += fmt::format("states = {}\n", s + "]");
  }
  out += fmt::format("\n[analysis]\nstep = {}\nhorizon = {}\nmax_order = {}\npair_horizon = {}\nproduct_cover = {}\n",
                     num(lib.analysis.tube.step), num(lib.analysis.tube.horizon), lib.analysis.tube.max_order,
                     num(lib.analysis.pair_horizon), lib.analysis.product_cover ? "true" : "false");
  for (std::size_t q = 0; q < lib.modes.size(); ++q) {
    const reach::SetpointMode& m = lib.modes[q];
    validate_library_mode(m, lib.analysis);
    if (m.state_names != states) {
      throw std::invalid_argument(fmt::format("save_library: mode {} has other state names than the library", m.name));
    }
    for (std::size_t p = 0; p < q; ++p) {
      if (lib.modes[p].name == m.name) throw std::invalid_argument(fmt::format("save_library: duplicate mode name {}", m.name));
    }
    out += fmt::format("\n# ---- mode {} of {}: {} ----\n[[mode]]\nname = {}\n", q + 1, lib.modes.size(), m.name, toml_string(m.name));
    out += fmt::format("tracked = {}\n", names(m.tracked, states));
    out += fmt::format("\n[mode.references]\nlower = {}\nupper = {}\nboundary = \"{}\"\n", vec(m.references.lower()),
                       vec(m.references.upper()), bnd(m.references.boundary()));
    out += fmt::format("\n[mode.equilibrium]\noffset = {}\nmap = {}\n", vec(m.equilibrium_offset), rows(m.equilibrium_map));
    out += fmt::format("\n[mode.dynamics]\nA = {}\n", rows(m.dynamics.A));
    if (m.dynamics.B.cols() > 0) out += fmt::format("B = {}\n", rows(m.dynamics.B));
    for (const auto& w : m.dynamics.disturbance) {
      out += "\n[[mode.dynamics.disturbance]]\n";
      if (std::isfinite(w.until)) out += fmt::format("until = {}\n", num(w.until));
      out += fmt::format("type = \"zonotope\"\ncenter = {}\ngenerators = {}\n", vec(w.set.center()),
                         rows(w.set.generators().transpose()));
    }
    out += "\n[mode.initial]\n";
    if (m.initial_shift.isZero(0.0)) {
      out += "shift = \"fixed\"\n";
    } else if (m.initial_shift == m.equilibrium_map) {
      out += "shift = \"equilibrium\"\n";
    } else {
      out += fmt::format("shift = {}\n", rows(m.initial_shift));
    }
    blocks(out, "mode.initial.block", m.initial_base, states, false);
    if (!m.constraints.blocks().empty()) {
      out += "\n[mode.constraints]\n";
      blocks(out, "mode.constraints.block", m.constraints, states, true);
    }
  }
  return out;
}

void write_file_atomically(const std::filesystem::path& path, std::string_view content) {
  write_file_atomically(path, [&](std::ostream& out) { out.write(content.data(), static_cast<std::streamsize>(content.size())); });
}

void write_file_atomically(const std::filesystem::path& path, const std::function<void(std::ostream&)>& write) {
  OutputFile out(path);
  write(out.stream());
  out.commit();
}

void save_library(const ModeLibrary& library, const std::filesystem::path& path) {
  write_file_atomically(path, library_to_toml(library));
}

}  // namespace switchyard::graph
