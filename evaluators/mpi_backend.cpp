#include "evaluators/mpi_backend.hpp"

#include <cstdio>
#include <cstdlib>
#include <string>

#include <fmt/format.h>

#ifdef FORAGE_HAVE_MPI
#include <mpi.h>
#include <omp.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <chrono>
#include <condition_variable>
#include <csignal>
#include <deque>
#include <exception>
#include <limits>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <thread>

#include "evaluators/mpi_wire.hpp"
#endif

namespace forage::evaluators {

namespace {

int positive_number(const char* name) {
  const char* value = std::getenv(name);
  const int number = value ? std::atoi(value) : 0;
  return number > 0 ? number : 0;
}

}  // namespace

int launched_world_size() {
  // Open MPI's mpirun, then the PMI variables of MPICH-style launchers.
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE"})
    if (const int size = positive_number(name)) return size;
  // Slurm's `srun --mpi=pmix` sets PMIX_RANK but no size: the step's task
  // count is the size of the job.
  if (std::getenv("PMIX_RANK") != nullptr)
    if (const int size = positive_number("SLURM_STEP_NUM_TASKS")) return size;
  return 1;
}

namespace {

// srun started several tasks but no MPI plugin connects them: each task runs
// the whole command by itself. Said once, by the first task.
void warn_about_srun_without_mpi() {
  const int tasks = positive_number("SLURM_STEP_NUM_TASKS");
  const char* task = std::getenv("SLURM_PROCID");
  if (tasks <= 1 || launched_world_size() > 1 || task == nullptr || std::string(task) != "0") return;
  fmt::print(stderr,
             "forage: warning: srun started {} tasks without an MPI plugin, so every task runs this command on its "
             "own; for one run over all tasks use `srun --mpi=pmix` (see docs/cluster.md)\n",
             tasks);
}

}  // namespace

#ifndef FORAGE_HAVE_MPI

// Built without MPI: under mpirun every rank but 0 exits at once, so the ranks
// do not all run the same command into the same directory.
namespace {
int launched_rank() {
  for (const char* name : {"OMPI_COMM_WORLD_RANK", "PMI_RANK", "PMIX_RANK"})
    if (const char* value = std::getenv(name)) return std::atoi(value);
  return 0;
}
}  // namespace

MpiSession::MpiSession(int&, char**&) {
  warn_about_srun_without_mpi();
  if (launched_world_size() > 1 && launched_rank() == 0)
    fmt::print(stderr, "forage: built without MPI (FORAGE_WITH_MPI=OFF): rank 0 runs everything with OpenMP, "
                       "the other ranks exit\n");
}
MpiSession::~MpiSession() = default;
bool MpiSession::active() const { return false; }
bool MpiSession::is_worker() const { return launched_world_size() > 1 && launched_rank() != 0; }
int MpiSession::rank() const { return launched_rank(); }
int MpiSession::size() const { return 1; }
int MpiSession::serve() { return 0; }
int MpiSession::finish(int exit_code) { return exit_code; }
std::unique_ptr<TrialRunner> make_mpi_trial_runner(int) { return nullptr; }

#else  // FORAGE_HAVE_MPI

namespace {

using Clock = std::chrono::steady_clock;
using Seconds = std::chrono::duration<double>;

constexpr int kTagHello = 1;
constexpr int kTagBatch = 2;
constexpr int kTagAssign = 3;
constexpr int kTagReport = 4;
constexpr int kTagFailure = 5;
constexpr int kTagStop = 6;
constexpr auto kHeartbeat = std::chrono::seconds(1);
constexpr auto kShortestPoll = std::chrono::microseconds(20);
constexpr auto kLongestBusyPoll = std::chrono::milliseconds(1);
constexpr auto kLongestIdlePoll = std::chrono::milliseconds(10);
constexpr double kPrefetchSeconds = 0.01;

using BytesPtr = std::shared_ptr<const wire::Bytes>;

struct Peer {
  std::string host;
  long pid = 0;
  int threads = 0;  // 0 until its hello arrives
};

struct SessionState {
  MPI_Comm comm = MPI_COMM_NULL;
  int rank = 0;
  int size = 1;
  int default_threads = 1;     // for --threads <= 0: this rank's share of its machine's cores
  double timeout_seconds = 60;  // silence after which a rank is declared lost
  bool broken = false;          // a rank was lost or MPI failed: abort, never finalise
  bool finalized = false;
  std::uint64_t batches = 0;
  std::vector<Peer> peers;
  std::vector<std::int64_t> trials_by_rank;  // rank 0: trials each rank ran (FORAGE_MPI_STATS=1 prints them)
  struct PendingSend {
    MPI_Request request;
    BytesPtr bytes;  // kept alive until MPI is done with it
    int peer;
  };
  std::vector<PendingSend> sends;
};

SessionState* g_state = nullptr;

std::string describe(const SessionState& s, int rank) {
  if (rank == MPI_ANY_SOURCE) return "any rank";
  if (rank < 0 || rank >= static_cast<int>(s.peers.size()) || s.peers[rank].host.empty()) return fmt::format("rank {}", rank);
  return fmt::format("rank {} (host {}, pid {})", rank, s.peers[rank].host, s.peers[rank].pid);
}

// Why the run stops when `rank` falls silent, wherever that is noticed.
std::string stopped_responding(const SessionState& s, int rank, const std::string& what) {
  return fmt::format(
      "MPI {} stopped responding: {}; the run stops here. A run directory keeps its last completed generation: "
      "continue it with `forage resume DIR` (with or without mpirun)",
      describe(s, rank), what);
}

[[noreturn]] void fail(SessionState& s, int code, const std::string& what) {
  s.broken = true;
  char text[MPI_MAX_ERROR_STRING];
  int length = 0;
  MPI_Error_string(code, text, &length);
  throw std::runtime_error(fmt::format("MPI: {} failed: {}", what, std::string(text, static_cast<std::size_t>(length))));
}

void check(SessionState& s, int code, const char* what, int peer) {
  if (code != MPI_SUCCESS) fail(s, code, fmt::format("{} ({})", what, describe(s, peer)));
}

BytesPtr to_message(wire::Writer& writer) { return std::make_shared<const wire::Bytes>(std::move(writer.bytes())); }

void send(SessionState& s, int peer, int tag, BytesPtr bytes) {
  if (bytes->size() > static_cast<std::size_t>(std::numeric_limits<int>::max()))
    throw std::runtime_error(fmt::format("MPI: a message of {} bytes is too large", bytes->size()));
  MPI_Request request;
  check(s,
        MPI_Isend(bytes->data(), static_cast<int>(bytes->size()), MPI_BYTE, peer, tag, s.comm, &request),
        "MPI_Isend", peer);
  s.sends.push_back({request, std::move(bytes), peer});
}

void progress_sends(SessionState& s) {
  for (auto it = s.sends.begin(); it != s.sends.end();) {
    int done = 0;
    check(s, MPI_Test(&it->request, &done, MPI_STATUS_IGNORE), "MPI_Test on a send", it->peer);
    it = done ? s.sends.erase(it) : it + 1;
  }
}

// Waits for every pending send, at most `limit`; false if some did not finish.
bool drain_sends(SessionState& s, Seconds limit) {
  const auto deadline = Clock::now() + limit;
  for (;;) {
    progress_sends(s);
    if (s.sends.empty()) return true;
    if (Clock::now() > deadline) return false;
    std::this_thread::sleep_for(std::chrono::microseconds(100));
  }
}

struct Message {
  int source = 0;
  int tag = 0;
  wire::Bytes bytes;
};

// Receives one message that has arrived from `source` (or any), if there is one.
bool try_receive(SessionState& s, int source, Message& message) {
  int flag = 0;
  MPI_Status status;
  check(s, MPI_Iprobe(source, MPI_ANY_TAG, s.comm, &flag, &status), "MPI_Iprobe", source);
  if (!flag) return false;
  int count = 0;
  check(s, MPI_Get_count(&status, MPI_BYTE, &count), "MPI_Get_count", status.MPI_SOURCE);
  message.source = status.MPI_SOURCE;
  message.tag = status.MPI_TAG;
  message.bytes.assign(static_cast<std::size_t>(count), 0);
  MPI_Request request;
  check(s, MPI_Irecv(message.bytes.data(), count, MPI_BYTE, status.MPI_SOURCE, status.MPI_TAG, s.comm, &request),
        "MPI_Irecv", status.MPI_SOURCE);
  // The message has arrived, but a large one is transferred now: poll, so a
  // sender that dies half-way cannot hang us.
  const auto deadline = Clock::now() + Seconds(s.timeout_seconds);
  for (;;) {
    int done = 0;
    check(s, MPI_Test(&request, &done, MPI_STATUS_IGNORE), "MPI_Test on a receive", status.MPI_SOURCE);
    if (done) return true;
    if (Clock::now() > deadline) {
      s.broken = true;
      throw std::runtime_error(fmt::format("MPI {} stopped responding in the middle of a message",
                                           describe(s, status.MPI_SOURCE)));
    }
    std::this_thread::sleep_for(std::chrono::microseconds(50));
  }
}

// Polling with a growing pause while nothing happens, so waiting ranks do not
// take cores from the ranks computing; woken early by local results.
class Poller {
 public:
  void activity() { pause_ = kShortestPoll; }
  template <class Lock, class Ready>
  void wait(std::condition_variable& wake, Lock& lock, Ready ready, std::chrono::microseconds longest) {
    wake.wait_for(lock, pause_, ready);
    pause_ = std::min<std::chrono::microseconds>(pause_ * 2, longest);
  }

