#include "assumption1_json.hpp"

#include <cmath>

namespace switchyard::graph::detail {

namespace {
nlohmann::ordered_json numbers(const Eigen::VectorXd& v) {
  nlohmann::ordered_json a = nlohmann::ordered_json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(std::isfinite(v(i)) ? nlohmann::ordered_json(v(i)) : nlohmann::ordered_json(nullptr));
  return a;
}
}  // namespace

nlohmann::ordered_json mode_entry_json(const std::string& name, const reach::InvarianceResult* a1) {
  nlohmann::ordered_json j;
  j["name"] = name;
  if (a1 == nullptr) return j;
  nlohmann::ordered_json a;
  a["verdict"] = reach::to_string(a1->verdict);
  if (a1->references) {
    a["references"] = {{"lower", numbers(a1->references->lower())},
                       {"upper", numbers(a1->references->upper())},
                       {"boundary", a1->references->boundary() == Boundary::Open ? "open" : "closed"}};
  } else {
    a["references"] = nullptr;
  }
  a["reason"] = a1->reason;
  j["assumption1"] = std::move(a);
  return j;
}

}  // namespace switchyard::graph::detail
