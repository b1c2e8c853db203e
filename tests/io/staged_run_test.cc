// StagedRun, write_file_list, verify_run: an existing run folder is never modified until its
// replacement is complete, also when the writer is killed with SIGKILL.
#include <signal.h>
#include <sys/stat.h>

#include <fstream>

#include <gtest/gtest.h>

#include "io/paths.h"
#include "io/staged_files.h"
#include "tests/io/test_util.h"

namespace talus::io {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using test::ScratchDir;

// a committed run with a manifest and a few files
void make_run(const fs::path& target, const std::string& tag) {
  StagedRun run(target);
  write_file(run.dir() / "manifest.json", json{{"program", {{"name", "talus"}}}, {"tag", tag}}.dump(2));
  write_file(run.dir() / "cost.csv", "study,case\n" + tag + "\n");
  write_file(run.dir() / "free-motion/classical/timeseries.csv", "t,x\n0," + tag + "\n");
  run.commit();
}

TEST(StagedRun, StagingFolderIsHiddenBesideTheTargetAndMarkedIncomplete) {
  ScratchDir d;
  StagedRun run(d / "deep/out/run1");
  EXPECT_EQ(run.target(), d / "deep/out/run1");
  EXPECT_EQ(run.dir(), d / ("deep/out/.run1.staging-" + std::to_string(::getpid())));
  EXPECT_TRUE(fs::is_regular_file(run.dir() / "INCOMPLETE"));
  EXPECT_FALSE(fs::exists(run.target()));
}

TEST(StagedRun, CommitWritesTheFileListAndRemovesTheMarker) {
  ScratchDir d;
  make_run(d / "run", "a");
  EXPECT_EQ(test::entries(d.path), std::vector<std::string>{"run"});
  EXPECT_FALSE(fs::exists(d / "run/INCOMPLETE"));
  const json m = JsonDoc::load(d / "run/manifest.json").root();
  EXPECT_EQ(m["tag"], "a");  // the other fields are kept
  ASSERT_EQ(m["files"].size(), 2u);
  EXPECT_EQ(m["files"][0]["path"], "cost.csv");
  EXPECT_EQ(m["files"][0]["size"], 13);
  EXPECT_EQ(m["files"][0]["sha256"], sha256_hex("study,case\na\n"));
  EXPECT_EQ(m["files"][1]["path"], "free-motion/classical/timeseries.csv");
  EXPECT_TRUE(verify_run(d / "run"));
}

TEST(StagedRun, CommitCreatesTheManifestIfAbsent) {
  ScratchDir d;
  {
    StagedRun run(d / "run");
    write_file(run.dir() / "b.txt", "b");
    write_file(run.dir() / "a.txt", "a");
    run.commit();
  }
  const json m = JsonDoc::load(d / "run/manifest.json").root();
  EXPECT_EQ(m, json::parse(R"({"files": [
      {"path": "a.txt", "size": 1, "sha256": "ca978112ca1bbdcafac231b39a23dc4da786eff8147c4e72b9807785afee48bb"},
      {"path": "b.txt", "size": 1, "sha256": "3e23e8160039594a33894f6564e1b1348bbd7a0088d42c4acb73eeaed59c009d"}]})"));
  EXPECT_EQ(read_file(d / "run/manifest.json").substr(0, 15), "{\n  \"files\": [\n");  // 2-space indent
}

TEST(StagedRun, CommitReplacesAnExistingFolder) {
  ScratchDir d;
  {  // the old run has a file of its own (listed in its manifest) that the new one does not write
    StagedRun run(d / "run");
    write_file(run.dir() / "manifest.json", json{{"program", {{"name", "talus"}}}, {"tag", "old"}}.dump(2));
    write_file(run.dir() / "only-old.txt", "only in the old run");
    run.commit();
  }
  make_run(d / "run", "new");
  EXPECT_EQ(JsonDoc::load(d / "run/manifest.json").root()["tag"], "new");
  EXPECT_FALSE(fs::exists(d / "run/only-old.txt"));
  EXPECT_EQ(test::entries(d.path), std::vector<std::string>{"run"});  // no .old or .staging left
  EXPECT_TRUE(verify_run(d / "run"));
}