 private:
  std::chrono::microseconds pause_ = kShortestPoll;
};

// Runs tasks on `threads` OpenMP threads in a background thread, so the main
// thread stays free for MPI (MPI_THREAD_FUNNELED: only it calls MPI).
// `next` gives the next task index or -1 when there is no more work (it may
// block); `work` runs one task.
class ComputePool {
 public:
  ComputePool(int threads, std::function<std::int64_t()> next, std::function<void(std::int64_t)> work)
      : threads_(threads), next_(std::move(next)), work_(std::move(work)) {
    thread_ = std::thread([this] {
#pragma omp parallel num_threads(threads_)
      for (;;) {
        const std::int64_t index = next_();
        if (index < 0) break;
        work_(index);  // catches its own exceptions: none may leave the OpenMP region
      }
    });
  }
  ~ComputePool() { join(); }
  ComputePool(const ComputePool&) = delete;
  ComputePool& operator=(const ComputePool&) = delete;
  void join() {
    if (thread_.joinable()) thread_.join();
  }

 private:
  int threads_;
  std::function<std::int64_t()> next_;
  std::function<void(std::int64_t)> work_;
  std::thread thread_;
};

// ---------------------------------------------------------------- worker side

// A scheduler signals every rank at once (Slurm: SIGTERM at the time limit,
// on scancel and on requeue, its --signal warning before the limit). Rank 0
// acts on it (core/interruption.hpp: SIGTERM abandons the generation in
// progress, a warning finishes it, which needs the workers' trials) and then
// stops the workers. So a worker does not die of these signals: it keeps
// serving until rank 0 says stop, and the job ends with rank 0's status
// rather than a killed rank's. Should rank 0 be gone instead, the worker stops by
// itself once it holds no work and has heard nothing from rank 0 for
// FORAGE_MPI_TIMEOUT seconds. A second Ctrl-C (SIGINT) ends it at once.
volatile std::sig_atomic_t worker_signalled = 0;
volatile std::sig_atomic_t worker_sigints = 0;

extern "C" void on_worker_signal(int signal_number) {
  if (signal_number == SIGINT) {
    if (worker_sigints != 0) ::_exit(130);
    worker_sigints = 1;
  }
  worker_signalled = 1;
}

void install_worker_signal_handlers() {
  struct sigaction action {};
  action.sa_handler = on_worker_signal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESTART;  // MPI's own threads need not see EINTR
  for (const int signal_number : {SIGINT, SIGTERM, SIGUSR1, SIGUSR2}) sigaction(signal_number, &action, nullptr);
}

// FORAGE_MPI_TEST_FAULT=kill:R:K or hang:R:K — rank R sends itself SIGKILL
// (or SIGSTOP: alive but silent) once its K-th trial has run, before the
// result is reported, so the rank holds that trial. For the tests of
// lost ranks only.
struct FaultHook {
  bool armed = false;
  bool hang = false;
  int after = 0;
  std::atomic<int> done{0};
};

void arm_fault_hook(FaultHook& hook, int rank) {
  const char* text = std::getenv("FORAGE_MPI_TEST_FAULT");
  if (text == nullptr) return;
  char kind[8] = {};
  int fault_rank = -1, after = 0;
  if (std::sscanf(text, "%7[a-z]:%d:%d", kind, &fault_rank, &after) != 3 || fault_rank != rank) return;
  hook.armed = true;
  hook.hang = std::string(kind) == "hang";
  hook.after = after;
}

void trip_fault_hook(FaultHook& hook) {
  if (!hook.armed || hook.done.fetch_add(1) + 1 != hook.after) return;
  std::fflush(nullptr);
  raise(hook.hang ? SIGSTOP : SIGKILL);
}

// One batch as a worker runs it.
struct WorkerBatch {
  wire::Batch batch;
  int threads = 1;
  std::int64_t held = 0;   // assigned and not yet reported
  bool awaiting = false;   // a request for tasks is unanswered
  bool told_done = false;  // rank 0 has no more tasks for us in this batch
  Clock::time_point last_sent = Clock::now();

