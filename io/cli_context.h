// Shared state of the talus command line: each subcommand's callback stores its exit code here.
#pragma once

namespace CLI { class App; }

namespace talus::cli {
struct Context {
  int exit_code = 0;  // set by the subcommand that ran (README "Exit codes")
};
}  // namespace talus::cli