TEST(StagedRun, AFileTalusDidNotWriteIsNeverReplaced) {
  ScratchDir d;
  make_run(d / "run", "old");
  write_file(d / "run/stray.txt", "the user's");
  fs::create_directories(d / "run/free-motion/mine");
  const auto before = test::fingerprint(d / "run");
  try {
    make_run(d / "run", "new");
    ADD_FAILURE() << "a run holding a file of the user's was replaced";
  } catch (const CantCreateError& e) {
    EXPECT_NE(std::string(e.what()).find("2 entries that talus did not write"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("free-motion/mine/, stray.txt"), std::string::npos) << e.what();
  }
  EXPECT_EQ(test::fingerprint(d / "run"), before);
  EXPECT_EQ(test::entries(d.path), std::vector<std::string>{"run"});
  // talus's own entries are not foreign: the listed files, manifest.json, RUN/.check/
  fs::remove(d / "run/stray.txt");
  fs::remove(d / "run/free-motion/mine");
  fs::create_directories(d / "run/.check");
  write_file(d / "run/.check/check.json", "{}");
  EXPECT_EQ(foreign_entries(d / "run"), std::vector<std::string>{});
}

TEST(StagedRun, DestructionWithoutCommitLeavesThePreviousRunByteIdentical) {
  ScratchDir d;
  make_run(d / "run", "old");
  const auto before = test::fingerprint(d / "run");
  {
    StagedRun run(d / "run");
    write_file(run.dir() / "manifest.json", "{}");
    write_file(run.dir() / "cost.csv", "half");
    // an exception or an interruption unwinds here
  }
  EXPECT_EQ(test::fingerprint(d / "run"), before);
  EXPECT_EQ(test::entries(d.path), std::vector<std::string>{"run"});
}

// the parent folder holds the target and maybe dot-folders that are marked INCOMPLETE
void expect_only_target_and_marked_staging(const fs::path& parent) {
  for (const std::string& name : test::entries(parent)) {
    if (name == "run") continue;
    EXPECT_EQ(name.rfind(".run.staging-", 0), 0u) << name;
    EXPECT_TRUE(fs::exists(parent / name / "INCOMPLETE")) << name;
  }
}

TEST(StagedRun, SigkillInMidWriteLeavesThePreviousRunByteIdentical) {
  ScratchDir d;
  make_run(d / "run", "old");
  const auto before = test::fingerprint(d / "run");
  for (int delay_us : {0, 300, 2000, 10000}) {
    int ready[2];
    ASSERT_EQ(::pipe(ready), 0);
    const pid_t pid = ::fork();
    if (pid == 0) {
      ::close(ready[0]);
      try {
        StagedRun run(d / "run");
        for (int i = 0;; ++i) {
          write_file(run.dir() / ("case" + std::to_string(i % 50)) / ("f" + std::to_string(i) + ".csv"),
                     std::string(8192, static_cast<char>('a' + i % 26)));
          if (i == 20 && ::write(ready[1], "x", 1) != 1) ::_exit(3);
          if (i == 100000) run.commit();  // never reached before the kill
        }
      } catch (...) {
        ::_exit(2);
      }
    }
    ::close(ready[1]);
    char c;
    ASSERT_EQ(::read(ready[0], &c, 1), 1);  // the child is writing
    ::close(ready[0]);
    ::usleep(delay_us);
    ::kill(pid, SIGKILL);
    int status = 0;
    ::waitpid(pid, &status, 0);
    ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL) << "delay " << delay_us;
    EXPECT_EQ(test::fingerprint(d / "run"), before) << "delay " << delay_us;
    expect_only_target_and_marked_staging(d.path);
    EXPECT_TRUE(fs::exists(d / (".run.staging-" + std::to_string(pid))));
    // tidying up after the dead writer removes its staging folder, nothing else
    const auto done = recover_stale_runs(d / "run");
    ASSERT_EQ(done.size(), 1u);
    EXPECT_EQ(done[0], "removed " + (d / (".run.staging-" + std::to_string(pid))).string());
    EXPECT_EQ(test::entries(d.path), std::vector<std::string>{"run"});
    EXPECT_EQ(test::fingerprint(d / "run"), before);
  }
}