  std::mutex mutex;
  std::condition_variable wake_compute;  // tasks queued or queue closed
  std::deque<std::int64_t> queue;
  bool closed = false;
  std::vector<std::pair<std::int64_t, sim::RunResult>> finished;
  double trial_seconds = 0.0;  // summed over the `trials_timed` trials run so far
  std::int64_t trials_timed = 0;
  std::string failure;  // the first trial that threw
  std::unique_ptr<ComputePool> pool;

  void close() {
    {
      std::lock_guard lock(mutex);
      closed = true;
      queue.clear();
    }
    wake_compute.notify_all();
    if (pool) pool->join();
  }
};

class Worker {
 public:
  explicit Worker(SessionState& s) : s_(s) { arm_fault_hook(hook_, s.rank); }

  int run() {
    send_hello();
    Poller poller;
    Message message;
    for (;;) {
      progress_sends(s_);
      bool activity = false;
      while (try_receive(s_, 0, message)) {
        activity = true;
        last_heard_ = Clock::now();
        if (message.tag == kTagStop) {
          if (current_) current_->close();
          return 0;
        }
        handle(message);
      }
      if (current_) activity |= report();
      if (worker_signalled && (!current_ || current_->held == 0) &&
          Seconds(Clock::now() - last_heard_).count() > s_.timeout_seconds) {
        fmt::print(stderr,
                   "forage: MPI rank {}: signalled, and nothing from rank 0 for {:.0f} s (FORAGE_MPI_TIMEOUT): "
                   "stopping\n",
                   s_.rank, s_.timeout_seconds);
        std::fflush(nullptr);
        ::_exit(130);  // rank 0 is gone: MPI_Finalize would wait for it
      }
      if (activity) poller.activity();
      std::unique_lock lock(wake_mutex_);
      // In a batch an assignment may be on its way: look again soon.
      poller.wait(wake_, lock, [&] { return results_waiting_; }, current_ ? kLongestBusyPoll : kLongestIdlePoll);
      results_waiting_ = false;
    }
  }

