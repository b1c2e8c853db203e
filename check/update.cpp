// `talus check --update`: writes or refreshes a baseline folder from a run folder.
// The target is replaced only when it is empty, absent or a talus folder (a manifest.json written
// by talus); the new baseline is assembled in a staging folder beside it and renamed into place,
// so a failed update leaves the old baseline as it was.
#include <algorithm>
#include <iostream>
#include <map>
#include <set>

#include "check/checker.h"
#include "check/files.h"
#include "io/errors.h"
#include "io/run_folder.h"

namespace talus::check {
namespace fs = std::filesystem;

namespace {
void do_update(const Options& o, UpdateResult& r, std::ostream& out) {
  std::error_code ec;
  fs::path target = o.baseline_dir;
  if (target.filename().empty()) target = target.parent_path();  // "dir/" -> "dir"
  // refuse before any work: the target must be talus's to replace
  if (fs::exists(target, ec) && fs::equivalent(target, o.run_dir, ec))
    throw UsageError(target.string() + ": the baseline folder is the run folder");
  if (std::string why; !io::run_folder::is_talus_folder(target, &why))
    throw CantCreateError(target.string() + ": " + why + "; not replaced (choose an empty or new folder, or a talus baseline)");
  const RunFolder run = read_run_folder(o.run_dir);
  {
    // a baseline inside the run folder, or the run folder inside the baseline, would copy itself
    const fs::path rt = fs::weakly_canonical(o.run_dir, ec), bt = fs::weakly_canonical(target, ec);
    auto inside = [](const fs::path& a, const fs::path& b) {
      auto [ia, ib] = std::mismatch(b.begin(), b.end(), a.begin(), a.end());
      return ia == b.end();
    };
    if (!ec && (inside(bt, rt) || inside(rt, bt)))
      throw UsageError(target.string() + ": the baseline folder and the run folder " + o.run_dir.string() + " contain one another");
  }

  // what the baseline holds: every file of a compared kind, and every file of no known kind
  std::vector<std::pair<std::string, std::string>> files;  // path, kind
  const FileSets sets = split_files(run);
  for (const auto& f : sets.run) {
    const FileKindInfo* k = kind_of(f, false);
    if (!k || k->compared) files.emplace_back(f, k ? k->name : "unknown kind");
  }
  for (const auto& c : run.cases)
    for (const auto& f : sets.by_case.at(c.id)) {
      const FileKindInfo* k = kind_of(f, true);
      if (!k || k->compared) files.emplace_back((fs::path(c.dir) / f).generic_string(), k ? k->name : "unknown kind");
    }
  std::sort(files.begin(), files.end());
  files.erase(std::unique(files.begin(), files.end()), files.end());
  for (const auto& [f, kind] : files)  // a link could point anywhere: a baseline holds files only
    if (fs::is_symlink(fs::symlink_status(run.root / f, ec)))
      throw ConfigError((run.root / f).string() + ": a symbolic link; a baseline is made of the run's own files");

  // hashes of the old baseline, to list what changes
  std::map<std::string, std::string> old_hash;
  for (const auto& f : files_below(target)) old_hash[f] = io::sha256_file(target / f);

  io::StagedRun staged(target);  // a failure before commit() leaves the old baseline as it was
  for (const auto& [f, kind] : files) {
    io::write_file(staged.dir() / f, read_text(run.root / f));
    ++r.by_kind[kind];
  }
  staged.commit();  // also lists the baseline's own files in its manifest.json

  const std::vector<std::string> now = files_below(target);
  const std::set<std::string> now_set(now.begin(), now.end());
  for (const auto& f : now) {
    auto it = old_hash.find(f);
    if (it == old_hash.end()) r.added.push_back(f);
    else if (it->second != io::sha256_file(target / f)) r.changed.push_back(f);
    else r.unchanged.push_back(f);
  }
  for (const auto& [f, h] : old_hash)
    if (!now_set.count(f)) r.removed.push_back(f);

  std::string kinds;
  for (const auto& [k, n] : r.by_kind) kinds += (kinds.empty() ? "" : ", ") + std::to_string(n) + " " + k;
  out << "baseline " << target.string() << " written from " << o.run_dir.string() << ": " << files.size() << " files ("
      << kinds << ")\n  " << r.added.size() << " added, " << r.changed.size() << " changed, " << r.removed.size()
      << " removed, " << r.unchanged.size() << " unchanged" << (o.verbose ? "" : " (--verbose lists them)") << "\n";
  if (o.verbose) {
    for (const auto& f : r.added) out << "  added    " << f << "\n";
    for (const auto& f : r.changed) out << "  changed  " << f << "\n";
    for (const auto& f : r.removed) out << "  removed  " << f << "\n";
  }
}
}  // namespace

UpdateResult update_baseline(const Options& options) {
  std::ostream& out = options.out ? *options.out : std::cout;
  std::ostream& err = options.err ? *options.err : std::cerr;
  UpdateResult r;
  try {
    do_update(options, r, out);
  } catch (const Error& e) {
    UpdateResult f;
    f.exit_code = e.exit_code();
    f.error = e.what();
    err << "talus check --update: error: " << e.what() << "\n";
    return f;
  } catch (const std::exception& e) {
    UpdateResult f;
    f.exit_code = kExitSoftware;
    f.error = e.what();
    err << "talus check --update: internal error: " << e.what() << "\n";
    return f;
  }
  return r;
}

}  // namespace talus::check