// a child commits runs in a loop; wherever the kill lands (writing, listing, renaming,
// removing the old folder), the target path holds a complete, verifiable run; with
// `exchange` false the commit uses two renames, and recover_stale_runs() puts the previous run
// back if the kill fell between them
void kill_around_commit(bool exchange) {
  ScratchDir d;
  make_run(d / "run", "gen0");
  for (int k = 0; k < 12; ++k) {
    int ready[2];
    ASSERT_EQ(::pipe(ready), 0);
    const pid_t pid = ::fork();
    if (pid == 0) {
      ::close(ready[0]);
      if (!exchange) ::setenv("TALUS_NO_RENAME_EXCHANGE", "1", 1);
      try {
        for (int gen = 1;; ++gen) {
          StagedRun run(d / "run");
          write_file(run.dir() / "manifest.json", json{{"program", {{"name", "talus"}}}, {"tag", "gen" + std::to_string(gen)}}.dump());
          for (int i = 0; i < 10; ++i)
            write_file(run.dir() / (std::string("f") + std::to_string(i)), std::string(2000 + i, static_cast<char>('a' + gen % 26)));
          run.commit();
          if (gen == 1 && ::write(ready[1], "x", 1) != 1) ::_exit(3);
        }
      } catch (...) {
        ::_exit(2);
      }
    }
    ::close(ready[1]);
    char c;
    ASSERT_EQ(::read(ready[0], &c, 1), 1);  // one generation committed
    ::close(ready[0]);
    ::usleep(static_cast<useconds_t>(k * 5000));  // spread over a generation (~60 ms here)
    ::kill(pid, SIGKILL);
    int status = 0;
    ::waitpid(pid, &status, 0);
    ASSERT_TRUE(WIFSIGNALED(status)) << "child exited with " << WEXITSTATUS(status);
    recover_stale_runs(d / "run");
    ASSERT_TRUE(fs::is_directory(d / "run")) << "iteration " << k;
    EXPECT_FALSE(fs::exists(d / "run/INCOMPLETE")) << "iteration " << k;
    EXPECT_TRUE(verify_run(d / "run")) << "iteration " << k;
    EXPECT_EQ(test::entries(d.path), std::vector<std::string>{"run"}) << "iteration " << k;
  }
}

TEST(StagedRun, SigkillAroundCommitAlwaysLeavesACompleteRun) { kill_around_commit(true); }

TEST(StagedRun, SigkillAroundTwoRenameCommitLeavesARecoverableRun) { kill_around_commit(false); }

TEST(StagedRun, TwoRenameCommitReplacesAnExistingFolder) {
  ScratchDir d;
  make_run(d / "run", "old");
  ::setenv("TALUS_NO_RENAME_EXCHANGE", "1", 1);
  make_run(d / "run", "new");
  ::unsetenv("TALUS_NO_RENAME_EXCHANGE");
  EXPECT_EQ(JsonDoc::load(d / "run/manifest.json").root()["tag"], "new");
  EXPECT_EQ(test::entries(d.path), std::vector<std::string>{"run"});
  EXPECT_TRUE(verify_run(d / "run"));
}

// the files of a staging folder: not fsynced one by one (the commit's syncfs covers them), their
// SHA-256 taken from the bytes written (io/staged_files.h)
TEST(StagedRun, OnlyTheStagingFolderIsCoveredAndOnlyWhileItIsStaged) {
  ScratchDir d;
  fs::path staging;
  {
    StagedRun run(d / "run");
    staging = run.dir();
    EXPECT_TRUE(staged_files::covers(run.dir() / "manifest.json"));
    EXPECT_TRUE(staged_files::covers(run.dir() / "study/case/timeseries.csv"));
    EXPECT_FALSE(staged_files::covers(run.dir() / "../outside.txt"));  // lexically outside
    EXPECT_FALSE(staged_files::covers(d / "run/manifest.json"));      // the target is not the staging folder
    EXPECT_FALSE(staged_files::covers(d / (run.dir().filename().string() + "-sibling/a.txt")));
    write_file(run.dir() / "a.txt", "a");
    run.commit();
    EXPECT_FALSE(staged_files::covers(staging / "a.txt"));  // committed: no longer staged
  }
  {
    StagedRun run(d / "other");
    staging = run.dir();
  }
  EXPECT_FALSE(staged_files::covers(staging / "a.txt"));  // abandoned: no longer staged
}

TEST(StagedRun, TheHashOfAWrittenFileIsRememberedWhileTheFileIsUnchanged) {
  ScratchDir d;
  StagedRun run(d / "run");
  const fs::path p = run.dir() / "study/case/poses.csv";
  write_file(p, "t,x\n0,1\n");
  struct stat st {};
  ASSERT_EQ(::stat(p.c_str(), &st), 0);
  EXPECT_EQ(staged_files::sha256_of(p, st), sha256_hex("t,x\n0,1\n"));
  // the same file with another size, or another file at that path (another inode), is not it
  { std::ofstream(p, std::ios::app) << "1,2\n"; }
  ASSERT_EQ(::stat(p.c_str(), &st), 0);
  EXPECT_EQ(staged_files::sha256_of(p, st), std::nullopt);
  { std::ofstream(run.dir() / "new.csv") << "t,x\n0,1\n"; }
  fs::rename(run.dir() / "new.csv", p);
  ASSERT_EQ(::stat(p.c_str(), &st), 0);
  EXPECT_EQ(staged_files::sha256_of(p, st), std::nullopt);
  // outside a staging folder nothing is remembered (write_file fsyncs there, and the file list hashes from disk)
  write_file(d / "plain.txt", "x");
  ASSERT_EQ(::stat((d / "plain.txt").c_str(), &st), 0);
  EXPECT_EQ(staged_files::sha256_of(d / "plain.txt", st), std::nullopt);
}

