// The one spelling of each verdict and shape (docs/graph.md, "Verdict spellings"): JSON, CSV,
// DOT, messages and docs all write these.
#include <switchyard/reach/pair_analysis.hpp>

namespace switchyard::reach {

const char* to_string(Consistency c) {
  switch (c) {
    case Consistency::Consistent: return "consistent";
    case Consistency::NotConsistent: return "not-consistent";
    case Consistency::Unknown: break;
  }
  return "unknown";
}

const char* to_string(ProductShape s) {
  switch (s) {
    case ProductShape::Product: return "product";
    case ProductShape::NotProduct: return "not-product";
    case ProductShape::Empty: return "empty";
    case ProductShape::Unknown: break;
  }
  return "unknown";
}

}  // namespace switchyard::reach
