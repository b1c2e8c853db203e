// write_file / read_file / sha256: checked writes that never leave a truncated file behind.
#include <sys/resource.h>
#include <sys/stat.h>

#include <gtest/gtest.h>

#include "tests/io/test_util.h"

namespace talus::io {
namespace {

namespace fs = std::filesystem;
using test::ScratchDir;

TEST(WriteFile, WritesReplacesAndLeavesNoTemporaryFile) {
  ScratchDir d;
  const auto p = d / "a.txt";
  write_file(p, "first");
  EXPECT_EQ(read_file(p), "first");
  write_file(p, std::string(100000, 'x'));
  EXPECT_EQ(read_file(p), std::string(100000, 'x'));
  EXPECT_EQ(test::entries(d.path), std::vector<std::string>{"a.txt"});
}

TEST(WriteFile, CreatesMissingParentFolders) {
  ScratchDir d;
  write_file(d / "x/y/z.csv", "t\n0\n");
  EXPECT_EQ(read_file(d / "x/y/z.csv"), "t\n0\n");
}

TEST(WriteFile, FileSizeLimitIsIoErrorNamingThePathAndKeepsTheOldFile) {
  // `ulimit -f`: the kernel refuses writes past RLIMIT_FSIZE with EFBIG (and SIGXFSZ, which
  // write_file ignores, so the child lives to report it)
  ScratchDir d;
  const auto p = d / "big.csv";
  write_file(p, "previous content\n");
  const auto r = test::run_in_child([&]() -> std::string {
    struct rlimit lim {4096, 4096};
    if (::setrlimit(RLIMIT_FSIZE, &lim) != 0) return "setrlimit failed";
    try {
      write_file(p, std::string(1 << 20, 'x'));
    } catch (const IoError& e) {
      return std::string("IoError ") + std::to_string(e.exit_code()) + " " + e.what();
    }
    return "no error";
  });
  ASSERT_TRUE(WIFEXITED(r.status)) << "child killed by signal " << WTERMSIG(r.status);
  EXPECT_EQ(r.output, "IoError 74 cannot write " + p.string() + ": File too large");
  EXPECT_EQ(read_file(p), "previous content\n");
  EXPECT_EQ(test::entries(d.path), std::vector<std::string>{"big.csv"});  // temp file removed
}

TEST(WriteFile, FullDiskIsIoErrorNamingThePath) {
  ScratchDir d;
  fs::create_directory(d / "small");
  test::TmpfsMount mnt(d / "small", 0, "size=64k");
  if (!mnt.ok()) GTEST_SKIP() << "cannot mount a tmpfs here (needs CAP_SYS_ADMIN); covered by the ulimit test";
  const auto p = d / "small/out.csv";
  try {
    write_file(p, std::string(1 << 20, 'x'));
    FAIL() << "a 1 MiB write to a 64 KiB tmpfs succeeded";
  } catch (const IoError& e) {
    EXPECT_EQ(std::string(e.what()), "cannot write " + p.string() + ": No space left on device");
  }
  EXPECT_TRUE(test::entries(d / "small").empty());
}

TEST(WriteFile, ParentThatIsAFileIsIoError) {
  ScratchDir d;
  write_file(d / "file", "x");
  try {
    write_file(d / "file/sub/out.txt", "y");
    FAIL();
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot write " + (d / "file/sub/out.txt").string()), std::string::npos)
        << e.what();
  }
}

TEST(ReadFile, MissingFileIsMissingInputErrorNamingThePath) {
  ScratchDir d;
  try {
    read_file(d / "nope.json");
    FAIL();
  } catch (const MissingInputError& e) {
    EXPECT_EQ(std::string(e.what()), "cannot read " + (d / "nope.json").string() + ": No such file or directory");
    EXPECT_EQ(e.exit_code(), 66);
  }
}

TEST(ReadFile, DirectoryIsMissingInputError) {
  ScratchDir d;
  EXPECT_THROW(
      {
        try {
          read_file(d.path);
        } catch (const MissingInputError& e) {
          EXPECT_EQ(std::string(e.what()), "cannot read " + d.path.string() + ": Is a directory");
          throw;
        }
      },
      MissingInputError);
}

TEST(ReadFile, PathBelowARegularFileIsMissingInputError) {
  ScratchDir d;
  write_file(d / "f", "x");
  try {
    read_file(d / "f/g");
    FAIL();
  } catch (const MissingInputError& e) {
    EXPECT_EQ(std::string(e.what()), "cannot read " + (d / "f/g").string() + ": Not a directory");
  }
}

TEST(ReadFile, UnreadableFileIsMissingInputError) {
  // as root, chmod 000 stops nobody: the read runs in a child that dropped to user nobody
  ScratchDir d;
  ::chmod(d.path.c_str(), 0755);
  const auto p = d / "secret.json";
  write_file(p, "{}");
  ::chmod(p.c_str(), 0);
  const auto r = test::run_in_child([&]() -> std::string {
    if (!test::drop_root_in_child()) return "cannot drop root";
    try {
      read_file(p);
    } catch (const MissingInputError& e) {
      return e.what();
    }
    return "read it";
  });
  ASSERT_NE(r.output, "cannot drop root");
  EXPECT_EQ(r.output, "cannot read " + p.string() + ": Permission denied");
}

TEST(Sha256, Fips180TestVectors) {
  // FIPS 180-2, appendix B
  EXPECT_EQ(sha256_hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(sha256_hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  EXPECT_EQ(sha256_hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
}

TEST(Sha256, FileIsStreamedAcrossBlocks) {
  // one million 'a' (FIPS 180-2 B.3), read in 64 KiB blocks
  ScratchDir d;
  write_file(d / "a", std::string(1000000, 'a'));
  EXPECT_EQ(sha256_file(d / "a"), "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
  EXPECT_THROW(sha256_file(d / "missing"), MissingInputError);
}

}  // namespace
}  // namespace talus::io