 private:
  void send_hello() {
    char host[256] = {};
    gethostname(host, sizeof host - 1);
    wire::Writer writer;
    writer.put(wire::WireFingerprint{});
    writer.put(static_cast<std::int64_t>(getpid()));
    writer.put(s_.default_threads);
    writer.put_string(host);
    send(s_, 0, kTagHello, to_message(writer));
  }

  void handle(const Message& message) {
    wire::Reader reader(message.bytes);
    if (message.tag == kTagBatch) {
      if (current_) current_->close();  // rank 0 gave up on the old batch
      start(wire::decode_batch(message.bytes.data(), message.bytes.size()));
    } else if (message.tag == kTagAssign) {
      const auto id = reader.get<std::uint64_t>();
      const auto begin = reader.get<std::int64_t>();
      const auto end = reader.get<std::int64_t>();
      if (!current_ || current_->batch.id != id) return;  // for a batch already abandoned
      WorkerBatch& b = *current_;
      b.awaiting = false;
      if (begin >= end) {
        b.told_done = true;
        return;
      }
      if (begin < 0 || end > static_cast<std::int64_t>(b.batch.tasks.size()))
        throw std::runtime_error("MPI: rank 0 assigned tasks outside the batch");
      {
        std::lock_guard lock(b.mutex);
        for (std::int64_t index = begin; index < end; ++index) b.queue.push_back(index);
      }
      b.held += end - begin;
      b.wake_compute.notify_all();
    } else {
      throw std::runtime_error(fmt::format("MPI: unexpected message tag {} from rank 0", message.tag));
    }
  }

  void start(wire::Batch batch) {
    current_ = std::make_unique<WorkerBatch>();
    WorkerBatch& b = *current_;
    b.batch = std::move(batch);
    b.threads = b.batch.threads > 0 ? b.batch.threads : s_.default_threads;
    b.pool = std::make_unique<ComputePool>(
        b.threads,
        [&b]() -> std::int64_t {
          std::unique_lock lock(b.mutex);
          b.wake_compute.wait(lock, [&] { return b.closed || !b.queue.empty(); });
          if (b.queue.empty()) return -1;
          const std::int64_t index = b.queue.front();
          b.queue.pop_front();
          return index;
        },
        [this, &b](std::int64_t index) {
          const auto& task = b.batch.tasks[static_cast<std::size_t>(index)];
          std::pair<std::int64_t, sim::RunResult> done{index, {}};
          std::string failure;
          const auto start = Clock::now();
          try {
            done.second = sim::run_trial(b.batch.scenario, b.batch.strategies[task.strategy], task.distribution, task.seed);
          } catch (const std::exception& error) {
            failure = error.what();
          } catch (...) {
            failure = "unknown exception";
          }
          const double seconds = Seconds(Clock::now() - start).count();
          // Before the result is published: a rank that stops here still holds the trial, as the lost-rank
          // tests mean (stopped after the main thread had sent it, the rank was silent holding nothing).
          trip_fault_hook(hook_);
          {
            std::lock_guard lock(b.mutex);
            b.trial_seconds += seconds;
            ++b.trials_timed;
            if (failure.empty())
              b.finished.push_back(done);
            else if (b.failure.empty())
              b.failure = fmt::format("trial {} (seed {}): {}", index, task.seed, failure);
          }
          {
            std::lock_guard lock(wake_mutex_);
            results_waiting_ = true;
          }
          wake_.notify_one();
        });
  }

