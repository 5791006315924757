#pragma once
// Long computations from Python: the work runs on a thread of its own without the GIL, while
// the calling (main) thread waits in short slices, taking the GIL between them to run Python's
// signal handlers (PyErr_CheckSignals) and an optional poll (progress output). Ctrl-C sets the
// work's cancel flag; the work stops between units (reach::Cancelled) and the KeyboardInterrupt
// propagates. Other exceptions of the work propagate as they are.
#include <pybind11/pybind11.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <exception>
#include <functional>
#include <mutex>
#include <optional>
#include <thread>
#include <utility>

namespace switchyard::python {

template <class Result>
Result run_interruptible(const std::function<Result(const std::atomic<bool>* cancel)>& work, const std::function<void()>& poll = {}) {
  namespace py = pybind11;
  std::atomic<bool> cancel{false};
  std::optional<Result> result;
  std::exception_ptr error, poll_error;
  bool interrupted = false;
  {
    std::mutex mutex;
    std::condition_variable cv;
    bool done = false;
    py::gil_scoped_release release;
    std::thread worker([&] {
      try {
        result.emplace(work(&cancel));
      } catch (...) {
        error = std::current_exception();
      }
      const std::lock_guard lock(mutex);
      done = true;
      cv.notify_all();
    });
    std::unique_lock lock(mutex);
    while (!cv.wait_for(lock, std::chrono::milliseconds(50), [&] { return done; })) {
      lock.unlock();
      {
        const py::gil_scoped_acquire acquire;
        if (!interrupted && PyErr_CheckSignals() != 0) {
          interrupted = true;  // the Python error (KeyboardInterrupt) stays set
          cancel = true;
        }
        if (!interrupted && !poll_error && poll) {
          try {
            poll();
          } catch (...) {  // a failing progress callback stops the work as Ctrl-C does
            poll_error = std::current_exception();
            cancel = true;
          }
        }
      }
      lock.lock();
    }
    lock.unlock();
    worker.join();
  }
  if (interrupted) throw py::error_already_set();
  if (poll_error) std::rethrow_exception(poll_error);
  if (error) std::rethrow_exception(error);
  return std::move(*result);
}

}  // namespace switchyard::python
