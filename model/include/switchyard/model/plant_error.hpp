#pragma once
// The error the model functions throw for a plant, gain or mode description that cannot give a
// mode: which input field is wrong, and what was expected.

#include <stdexcept>
#include <string>

namespace switchyard::model {

/// A std::invalid_argument naming the offending input: field() is one of "A", "B", "K", "E",
/// "disturbance", "feedforward", "equilibrium", "tracked", "mode", "plant" (the plant as a
/// whole: e.g. a remainder that could not be bounded). what() is "field: message".
class PlantError : public std::invalid_argument {
 public:
  PlantError(std::string field, const std::string& message)
      : std::invalid_argument(field + ": " + message), field_(std::move(field)), message_(message) {}
  const std::string& field() const { return field_; }
  /// what() without the "field: " prefix.
  const std::string& message() const { return message_; }

 private:
  std::string field_;
  std::string message_;
};

}  // namespace switchyard::model