TEST(StagedRun, TheFileListHashesFromDiskWhatWasChangedAfterItsWrite) {
  ScratchDir d;
  {
    StagedRun run(d / "run");
    write_file(run.dir() / "kept.txt", "kept");
    write_file(run.dir() / "grown.txt", "short");
    write_file(run.dir() / "replaced.txt", "first");
    { std::ofstream(run.dir() / "grown.txt", std::ios::app) << " and longer"; }
    { std::ofstream(run.dir() / "new.tmp") << "second"; }  // as the video encoder renames its file into place
    fs::rename(run.dir() / "new.tmp", run.dir() / "replaced.txt");
    { std::ofstream(run.dir() / "unlisted.txt") << "not written by write_file"; }
    run.commit();
  }
  const json files = JsonDoc::load(d / "run/manifest.json").root()["files"];
  ASSERT_EQ(files.size(), 4u);
  const std::vector<std::pair<std::string, std::string>> want = {
      {"grown.txt", "short and longer"}, {"kept.txt", "kept"}, {"replaced.txt", "second"},
      {"unlisted.txt", "not written by write_file"}};
  for (size_t i = 0; i < want.size(); ++i) {
    EXPECT_EQ(files[i]["path"], want[i].first);
    EXPECT_EQ(files[i]["size"], want[i].second.size());
    EXPECT_EQ(files[i]["sha256"], sha256_hex(want[i].second)) << want[i].first;
  }
  EXPECT_TRUE(verify_run(d / "run"));
}

TEST(StagedRun, ATableOfTheStagingFolderIsParsedOnceWhileTheFileIsUnchanged) {
  ScratchDir d;
  StagedRun run(d / "run");
  const fs::path p = run.dir() / "study/case/timeseries.csv";
  write_file(p, "t,x\n0,1\n0.5,-2e-3\n");
  struct stat st {};
  ASSERT_EQ(::stat(p.c_str(), &st), 0);
  EXPECT_FALSE(staged_files::table_of(p, st).has_value());  // not read yet
  const Table first = read_csv(p);
  ASSERT_EQ(first.rows.size(), 2u);
  const std::optional<Table> kept = staged_files::table_of(p, st);
  ASSERT_TRUE(kept.has_value());
  EXPECT_EQ(kept->columns, first.columns);
  EXPECT_EQ(kept->rows, first.rows);
  const Table again = read_csv(p);
  EXPECT_EQ(again.columns, first.columns);
  EXPECT_EQ(again.rows, first.rows);
  // another file at that path is parsed anew
  { std::ofstream(run.dir() / "new.csv") << "t,x\n0,7\n"; }
  fs::rename(run.dir() / "new.csv", p);
  const Table replaced = read_csv(p);
  ASSERT_EQ(replaced.rows.size(), 1u);
  EXPECT_EQ(replaced.rows[0], (std::vector<double>{0, 7}));
  // outside a staging folder nothing is kept
  write_file(d / "plain.csv", "t\n1\n");
  (void)read_csv(d / "plain.csv");
  ASSERT_EQ(::stat((d / "plain.csv").c_str(), &st), 0);
  EXPECT_FALSE(staged_files::table_of(d / "plain.csv", st).has_value());
}

TEST(StagedRun, RecoverRestoresThePreviousRunOfADeadWriter) {
  // the state a kill between the two renames leaves: no target, the previous run at .run.old-PID
  ScratchDir d;
  make_run(d / "run", "old");
  const auto before = test::fingerprint(d / "run");
  const pid_t dead = ::fork();  // a process that has exited: its pid names a dead writer
  if (dead == 0) ::_exit(0);
  ASSERT_GT(dead, 0);
  ::waitpid(dead, nullptr, 0);
  const auto old = d / (".run.old-" + std::to_string(dead));
  fs::rename(d / "run", old);
  const auto done = recover_stale_runs(d / "run");
  ASSERT_EQ(done.size(), 1u);
  EXPECT_EQ(done[0], "restored " + (d / "run").string() + " from " + old.string());
  EXPECT_EQ(test::fingerprint(d / "run"), before);
  EXPECT_EQ(test::entries(d.path), std::vector<std::string>{"run"});
}

