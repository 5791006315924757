#pragma once
// Cooperative cancellation of a long computation (a graph build, a sweep): the caller owns an
// atomic flag and sets it from another thread (a signal handler's poller, a GUI); the
// computation checks it between units of work (pairs, blocks of sweep points), starts no new
// unit once it is set, and throws Cancelled after the running ones finish. Nothing partial is
// returned.
#include <atomic>
#include <stdexcept>

namespace switchyard::reach {

/// A computation stopped because its cancel flag was set. what() names the computation.
class Cancelled : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Whether `flag` (may be null: never cancelled) is set.
inline bool cancel_requested(const std::atomic<bool>* flag) { return flag != nullptr && flag->load(std::memory_order_relaxed); }

}  // namespace switchyard::reach