  // Sends finished results, asks for more tasks and beats the heart; ends the
  // batch once rank 0 has nothing more and everything is reported. True if
  // something was sent.
  bool report() {
    WorkerBatch& b = *current_;
    std::vector<std::pair<std::int64_t, sim::RunResult>> finished;
    std::string failure;
    double mean_trial_seconds = 1.0;  // unknown yet: assume long trials
    {
      std::lock_guard lock(b.mutex);
      finished.swap(b.finished);
      failure.swap(b.failure);
      if (b.trials_timed > 0) mean_trial_seconds = b.trial_seconds / static_cast<double>(b.trials_timed);
    }
    if (!failure.empty()) {
      wire::Writer writer;
      writer.put(b.batch.id);
      writer.put_string(failure);
      send(s_, 0, kTagFailure, to_message(writer));
    }
    b.held -= static_cast<std::int64_t>(finished.size());
    // Tasks in hand per thread: one running and one ready to start, or, for
    // short trials, about kPrefetchSeconds of work (several round trips to
    // rank 0), so the threads never wait for an answer. Rank 0 caps the
    // grants near the end of a batch, which keeps the balance.
    const auto per_thread = static_cast<std::int64_t>(
        std::clamp(std::ceil(kPrefetchSeconds / std::max(mean_trial_seconds, 1e-6)), 2.0, 1000.0));
    const std::int64_t want =
        (b.told_done || b.awaiting) ? 0 : std::max<std::int64_t>(0, per_thread * b.threads - b.held);
    const bool sent = !finished.empty() || want > 0 || Clock::now() - b.last_sent >= kHeartbeat;
    if (sent && !(b.told_done && b.held == 0 && finished.empty())) {
      wire::Writer writer;
      writer.put(b.batch.id);
      writer.put(static_cast<std::int32_t>(b.threads));
      writer.put(static_cast<std::int64_t>(want));
      writer.put(static_cast<std::uint64_t>(finished.size()));
      for (const auto& [index, result] : finished) {
        writer.put(index);
        wire::put_result(writer, result);
      }
      send(s_, 0, kTagReport, to_message(writer));
      b.last_sent = Clock::now();
      if (want > 0) b.awaiting = true;
    }
    if (b.told_done && b.held == 0) {
      current_->close();
      current_.reset();
    }
    return sent || !failure.empty();
  }

  SessionState& s_;
  FaultHook hook_;
  Clock::time_point last_heard_ = Clock::now();  // the last message from rank 0
  std::unique_ptr<WorkerBatch> current_;
  std::mutex wake_mutex_;
  std::condition_variable wake_;
  bool results_waiting_ = false;
};

// ---------------------------------------------------------------- rank 0 side

class MpiTrialRunner : public TrialRunner {
 public:
  MpiTrialRunner(SessionState& s, int threads)
      : s_(s), requested_threads_(threads), threads_(threads > 0 ? threads : s.default_threads) {
    // FORAGE_MPI_ROOT_THREADS=N: rank 0 computes on N threads (0: it only
    // dispatches, e.g. on a login node or to test the workers alone).
    local_threads_ = threads_;
    if (const char* text = std::getenv("FORAGE_MPI_ROOT_THREADS"); text != nullptr && *text != '\0')
      local_threads_ = std::max(0, std::atoi(text));
  }

  int workers() const override {
    int total = local_threads_;
    for (int rank = 1; rank < s_.size; ++rank) total += thread_count(rank);
    return total;
  }

  std::vector<sim::RunResult> run(const sim::Scenario& scenario, const std::vector<TrialTask>& tasks,
                                  const std::function<void()>& on_task_done) override;

 private:
  // A worker's threads: --threads, or its own default (known from its hello).
  int thread_count(int rank) const {
    if (requested_threads_ > 0) return requested_threads_;
    const int known = s_.peers[static_cast<std::size_t>(rank)].threads;
    return known > 0 ? known : threads_;
  }

  SessionState& s_;
  int requested_threads_;  // --threads as given (<= 0: each rank's default)
  int threads_;        // per rank, as sent to the workers
  int local_threads_;  // rank 0's own compute threads
};

// The state of one batch on rank 0.
struct Dispatch {
  const sim::Scenario& scenario;
  const std::vector<TrialTask>& tasks;
  const std::function<void()>& on_task_done;
  std::vector<sim::RunResult> results;
  std::vector<int> owner;  // rank holding each assigned task
  std::vector<char> done;

  std::mutex mutex;  // guards next, cancelled and local_failure
  std::int64_t next = 0;
  bool cancelled = false;
  std::exception_ptr local_failure;
  std::atomic<std::int64_t> completed{0};

