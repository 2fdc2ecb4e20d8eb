// A forked helper process serving one-byte commands, with a memfd mapping shared with us: the
// plumbing of the two-subdomain solver (DomainSplitSolver.cpp), apart from its numerics. Internal
// to src/linalg.
//
// The worker is a fork of this process: it must never return into our copied stack (our callers'
// destructors, output writers, main's error print). It runs only the handler and leaves by
// _exit: whatever the handler throws is caught, its message sent back, and the worker exits with
// one of the codes below, which the waiting call turns into one error in this process. It dies
// with us (PR_SET_PDEATHSIG) and ignores SIGINT/SIGTERM, so that a stop request reaches only the
// simulation, which checkpoints.
#pragma once

#include <sys/types.h>

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>

namespace moldfill::linalg::detail {

/// The worker's exit codes.
enum WorkerExit : int { worker_done = 0, worker_failed = 3, worker_out_of_memory = 4 };

class WorkerProcess {
 public:
  /// Runs command c in the worker, shared: the start of the shared mapping (as large as the last
  /// reserve()). May throw: the error is reported in this process by wait().
  using Handler = std::function<void(char c, void* shared)>;
  /// Forks the worker; make_handler runs in the worker (its state lives there: e.g. a MUMPS
  /// instance), once, before the first command.
  explicit WorkerProcess(std::function<Handler()> make_handler);
  /// Ends the worker (end of its command stream) and waits for it.
  ~WorkerProcess();
  WorkerProcess(const WorkerProcess&) = delete;
  WorkerProcess& operator=(const WorkerProcess&) = delete;

  /// The shared mapping, grown to at least `bytes` (earlier pointers into it are then invalid;
  /// its content is kept). Only between commands (after wait()).
  void* reserve(std::size_t bytes);
  void* shared() const { return base_; }
  /// Starts command c in the worker.
  void send(char c);
  /// Waits for the command sent last. Throws std::runtime_error when the worker failed (its
  /// message and exit code) or died (its signal); the worker is gone then.
  void wait();
  pid_t pid() const { return pid_; }

  /// Peak resident memory of the live workers, without the pages they inherited from us at fork
  /// and without their shared mapping with us (bytes; 0 without workers).
  static std::int64_t peak_memory_bytes();

 private:
  [[noreturn]] void fail(const std::string& context);
  pid_t pid_ = -1;
  int sock_ = -1, mem_fd_ = -1;
  void* base_ = nullptr;
  std::size_t mapped_ = 0;
  std::int64_t inherited_bytes_ = 0;  // the worker's RSS right after fork: our pages, copy-on-write
};

}  // namespace moldfill::linalg::detail
