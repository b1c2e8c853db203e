// Helpers of the io tests: scratch folders, folder fingerprints, running code in a child process.
#pragma once
#include <sys/mount.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <map>
#include <string>

#include "io/io.h"

namespace talus::io::test {

namespace fs = std::filesystem;

// a fresh folder under the system temp dir, removed (with everything in it) at scope exit
struct ScratchDir {
  fs::path path;
  ScratchDir() {
    std::string tmpl = (fs::temp_directory_path() / "talus-io-test-XXXXXX").string();
    if (::mkdtemp(tmpl.data()) == nullptr) std::abort();
    path = tmpl;
  }
  ~ScratchDir() {
    std::error_code ec;
    fs::permissions(path, fs::perms::owner_all, fs::perm_options::add, ec);
    fs::remove_all(path, ec);
  }
  fs::path operator/(const std::string& s) const { return path / s; }
};

// every entry under dir (hidden ones too): relative path -> "dir" or the file's SHA-256
inline std::map<std::string, std::string> fingerprint(const fs::path& dir) {
  std::map<std::string, std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    const std::string rel = e.path().lexically_relative(dir).generic_string();
    out[rel] = e.is_directory() ? "dir" : sha256_file(e.path());
  }
  return out;
}

// names of the entries directly in dir, sorted
inline std::vector<std::string> entries(const fs::path& dir) {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(dir)) out.push_back(e.path().filename().string());
  std::sort(out.begin(), out.end());
  return out;
}

struct ChildResult {
  int status = 0;      // waitpid status
  std::string output;  // what the child returned (or "exception: ..." for an uncaught one)
};

// runs fn in a forked child (never returning into the test framework there) and collects the
// string it returns through a pipe
inline ChildResult run_in_child(const std::function<std::string()>& fn) {
  int fds[2];
  if (::pipe(fds) != 0) std::abort();
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::close(fds[0]);
    std::string out;
    try {
      out = fn();
    } catch (const std::exception& e) {
      out = std::string("exception: ") + e.what();
    }
    size_t off = 0;
    while (off < out.size()) {
      const ssize_t n = ::write(fds[1], out.data() + off, out.size() - off);
      if (n <= 0) break;
      off += static_cast<size_t>(n);
    }
    ::_exit(0);
  }
  ::close(fds[1]);
  ChildResult r;
  char buf[4096];
  ssize_t n;
  while ((n = ::read(fds[0], buf, sizeof buf)) > 0) r.output.append(buf, static_cast<size_t>(n));
  ::close(fds[0]);
  ::waitpid(pid, &r.status, 0);
  return r;
}

// tests run as root, which ignores permission bits: drop to an unprivileged user (nobody,
// 65534) inside a child so that chmod means something; false if that is impossible
inline bool drop_root_in_child() {
  if (::geteuid() != 0) return true;
  return ::setgid(65534) == 0 && ::setuid(65534) == 0;
}

// a tmpfs mounted over dir for the scope (needs CAP_SYS_ADMIN); ok() false if the mount failed
struct TmpfsMount {
  fs::path dir;
  bool mounted = false;
  TmpfsMount(const fs::path& d, unsigned long flags, const char* options) : dir(d) {
    mounted = ::mount("tmpfs", d.c_str(), "tmpfs", flags, options) == 0;
  }
  ~TmpfsMount() {
    if (mounted) ::umount2(dir.c_str(), MNT_DETACH);
  }
  bool ok() const { return mounted; }
};

}  // namespace talus::io::test
