#include "linalg/WorkerProcess.h"

#include <signal.h>
#include <sys/mman.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <new>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

namespace moldfill::linalg::detail {

namespace {

constexpr char failure_mark = '!';  // instead of the acknowledgement: the worker failed, its message follows

std::vector<const WorkerProcess*>& registry() {
  static std::vector<const WorkerProcess*> workers;
  return workers;
}

std::int64_t status_field_bytes(pid_t pid, const char* field) {
  FILE* f = std::fopen(("/proc/" + std::to_string(pid) + "/status").c_str(), "r");
  if (!f) return 0;
  char line[256];
  long long kb = 0;
  const std::size_t len = std::strlen(field);
  while (std::fgets(line, sizeof line, f))
    if (std::strncmp(line, field, len) == 0) {
      kb = std::atoll(line + len);
      break;
    }
  std::fclose(f);
  return kb * 1024;
}

std::runtime_error system_failure(const std::string& what) {
  return std::runtime_error("linear solver: " + what + ": " + std::strerror(errno));
}

void send_all(int fd, const char* p, std::size_t n) {  // best effort
  while (n > 0) {
    const ssize_t w = ::send(fd, p, n, MSG_NOSIGNAL);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) return;
    p += w, n -= static_cast<std::size_t>(w);
  }
}

// The worker's life: commands until the end of the stream, then _exit. Never returns, never lets
// an exception out (no unwinding into the stack it copied from us), allocates nothing to report
// an allocation failure.
[[noreturn]] void serve(int sock, int mem_fd, pid_t parent,
                        const std::function<WorkerProcess::Handler()>& make_handler) noexcept {
  if (prctl(PR_SET_PDEATHSIG, SIGKILL) != 0 || getppid() != parent) _exit(worker_failed);
  signal(SIGINT, SIG_IGN);
  signal(SIGTERM, SIG_IGN);
  int code = worker_done;
  char message[512] = {failure_mark, 0};
  auto report = [&](int c, const char* what) {
    code = c;
    std::snprintf(message + 1, sizeof message - 1, "%s", what);
  };
  try {
    void* base = nullptr;
    std::size_t mapped = 0;
    const WorkerProcess::Handler handle = make_handler();
    for (;;) {
      char c = 0;
      const ssize_t r = ::recv(sock, &c, 1, 0);
      if (r < 0 && errno == EINTR) continue;
      if (r != 1) break;  // the end of the commands (or of the process that sent them)
      struct stat st {};
      if (fstat(mem_fd, &st) != 0)
        throw std::system_error(errno, std::generic_category(), "fstat of the shared memory");
      if (static_cast<std::size_t>(st.st_size) != mapped) {
        if (base) munmap(base, mapped);
        mapped = static_cast<std::size_t>(st.st_size);
        base = mmap(nullptr, mapped, PROT_READ | PROT_WRITE, MAP_SHARED, mem_fd, 0);
        if (base == MAP_FAILED)
          throw std::system_error(errno, std::generic_category(), "mmap of the shared memory");
      }
      handle(c, base);
      if (::send(sock, &c, 1, MSG_NOSIGNAL) != 1) break;
    }
  } catch (const std::bad_alloc&) {
    report(worker_out_of_memory, "out of memory (std::bad_alloc)");
  } catch (const std::exception& e) {
    report(worker_failed, e.what());
  } catch (...) {
    report(worker_failed, "an exception of unknown type");
  }
  if (code != worker_done) send_all(sock, message, std::strlen(message));
  _exit(code);  // no atexit handlers, no destructors or leak check of our copy of the parent's state
}

}  // namespace

WorkerProcess::WorkerProcess(std::function<Handler()> make_handler) {
  mem_fd_ = memfd_create("moldfill-worker", MFD_CLOEXEC);
  if (mem_fd_ < 0) throw system_failure("memfd_create failed");
  int sv[2];
  if (socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, sv) != 0) {
    const auto err = system_failure("socketpair failed");
    close(mem_fd_);
    throw err;
  }
  registry().push_back(this);
  std::fflush(nullptr);
  const pid_t parent = getpid();
  pid_ = fork();
  if (pid_ < 0) {
    const auto err = system_failure("fork failed");
    close(sv[0]), close(sv[1]), close(mem_fd_);
    registry().pop_back();
    throw err;
  }
  if (pid_ == 0) {
    close(sv[0]);
    for (const WorkerProcess* w : registry())  // the other workers must see our parent's end only
      if (w != this && w->sock_ >= 0) close(w->sock_);
    serve(sv[1], mem_fd_, parent, make_handler);
  }
  close(sv[1]);
  sock_ = sv[0];
  // right after fork the worker's page tables map our pages: that much of its RSS is ours
  inherited_bytes_ = status_field_bytes(pid_, "VmRSS:");
}

