// The worker process of the two-subdomain solver: its plumbing on its own (src/linalg/
// WorkerProcess.*: commands, shared memory, failures) and, through the program, a worker that
// fails (MOLDFILL_WORKER_FAULT) gives one clear error and nothing from the worker itself.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <new>
#include <stdexcept>
#include <string>

#include "../common/test_util.h"
#include "linalg/DirectSolver.h"
#include "linalg/WorkerProcess.h"

using namespace moldfill;
using linalg::detail::WorkerProcess;

namespace {

// A worker that adds the command's digit to the first int of the shared memory and throws on 'x'
// (runtime_error) and 'm' (bad_alloc).
WorkerProcess::Handler adder() {
  return [](char c, void* shared) {
    if (c == 'x') throw std::runtime_error("the handler gave up");
    if (c == 'm') throw std::bad_alloc();
    *static_cast<int*>(shared) += c - '0';
  };
}

std::string error_of(WorkerProcess& w, char c) {
  try {
    w.send(c);
    w.wait();
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

// Writes to `path` if destroyed in a process other than the one that made it (a worker unwinding
// our stack would destroy it).
struct WatchDestruction {
  pid_t owner = getpid();
  std::filesystem::path path;
  ~WatchDestruction() {
    if (getpid() != owner) std::ofstream(path) << "destroyed in the worker " << getpid() << "\n";
  }
};

}  // namespace

TEST(WorkerProcess, RunsCommandsOnTheSharedMemory) {
  WorkerProcess w(adder);
  auto* n = static_cast<int*>(w.reserve(sizeof(int)));
  *n = 40;
  w.send('2');
  w.wait();
  EXPECT_EQ(*n, 42);
  // growing the mapping keeps its content, and the worker maps the new size
  n = static_cast<int*>(w.reserve(std::size_t{8} << 20));
  EXPECT_EQ(*n, 42);
  w.send('5');
  w.wait();
  EXPECT_EQ(*n, 47);
  EXPECT_GT(WorkerProcess::peak_memory_bytes(), 0);
}

TEST(WorkerProcess, AFailingHandlerGivesOneErrorHereAndNothingThere) {
  test::TempDir tmp;
  const auto watch_file = tmp.path() / "destroyed";
  std::string msg;
  testing::internal::CaptureStderr();
  testing::internal::CaptureStdout();
  {
    WatchDestruction watch{getpid(), watch_file};
    WorkerProcess w(adder);
    w.reserve(sizeof(int));
    msg = error_of(w, 'x');
    EXPECT_NE(error_of(w, '1').find("has ended"), std::string::npos) << "a command after the failure";
  }
  const std::string out = testing::internal::GetCapturedStdout(),
                    err = testing::internal::GetCapturedStderr();
  EXPECT_NE(msg.find("the handler gave up"), std::string::npos) << msg;
  EXPECT_NE(msg.find("exit code 3"), std::string::npos) << msg;
  EXPECT_EQ(out + err, "") << "the worker wrote something";
  EXPECT_FALSE(std::filesystem::exists(watch_file)) << test::read_text(watch_file);
}

TEST(WorkerProcess, AnAllocationFailureIsReportedAsOutOfMemory) {
  WorkerProcess w(adder);
  w.reserve(sizeof(int));
  const std::string msg = error_of(w, 'm');
  EXPECT_NE(msg.find("out of memory"), std::string::npos) << msg;
  EXPECT_NE(msg.find("exit code 4"), std::string::npos) << msg;
  EXPECT_EQ(WorkerProcess::peak_memory_bytes(), 0) << "a failed worker still counted";
}

TEST(WorkerProcess, AKilledWorkerIsReportedWithItsSignal) {
  WorkerProcess w(adder);
  w.reserve(sizeof(int));
  ASSERT_EQ(kill(w.pid(), SIGKILL), 0);
  const std::string msg = error_of(w, '1');
  EXPECT_NE(msg.find("killed by signal 9"), std::string::npos) << msg;
}

TEST(WorkerProcess, AFailingMakeHandlerIsReportedByTheFirstCommand) {
  WorkerProcess w([]() -> WorkerProcess::Handler { throw std::runtime_error("no state for the worker"); });
  w.reserve(sizeof(int));
  const std::string msg = error_of(w, '1');
  EXPECT_NE(msg.find("no state for the worker"), std::string::npos) << msg;
}

// The whole program with the two-process solver (forced to split a small mesh) whose worker fails
// at its first factorization: exit status 1 and one error line, from this process, naming the
// worker and the cause. (Before, the worker unwound into its copy of main and printed its own
// "error:" line, then ran the output writers' destructors.)
TEST(WorkerProcess, AFailedWorkerStopsTheRunWithOneError) {
  test::TempDir tmp;
  for (const std::string fault : {"bad_alloc", "throw"}) {
    const auto dir = tmp.path() / fault, log = tmp.path() / (fault + ".log");
    const std::string cmd = "MOLDFILL_SPLIT_MIN=100 MOLDFILL_WORKER_FAULT=" + fault + " '" +
                            std::string(MOLDFILL_BINARY) + "' run quick -o '" + dir.string() +
                            "' --set mesh.nx=40 --set mesh.ny=6 --set time.end=0.02 --set output.fields=false"
                            " --set output.figures=false --threads 2 --quiet > '" +
                            log.string() + "' 2>&1";
    const int status = std::system(cmd.c_str());
    const std::string text = test::read_text(log);
    ASSERT_TRUE(WIFEXITED(status)) << text;
    EXPECT_EQ(WEXITSTATUS(status), 1) << text;
    std::size_t n_errors = 0;
    for (std::size_t at = text.find("error:"); at != std::string::npos; at = text.find("error:", at + 1))
      ++n_errors;
    EXPECT_EQ(n_errors, 1u) << text;
    EXPECT_NE(text.find("worker process"), std::string::npos) << text;
    EXPECT_NE(text.find(fault == "bad_alloc" ? "out of memory" : "MOLDFILL_WORKER_FAULT"), std::string::npos)
        << text;
  }
}