  std::mutex wake_mutex;
  std::condition_variable wake;  // a local task finished
  bool local_event = false;

  struct Remote {
    Clock::time_point last_heard;
    std::int64_t held = 0;
    bool told_done = false;
  };
  std::vector<Remote> remotes;

  Dispatch(const sim::Scenario& scenario_, const std::vector<TrialTask>& tasks_, const std::function<void()>& done_)
      : scenario(scenario_), tasks(tasks_), on_task_done(done_), results(tasks_.size()), owner(tasks_.size(), -1),
        done(tasks_.size(), 0) {}

  // The next `count` task indices (fewer at the end), for `rank`.
  std::pair<std::int64_t, std::int64_t> take(std::int64_t count, int rank) {
    std::lock_guard lock(mutex);
    if (cancelled) return {0, 0};
    const std::int64_t begin = next;
    const std::int64_t end = std::min<std::int64_t>(next + count, static_cast<std::int64_t>(tasks.size()));
    next = end;
    for (std::int64_t index = begin; index < end; ++index) owner[static_cast<std::size_t>(index)] = rank;
    return {begin, end};
  }
  std::int64_t remaining() {
    std::lock_guard lock(mutex);
    return static_cast<std::int64_t>(tasks.size()) - next;
  }
  void cancel() {
    std::lock_guard lock(mutex);
    cancelled = true;
  }
  void notify() {
    {
      std::lock_guard lock(wake_mutex);
      local_event = true;
    }
    wake.notify_one();
  }
};

void handle_hello(SessionState& s, const Message& message) {
  wire::Reader reader(message.bytes);
  const auto fingerprint = reader.get<wire::WireFingerprint>();
  Peer& peer = s.peers[message.source];
  peer.pid = static_cast<long>(reader.get<std::int64_t>());
  peer.threads = reader.get<int>();
  peer.host = reader.get_string();
  if (!(fingerprint == wire::WireFingerprint{}))
    throw std::runtime_error(fmt::format("MPI {} runs a different forage build (message format or layout differs); "
                                         "run the same binary on every node",
                                         describe(s, message.source)));
}

std::vector<sim::RunResult> MpiTrialRunner::run(const sim::Scenario& scenario, const std::vector<TrialTask>& tasks,
                                                const std::function<void()>& on_task_done) {
  if (tasks.empty()) return {};
  if (s_.broken) throw std::runtime_error("MPI: the job lost a rank earlier; no more trials can run");
  int is_main = 0;
  MPI_Is_thread_main(&is_main);
  if (!is_main) throw std::logic_error("MpiTrialRunner::run must be called from the main thread");

  const std::uint64_t id = ++s_.batches;
  const BytesPtr batch = std::make_shared<const wire::Bytes>(wire::encode_batch(id, threads_, scenario, tasks));
  for (int rank = 1; rank < s_.size; ++rank) send(s_, rank, kTagBatch, batch);

  Dispatch d(scenario, tasks, on_task_done);
  d.remotes.assign(static_cast<std::size_t>(s_.size), {Clock::now(), 0, false});
  const auto count = static_cast<std::int64_t>(tasks.size());

  // Rank 0's own threads take one task at a time from the shared counter.
  std::optional<ComputePool> local;
  if (local_threads_ > 0) local.emplace(local_threads_, [&d]() -> std::int64_t {
    const auto [begin, end] = d.take(1, 0);
    return begin < end ? begin : -1;
  }, [&d](std::int64_t index) {
    try {
      const TrialTask& task = d.tasks[static_cast<std::size_t>(index)];
      d.results[static_cast<std::size_t>(index)] =
          sim::run_trial(d.scenario, *task.strategy, task.distribution, task.seed);
      d.done[static_cast<std::size_t>(index)] = 1;
      d.completed.fetch_add(1);
      if (d.on_task_done) d.on_task_done();
    } catch (...) {
      std::lock_guard lock(d.mutex);
      if (!d.local_failure) d.local_failure = std::current_exception();
      d.cancelled = true;
    }
    d.notify();
  });

  const auto grant = [&](int rank, std::int64_t want) {
    Dispatch::Remote& remote = d.remotes[static_cast<std::size_t>(rank)];
    if (remote.told_done) return;
    // Guided self-scheduling: big grants while much is left, single tasks at
    // the end, so no rank sits on a queue while others go idle.
    int total_threads = std::max(1, local_threads_);
    for (int other = 1; other < s_.size; ++other) total_threads += thread_count(other);
    const std::int64_t share = std::max<std::int64_t>(1, d.remaining() / total_threads);
    const auto [begin, end] = d.take(std::min(want, share), rank);
    wire::Writer writer;
    writer.put(id);
    writer.put(begin);
    writer.put(end);
    send(s_, rank, kTagAssign, to_message(writer));
    remote.held += end - begin;
    if (begin >= end) remote.told_done = true;
  };

  const auto handle = [&](const Message& message) {
    const int rank = message.source;
    Dispatch::Remote& remote = d.remotes[static_cast<std::size_t>(rank)];
    remote.last_heard = Clock::now();
    wire::Reader reader(message.bytes);
    switch (message.tag) {
      case kTagHello: handle_hello(s_, message); return;
      case kTagFailure: {
        const auto batch_id = reader.get<std::uint64_t>();
        if (batch_id != id) return;
        throw std::runtime_error(fmt::format("MPI {} failed a {}", describe(s_, rank), reader.get_string()));
      }
      case kTagReport: {
        const auto batch_id = reader.get<std::uint64_t>();
        if (batch_id != id) return;  // a heartbeat from an earlier batch
        s_.peers[static_cast<std::size_t>(rank)].threads = reader.get<std::int32_t>();
        const auto want = reader.get<std::int64_t>();
        const auto finished = reader.get<std::uint64_t>();
        for (std::uint64_t i = 0; i < finished; ++i) {
          const auto index = reader.get<std::int64_t>();
          sim::RunResult result = wire::get_result(reader);
          if (index < 0 || index >= count || d.owner[static_cast<std::size_t>(index)] != rank ||
              d.done[static_cast<std::size_t>(index)])
            throw std::runtime_error(fmt::format("MPI {} returned task {} it was not given", describe(s_, rank), index));
          d.results[static_cast<std::size_t>(index)] = result;
          d.done[static_cast<std::size_t>(index)] = 1;
          d.completed.fetch_add(1);
          --remote.held;
          ++s_.trials_by_rank[static_cast<std::size_t>(rank)];
          if (on_task_done) on_task_done();
        }
        if (want > 0) grant(rank, want);
        return;
      }
      default:
        throw std::runtime_error(fmt::format("MPI: unexpected message tag {} from {}", message.tag, describe(s_, rank)));
    }
  };

  try {
    Poller poller;
    Message message;
    while (d.completed.load() < count) {
      throw_if_interrupted();
      progress_sends(s_);
      bool activity = false;
      while (try_receive(s_, MPI_ANY_SOURCE, message)) {
        handle(message);
        activity = true;
      }
      {
        std::lock_guard lock(d.mutex);
        if (d.local_failure) std::rethrow_exception(d.local_failure);
      }
      const auto now = Clock::now();
      for (int rank = 1; rank < s_.size; ++rank) {
        const Dispatch::Remote& remote = d.remotes[static_cast<std::size_t>(rank)];
        const bool engaged = !remote.told_done || remote.held > 0;
        const double silent = Seconds(now - remote.last_heard).count();
        if (engaged && silent > s_.timeout_seconds) {
          s_.broken = true;
          throw std::runtime_error(stopped_responding(
              s_, rank,
              fmt::format("nothing received for {:.0f} s (FORAGE_MPI_TIMEOUT) while it held {} trial(s)", silent,
                          remote.held)));
        }
      }
      if (activity) poller.activity();
      std::unique_lock lock(d.wake_mutex);
      poller.wait(d.wake, lock, [&] { return d.local_event; }, kLongestBusyPoll);
      d.local_event = false;
    }
  } catch (...) {
    d.cancel();
    local.reset();  // joins: its running trials finish first; they write into `d`
    // A signal: hand back what is finished (remote ranks' unreported trials are lost).
    if (interrupt_requested()) throw TrialsInterrupted(std::move(d.results), std::move(d.done));
    throw;
  }
  local.reset();
  for (const int rank : d.owner)
    if (rank == 0) ++s_.trials_by_rank[0];
  // Ranks that never asked (the batch was done first) can go idle now.
  for (int rank = 1; rank < s_.size; ++rank)
    if (!d.remotes[static_cast<std::size_t>(rank)].told_done) {
      wire::Writer writer;
      writer.put(id);
      writer.put(std::int64_t{0});
      writer.put(std::int64_t{0});
      send(s_, rank, kTagAssign, to_message(writer));
    }
  return std::move(d.results);
}

}  // namespace

// ---------------------------------------------------------------- the session

MpiSession::MpiSession(int& argc, char**& argv) {
  warn_about_srun_without_mpi();
  if (launched_world_size() <= 1) return;
  int provided = 0;
  if (MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided) != MPI_SUCCESS) {
    std::fprintf(stderr, "forage: MPI_Init_thread failed\n");
    std::exit(1);
  }
  auto* s = new SessionState;
  g_state = s;
  MPI_Comm_set_errhandler(MPI_COMM_WORLD, MPI_ERRORS_RETURN);
  MPI_Comm_dup(MPI_COMM_WORLD, &s->comm);
  MPI_Comm_set_errhandler(s->comm, MPI_ERRORS_RETURN);
  MPI_Comm_rank(s->comm, &s->rank);
  MPI_Comm_size(s->comm, &s->size);
  s->peers.resize(static_cast<std::size_t>(s->size));
  s->trials_by_rank.assign(static_cast<std::size_t>(s->size), 0);

