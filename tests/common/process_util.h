// Helpers of the tests that run the moldfill binary: start it (posix_spawn, stdout and stderr to
// a log file, extra environment entries), wait for it, run it through bash (for ulimit).
#pragma once

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

extern char** environ;

namespace moldfill::test {

/// Starts the binary with args (and extra NAME=VALUE environment entries), stdout and stderr to log.
inline pid_t spawn_moldfill(const std::vector<std::string>& args, const std::filesystem::path& log,
                            const std::vector<std::string>& env = {}) {
  std::vector<std::string> all = {MOLDFILL_BINARY};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::vector<std::string> env_store(env);
  for (char** e = environ; *e; ++e) env_store.emplace_back(*e);
  std::vector<char*> envp;
  for (auto& e : env_store) envp.push_back(e.data());
  envp.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, STDOUT_FILENO, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&fa, STDOUT_FILENO, STDERR_FILENO);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, MOLDFILL_BINARY, &fa, nullptr, argv.data(), envp.data());
  posix_spawn_file_actions_destroy(&fa);
  return rc == 0 ? pid : -1;
}

/// The exit code, or −signal when the process was killed by a signal.
inline int wait_for_exit(pid_t pid) {
  int status = 0;
  if (pid < 0 || waitpid(pid, &status, 0) != pid) return -1000;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status);
}

inline int run_moldfill_logged(const std::vector<std::string>& args, const std::filesystem::path& log,
                               const std::vector<std::string>& env = {}) {
  return wait_for_exit(spawn_moldfill(args, log, env));
}

/// Runs `bash -c "<prefix> moldfill <args>"` (prefix: e.g. "ulimit -f 400;"), output to log; the
/// exit code, or −signal when moldfill was killed by a signal (bash reports 128 + signal).
inline int run_moldfill_in_bash(const std::string& prefix, const std::vector<std::string>& args,
                                const std::filesystem::path& log) {
  std::string cmd = prefix + " exec '" + std::string(MOLDFILL_BINARY) + "'";
  for (const auto& a : args) cmd += " '" + a + "'";
  cmd += " > '" + log.string() + "' 2>&1";
  std::vector<std::string> all = {"/bin/bash", "-c", cmd};
  std::vector<char*> argv;
  for (auto& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = -1;
  if (posix_spawn(&pid, "/bin/bash", nullptr, nullptr, argv.data(), environ) != 0) return -1000;
  return wait_for_exit(pid);
}

/// Polls until pred() holds; false after timeout_s.
template <class Pred>
bool wait_until(Pred pred, double timeout_s) {
  const auto t0 = std::chrono::steady_clock::now();
  while (!pred()) {
    if (std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() > timeout_s)
      return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return true;
}

}  // namespace moldfill::test
