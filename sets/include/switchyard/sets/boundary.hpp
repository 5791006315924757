#pragma once
// Whether a set includes its boundary. The paper's initial sets and constraint sets are open:
// membership in an Open set needs every defining inequality to hold strictly.

namespace switchyard {

enum class Boundary { Closed, Open };

}  // namespace switchyard