  // --threads <= 0 means "the cores this rank may use": when mpirun bound the
  // rank to some cores, those; unbound, an equal share of the machine among
  // the ranks on it.
  MPI_Comm node;
  int node_ranks = 1;
  if (MPI_Comm_split_type(s->comm, MPI_COMM_TYPE_SHARED, 0, MPI_INFO_NULL, &node) == MPI_SUCCESS) {
    MPI_Comm_size(node, &node_ranks);
    MPI_Comm_free(&node);
  }
  const int usable = omp_get_num_procs();
  const long online = sysconf(_SC_NPROCESSORS_ONLN);
  s->default_threads = usable < online ? usable : std::max(1, usable / std::max(1, node_ranks));

  if (const char* text = std::getenv("FORAGE_MPI_TIMEOUT")) {
    const double seconds = std::atof(text);
    if (seconds > 0) s->timeout_seconds = seconds;
  }
}

MpiSession::~MpiSession() {
  SessionState* s = g_state;
  if (s == nullptr) return;
  if (!s->finalized) {
    // Left without finish()/serve(): do not wait on ranks that may be gone.
    std::fflush(nullptr);
    MPI_Abort(MPI_COMM_WORLD, 1);
  }
  g_state = nullptr;
  delete s;
}

bool MpiSession::active() const { return g_state != nullptr && g_state->size > 1; }
bool MpiSession::is_worker() const { return active() && g_state->rank != 0; }
int MpiSession::rank() const { return g_state ? g_state->rank : 0; }
int MpiSession::size() const { return g_state ? g_state->size : 1; }