WorkerProcess::~WorkerProcess() {
  if (sock_ >= 0) close(sock_);  // the end of the commands: the worker leaves its loop
  if (pid_ > 0) {
    int status = 0;
    while (waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
    }
  }
  auto& r = registry();
  r.erase(std::remove(r.begin(), r.end(), this), r.end());
  if (base_) munmap(base_, mapped_);
  if (mem_fd_ >= 0) close(mem_fd_);
}

void* WorkerProcess::reserve(std::size_t need) {
  if (need <= mapped_) return base_;
  const std::size_t bytes = std::max(need + need / 4, std::size_t{1} << 20);
  if (ftruncate(mem_fd_, static_cast<off_t>(bytes)) != 0) {
    const bool too_big = errno == EFBIG;
    const auto err = system_failure("cannot size the shared memory of the worker process to " +
                                    std::to_string(bytes) + " bytes");
    if (!too_big) throw err;
    throw std::runtime_error(std::string(err.what()) +
                             " (it counts against the file-size limit, ulimit -f: raise the limit or run "
                             "with --threads 1)");
  }
  if (base_) munmap(base_, mapped_), base_ = nullptr, mapped_ = 0;
  void* b = mmap(nullptr, bytes, PROT_READ | PROT_WRITE, MAP_SHARED, mem_fd_, 0);
  if (b == MAP_FAILED)
    throw system_failure("cannot map " + std::to_string(bytes) + " bytes of shared memory");
  base_ = b, mapped_ = bytes;
  return base_;
}

void WorkerProcess::send(char c) {
  if (pid_ <= 0) throw std::runtime_error("linear solver: its worker process has ended");
  for (;;) {
    if (::send(sock_, &c, 1, MSG_NOSIGNAL) == 1) return;
    if (errno != EINTR) fail("lost it (send: " + std::string(std::strerror(errno)) + ")");
  }
}

void WorkerProcess::wait() {
  if (pid_ <= 0) throw std::runtime_error("linear solver: its worker process has ended");
  char c = 0;
  for (;;) {
    const ssize_t r = ::recv(sock_, &c, 1, 0);
    if (r == 1) break;
    if (r < 0 && errno == EINTR) continue;
    fail(r < 0 ? "lost it (recv: " + std::string(std::strerror(errno)) + ")" : std::string());
  }
  if (c == failure_mark) fail(std::string());
}

// The worker is gone or going: its message (if it sent one), its exit status, one error.
void WorkerProcess::fail(const std::string& context) {
  std::string message;
  char buf[256];
  for (;;) {
    const ssize_t r = ::recv(sock_, buf, sizeof buf, 0);
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) break;
    message.append(buf, static_cast<std::size_t>(r));
  }
  if (!message.empty() && message[0] == failure_mark) message.erase(0, 1);
  close(sock_), sock_ = -1;
  int status = 0;
  pid_t done = 0;
  while ((done = waitpid(pid_, &status, 0)) < 0 && errno == EINTR) {
  }
  const pid_t pid = pid_;
  pid_ = -1;
  std::string what = "linear solver: its worker process (pid " + std::to_string(pid) + ") ";
  if (done != pid)
    what += "is lost";
  else if (WIFSIGNALED(status))
    what += "was killed by signal " + std::to_string(WTERMSIG(status)) + " (" + strsignal(WTERMSIG(status)) +
            (WTERMSIG(status) == SIGKILL ? "; out of memory?" : "") + ")";
  else if (WIFEXITED(status) && WEXITSTATUS(status) != worker_done)
    what += "failed with exit code " + std::to_string(WEXITSTATUS(status));
  else
    what += "ended unexpectedly";
  if (!message.empty()) what += ": " + message;
  if (!context.empty()) what += " [" + context + "]";
  throw std::runtime_error(what);
}

std::int64_t WorkerProcess::peak_memory_bytes() {
  std::int64_t sum = 0;
  for (const WorkerProcess* w : registry())
    if (w->pid_ > 0)
      sum += std::max<std::int64_t>(0, status_field_bytes(w->pid_, "VmHWM:") - w->inherited_bytes_ -
                                           status_field_bytes(w->pid_, "RssShmem:"));
  return sum;
}

}  // namespace moldfill::linalg::detail