TEST(StagedRun, ParentThatIsARegularFileIsCantCreate) {
  ScratchDir d;
  write_file(d / "file", "x");
  try {
    StagedRun run(d / "file/run");
    FAIL();
  } catch (const CantCreateError& e) {
    EXPECT_EQ(e.exit_code(), 73);
    EXPECT_EQ(std::string(e.what()).rfind("cannot create output folder " + (d / "file/run").string() + ": ", 0), 0u)
        << e.what();
  }
  EXPECT_THROW(StagedRun run(d / "file"), CantCreateError);  // the target itself is a file
}

TEST(StagedRun, ReadOnlyParentIsCantCreate) {
  // permission bits: as root they are ignored, so the attempt runs in a child that dropped to nobody
  ScratchDir d;
  fs::create_directory(d / "ro");
  ::chmod(d.path.c_str(), 0755);
  ::chmod((d / "ro").c_str(), 0555);
  const auto r = test::run_in_child([&]() -> std::string {
    if (!test::drop_root_in_child()) return "cannot drop root";
    try {
      StagedRun run(d / "ro/run");
    } catch (const CantCreateError& e) {
      return std::to_string(::getpid()) + " " + e.what();
    }
    return "created";
  });
  ASSERT_NE(r.output, "cannot drop root");
  const std::string pid = r.output.substr(0, r.output.find(' '));
  EXPECT_EQ(r.output, pid + " cannot create output folder " + (d / "ro/run").string() + ": cannot create " +
                          (d / ("ro/.run.staging-" + pid)).string() + ": Permission denied");
}

TEST(StagedRun, ReadOnlyMountIsCantCreate) {
  // a read-only tmpfs stops root too (EROFS)
  ScratchDir d;
  fs::create_directory(d / "ro");
  test::TmpfsMount mnt(d / "ro", MS_RDONLY, "size=1m");
  if (!mnt.ok()) GTEST_SKIP() << "cannot mount a tmpfs here (needs CAP_SYS_ADMIN); ReadOnlyParentIsCantCreate covers it";
  try {
    StagedRun run(d / "ro/run");
    FAIL();
  } catch (const CantCreateError& e) {
    EXPECT_EQ(std::string(e.what()), "cannot create output folder " + (d / "ro/run").string() + ": cannot create " +
                                         (d / ("ro/.run.staging-" + std::to_string(::getpid()))).string() +
                                         ": Read-only file system");
  }
}

TEST(VerifyRun, DetectsAFlippedByteAMissingFileAndAnExtraFile) {
  ScratchDir d;
  make_run(d / "run", "v");
  const auto ts = d / "run/free-motion/classical/timeseries.csv";
  const std::string good = read_file(ts);

  std::string bad = good;
  bad[3] ^= 0x01;
  write_file(ts, bad);
  testing::internal::CaptureStderr();
  EXPECT_FALSE(verify_run(d / "run"));
  std::string err = testing::internal::GetCapturedStderr();
  EXPECT_NE(err.find(ts.string() + ": content differs: expected sha256 " + sha256_hex(good) + ", got " +
                     sha256_hex(bad)),
            std::string::npos)
      << err;

  write_file(ts, good);
  EXPECT_TRUE(verify_run(d / "run"));

  fs::remove(d / "run/cost.csv");
  write_file(d / "run/extra.txt", "?");
  testing::internal::CaptureStderr();
  EXPECT_FALSE(verify_run(d / "run"));
  err = testing::internal::GetCapturedStderr();
  EXPECT_NE(err.find((d / "run/cost.csv").string() + ": missing (listed in manifest.json)"), std::string::npos) << err;
  EXPECT_NE(err.find((d / "run/extra.txt").string() + ": extra file (not listed in manifest.json)"), std::string::npos)
      << err;
}

TEST(VerifyRun, DetectsATruncatedFileAndABadManifest) {
  ScratchDir d;
  make_run(d / "run", "v");
  write_file(d / "run/cost.csv", "study");
  testing::internal::CaptureStderr();
  EXPECT_FALSE(verify_run(d / "run"));
  EXPECT_NE(testing::internal::GetCapturedStderr().find("cost.csv: size differs: expected 13, got 5"), std::string::npos);

  write_file(d / "run/manifest.json", "{\"files\": 3}");
  testing::internal::CaptureStderr();
  EXPECT_FALSE(verify_run(d / "run"));
  EXPECT_NE(testing::internal::GetCapturedStderr().find("manifest.json:1:11: /files: expected a list of files"),
            std::string::npos);
  EXPECT_THROW(verify_run(d / "nothing"), MissingInputError);
}

}  // namespace
}  // namespace talus::io
