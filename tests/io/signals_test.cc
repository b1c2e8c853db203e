// SIGINT/SIGTERM: the first sets interrupted(), a second exits with 130; SIGXFSZ is ignored.
#include <signal.h>
#include <sys/resource.h>

#include <gtest/gtest.h>

#include "tests/io/test_util.h"

namespace talus::io {
namespace {

// each test runs in a child, so that the test runner's own signal dispositions stay untouched

TEST(Signals, FirstSignalSetsTheFlagInsteadOfKilling) {
  for (int sig : {SIGINT, SIGTERM}) {
    const auto r = test::run_in_child([sig]() -> std::string {
      install_signal_handlers();
      if (interrupted()) return "set too early";
      ::raise(sig);
      if (!interrupted()) return "not set";
      clear_interrupted();
      return interrupted() ? "not cleared" : "ok";
    });
    ASSERT_TRUE(WIFEXITED(r.status)) << "killed by signal " << WTERMSIG(r.status);
    EXPECT_EQ(r.output, "ok");
  }
}

TEST(Signals, SecondSignalExitsWith130) {
  const auto r = test::run_in_child([]() -> std::string {
    install_signal_handlers();
    ::raise(SIGINT);
    ::raise(SIGTERM);
    return "survived";
  });
  ASSERT_TRUE(WIFEXITED(r.status));
  EXPECT_EQ(WEXITSTATUS(r.status), 130);
  EXPECT_EQ(r.output, "");
}

TEST(Signals, FileSizeLimitDoesNotKillAfterInstall) {
  test::ScratchDir d;
  const auto r = test::run_in_child([&]() -> std::string {
    install_signal_handlers();
    struct rlimit lim {1024, 1024};
    ::setrlimit(RLIMIT_FSIZE, &lim);
    FILE* f = std::fopen((d / "x").c_str(), "w");
    if (f == nullptr) return "fopen";
    const std::string data(4096, 'x');
    const size_t n = std::fwrite(data.data(), 1, data.size(), f);
    const int flushed = std::fflush(f);
    std::fclose(f);
    return (n < data.size() || flushed != 0) ? "write failed" : "write succeeded";
  });
  ASSERT_TRUE(WIFEXITED(r.status)) << "killed by signal " << WTERMSIG(r.status);
  EXPECT_EQ(r.output, "write failed");
}

}  // namespace
}  // namespace talus::io
