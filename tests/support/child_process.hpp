#pragma once
// Runs the hexmpc binary (HEXMPC_BINARY) as a child process, as `ulimit -v` would under an optional
// address-space limit, and reports its exit code, output and peak resident memory (wait4's rusage:
// the child's own, whatever else runs on the machine). For the inputs that once took gigabytes:
// run in-process, they would take the test runner with them.
#include <fcntl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <string>
#include <vector>

#include "support/cli.hpp"

// AddressSanitizer reserves terabytes of address space: under it, the limit is not set (the peak
// resident memory is still measured).
#if defined(__SANITIZE_ADDRESS__)
#define HEXMPC_TEST_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define HEXMPC_TEST_ASAN 1
#endif
#endif

namespace hexmpc::test {

#ifdef HEXMPC_TEST_ASAN
inline constexpr bool kAddressSpaceLimited = false;
#else
inline constexpr bool kAddressSpaceLimited = true;
#endif

struct ChildResult {
  int code = -1;   // the exit code, or -1 when a signal ended it
  int signal = 0;  // the signal that ended it, or 0
  std::string out, err;
  long max_rss_kb = 0;  // peak resident memory [KiB]
};

/// Runs `hexmpc args...` with stdout and stderr in files of dir, under an address-space limit of
/// limit_kb KiB (0: none; none either under AddressSanitizer).
inline ChildResult run_binary(const std::vector<std::string>& args, const std::filesystem::path& dir,
                              long limit_kb = 0) {
  const std::string binary = HEXMPC_BINARY, out = (dir / "child.out").string(),
                    err = (dir / "child.err").string();
  std::vector<std::string> words{binary};
  words.insert(words.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& w : words) argv.push_back(w.data());
  argv.push_back(nullptr);
  const pid_t pid = fork();
  if (pid == 0) {  // only async-signal-safe calls until exec
    const int o = open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int e = open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (o < 0 || e < 0 || dup2(o, 1) < 0 || dup2(e, 2) < 0) _exit(126);
    if (limit_kb > 0 && kAddressSpaceLimited) {
      const rlimit r{static_cast<rlim_t>(limit_kb) * 1024, static_cast<rlim_t>(limit_kb) * 1024};
      if (setrlimit(RLIMIT_AS, &r) != 0) _exit(126);
    }
    execv(argv[0], argv.data());
    _exit(127);
  }
  ChildResult r;
  if (pid < 0) return r;
  int status = 0;
  rusage usage{};
  if (wait4(pid, &status, 0, &usage) != pid) return r;
  if (WIFEXITED(status)) r.code = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) r.signal = WTERMSIG(status);
  r.max_rss_kb = usage.ru_maxrss;
  r.out = read_file(out);
  r.err = read_file(err);
  return r;
}

}  // namespace hexmpc::test
