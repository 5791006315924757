#pragma once
#include <optional>
#include <string>

#include <switchyard/reach/pair_analysis.hpp>

#include "pair_table.hpp"

namespace switchyard::reach::detail {
void check_pair_inputs(const SetpointMode& from, const SetpointMode& to, const ModeTube& tube, const char* who);
void check_reference(const SetpointMode& mode, const Eigen::VectorXd& r, const char* who);
std::optional<std::string> equilibrium_witness(const SetpointMode& from, const SetpointMode& to, const ModeTube& tube,
                                               const PairTable& table, const Eigen::VectorXd& ri,
                                               const Eigen::VectorXd& rj, Eigen::VectorXd& witness);
std::optional<std::string> equilibrium_witness_box(const SetpointMode& from, const SetpointMode& to,
                                                   const ModeTube& tube, const PairTable& table,
                                                   const Eigen::VectorXd& ri_lo, const Eigen::VectorXd& ri_hi,
                                                   const Eigen::VectorXd& rj_lo, const Eigen::VectorXd& rj_hi);
ConsistencyResult decide(const SetpointMode& from, const SetpointMode& to, const ModeTube& tube,
                         const PairTable& table, const Eigen::VectorXd& ri, const Eigen::VectorXd& rj,
                         double horizon, bool want_witness);
}  // namespace switchyard::reach::detail
