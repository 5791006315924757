// Work items handed out over MPI ranks on demand (work_queue.hpp).

#include "work_queue.hpp"

#include <mpi.h>

#include <atomic>
#include <chrono>
#include <climits>
#include <cstring>
#include <exception>
#include <list>
#include <stdexcept>
#include <thread>

namespace switchyard::cli {

namespace {

constexpr int kTagWork = 1;    // rank 0 -> worker: u64 item index, then its bytes; empty: stop
constexpr int kTagResult = 2;  // worker -> rank 0: u64 item index, then the result bytes

int message_size(const std::string& msg) {
  if (msg.size() > static_cast<std::size_t>(INT_MAX)) throw std::runtime_error("mpi: a message of more than 2 GB");
  return static_cast<int>(msg.size());
}

// Waits for a message with `tag` from `source` without spinning: Open MPI's blocking calls
// busy-wait, which on oversubscribed cores takes the time of the ranks that compute.
MPI_Status wait_for(int source, int tag) {
  MPI_Status st;
  for (int flag = 0;;) {
    MPI_Iprobe(source, tag, MPI_COMM_WORLD, &flag, &st);
    if (flag) return st;
    std::this_thread::sleep_for(std::chrono::microseconds(500));
  }
}

std::string receive(const MPI_Status& st, int tag) {
  int count = 0;
  MPI_Get_count(&st, MPI_BYTE, &count);
  std::string msg(static_cast<std::size_t>(count), '\0');
  MPI_Recv(msg.data(), count, MPI_BYTE, st.MPI_SOURCE, tag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  return msg;
}

// Sends that are still in flight, with their buffers (MPI_Isend: an item of a store build
// carries a tube, larger than what MPI sends eagerly, and rank 0 must not block on it).
class Sends {
 public:
  void send(std::string msg, int to, int tag) {
    Pending& p = pending_.emplace_back();
    p.buffer = std::move(msg);
    MPI_Isend(p.buffer.data(), message_size(p.buffer), MPI_BYTE, to, tag, MPI_COMM_WORLD, &p.request);
  }
  void test() {
    for (auto it = pending_.begin(); it != pending_.end();) {
      int done = 0;
      MPI_Test(&it->request, &done, MPI_STATUS_IGNORE);
      it = done ? pending_.erase(it) : std::next(it);
    }
  }
  void wait_all() {
    for (Pending& p : pending_) MPI_Wait(&p.request, MPI_STATUS_IGNORE);
    pending_.clear();
  }

 private:
  struct Pending {
    std::string buffer;
    MPI_Request request = MPI_REQUEST_NULL;
  };
  std::list<Pending> pending_;  // stable addresses for the buffers
};

// Rank 0's own item, computed on a second thread while the main thread talks to the workers.
class LocalItem {
 public:
  ~LocalItem() {
    if (thread_.joinable()) thread_.join();
  }
  bool busy() const { return thread_.joinable(); }
  bool ready() const { return ready_.load(std::memory_order_acquire); }
  void start(const WorkFn& compute, std::size_t k, std::string item) {
    index_ = k;
    ready_.store(false);
    thread_ = std::thread([this, &compute, k, item = std::move(item)] {
      try {
        result_ = compute(k, item);
      } catch (...) {
        error_ = std::current_exception();
      }
      ready_.store(true, std::memory_order_release);
    });
  }
  /// The finished item's index and result; rethrows its exception.
  std::size_t take(std::string& result) {
    thread_.join();
    if (error_) std::rethrow_exception(error_);
    result = std::move(result_);
    return index_;
  }

 private:
  std::thread thread_;
  std::atomic<bool> ready_{false};
  std::size_t index_ = 0;
  std::string result_;
  std::exception_ptr error_;
};

}  // namespace

void append_u64(std::string& out, std::uint64_t v) { out.append(reinterpret_cast<const char*>(&v), sizeof v); }  // NOLINT
void append_f64(std::string& out, double v) { out.append(reinterpret_cast<const char*>(&v), sizeof v); }          // NOLINT
void append_bytes(std::string& out, std::string_view bytes) {
  append_u64(out, bytes.size());
  out.append(bytes);
}

std::uint64_t read_u64(std::string_view in, std::size_t& at) {
  std::uint64_t v = 0;
  if (in.size() < at || in.size() - at < sizeof v) throw std::runtime_error("mpi: a truncated message");
  std::memcpy(&v, in.data() + at, sizeof v);
  at += sizeof v;
  return v;
}

double read_f64(std::string_view in, std::size_t& at) {
  double v = 0;
  if (in.size() < at || in.size() - at < sizeof v) throw std::runtime_error("mpi: a truncated message");
  std::memcpy(&v, in.data() + at, sizeof v);
  at += sizeof v;
  return v;
}

std::string_view read_bytes(std::string_view in, std::size_t& at) {
  const std::uint64_t len = read_u64(in, at);
  if (in.size() - at < len) throw std::runtime_error("mpi: a truncated message");
  const std::string_view out = in.substr(at, len);
  at += len;
  return out;
}

void run_work_queue(const MpiSession& mpi, std::size_t count, const WorkItemFn& item, const WorkFn& compute,
                    const WorkTakeFn& take, WorkQueueStats& stats) {
  stats.items_per_rank.assign(static_cast<std::size_t>(mpi.size()), 0);
  Sends sends;
  std::size_t next = 0, done = 0;
  auto send_next = [&](int to) {
    std::string msg;
    append_u64(msg, next);
    msg += item(next++);
    stats.bytes_sent += msg.size();
    sends.send(std::move(msg), to, kTagWork);
  };
  for (int round = 0; round < 2; ++round)
    for (int w = 1; w < mpi.size() && next < count; ++w) send_next(w);
  LocalItem local;
  while (done < count) {
    bool progressed = false;
    int waiting = 0;
    MPI_Status st;
    MPI_Iprobe(MPI_ANY_SOURCE, kTagResult, MPI_COMM_WORLD, &waiting, &st);
    if (waiting) {
      const std::string msg = receive(st, kTagResult);
      stats.bytes_received += msg.size();
      std::size_t at = 0;
      const std::uint64_t k = read_u64(msg, at);
      if (k >= count) throw std::runtime_error("mpi: a result for no such item");
      take(k, std::string_view(msg).substr(at), st.MPI_SOURCE);
      ++stats.items_per_rank[static_cast<std::size_t>(st.MPI_SOURCE)];
      ++done;
      if (next < count) send_next(st.MPI_SOURCE);
      progressed = true;
    }
    if (local.busy() && local.ready()) {
      std::string result;
      const std::size_t k = local.take(result);
      take(k, result, 0);
      ++stats.items_per_rank[0];
      ++done;
      progressed = true;
    }
    if (!local.busy() && next < count) {
      const std::size_t k = next;
      local.start(compute, k, item(next++));
      progressed = true;
    }
    sends.test();
    if (!progressed) std::this_thread::sleep_for(std::chrono::microseconds(500));
  }
  for (int w = 1; w < mpi.size(); ++w) sends.send(std::string(), w, kTagWork);
  sends.wait_all();
}

void serve_work_queue(const MpiSession& mpi, const WorkFn& compute) {
  (void)mpi;
  for (;;) {
    const std::string msg = receive(wait_for(0, kTagWork), kTagWork);
    if (msg.empty()) return;
    std::size_t at = 0;
    const std::uint64_t k = read_u64(msg, at);
    std::string out;
    append_u64(out, k);
    out += compute(k, std::string_view(msg).substr(at));
    MPI_Send(out.data(), message_size(out), MPI_BYTE, 0, kTagResult, MPI_COMM_WORLD);
  }
}

}  // namespace switchyard::cli