int MpiSession::serve() {
  SessionState& s = *g_state;
  install_worker_signal_handlers();
  try {
    Worker(s).run();
    drain_sends(s, Seconds(s.timeout_seconds));
    MPI_Comm_free(&s.comm);
    MPI_Finalize();
    s.finalized = true;
    return 0;
  } catch (const std::exception& error) {
    fmt::print(stderr, "forage: MPI rank {}: {}\n", s.rank, error.what());
    std::fflush(nullptr);
    MPI_Abort(MPI_COMM_WORLD, 1);
    return 1;
  }
}

int MpiSession::finish(int exit_code) {
  SessionState* s = g_state;
  if (s == nullptr) return exit_code;
  if (const char* stats = std::getenv("FORAGE_MPI_STATS"); stats != nullptr && *stats == '1') {
    std::string line;
    for (int rank = 0; rank < s->size; ++rank)
      line += fmt::format(" {}:{}", rank, s->trials_by_rank[static_cast<std::size_t>(rank)]);
    fmt::print(stderr, "forage: MPI trials per rank:{}\n", line);
  }
  std::fflush(nullptr);
  if (s->size > 1 && !s->broken) {
    try {
      wire::Writer writer;
      const BytesPtr stop = to_message(writer);
      for (int rank = 1; rank < s->size; ++rank) send(*s, rank, kTagStop, stop);
      if (!drain_sends(*s, Seconds(s->timeout_seconds))) {
        // A rank can fall silent after its last trial, when no batch is
        // waiting for it; then it is the stop message it does not take.
        for (const auto& pending : s->sends)
          fmt::print(stderr, "forage: error: {}\n",
                     stopped_responding(*s, pending.peer,
                                        fmt::format("it did not take the stop message within {:.0f} s "
                                                    "(FORAGE_MPI_TIMEOUT)",
                                                    s->timeout_seconds)));
        s->broken = true;
      }
    } catch (const std::exception& error) {
      fmt::print(stderr, "forage: error: {}\n", error.what());
      s->broken = true;
    }
  }
  if (s->broken) {
    // A lost rank cannot take part in MPI_Finalize: end the whole job now.
    fmt::print(stderr, "forage: stopping all MPI ranks (MPI_Abort)\n");
    std::fflush(nullptr);
    MPI_Abort(MPI_COMM_WORLD, exit_code != 0 ? exit_code : 1);
  }
  MPI_Comm_free(&s->comm);
  MPI_Finalize();
  s->finalized = true;
  return exit_code;
}

std::unique_ptr<TrialRunner> make_mpi_trial_runner(int threads) {
  if (g_state == nullptr || g_state->size <= 1 || g_state->rank != 0) return nullptr;
  return std::make_unique<MpiTrialRunner>(*g_state, threads);
}

#endif  // FORAGE_HAVE_MPI

}  // namespace forage::evaluators
