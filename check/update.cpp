// `talus check --update`: writes or refreshes a baseline folder from a run folder.
// The new baseline is assembled in a staging folder beside the target and renamed into place,
// so a failed update leaves the old baseline as it was.
#include <algorithm>
#include <iostream>
#include <map>
#include <set>

#include "check/checker.h"
#include "check/files.h"
#include "check/run_folder.h"
#include "io/errors.h"

namespace talus::check {
namespace fs = std::filesystem;

namespace {
std::vector<std::string> files_below(const fs::path& root) {
  std::vector<std::string> out;
  std::error_code ec;
  if (!fs::is_directory(root, ec)) return out;
  for (auto it = fs::recursive_directory_iterator(root, ec); !ec && it != fs::recursive_directory_iterator(); it.increment(ec))
    if (it->is_regular_file(ec)) out.push_back(it->path().lexically_relative(root).generic_string());
  std::sort(out.begin(), out.end());
  return out;
}


void do_update(const Options& o, UpdateResult& r, std::ostream& out) {
  std::error_code ec;
  const RunFolder run = read_run_folder(o.run_dir);
  fs::path target = o.baseline_dir;
  if (target.filename().empty()) target = target.parent_path();  // "dir/" -> "dir"
  if (fs::exists(target, ec) && fs::equivalent(target, o.run_dir, ec))
    throw UsageError(target.string() + ": the baseline folder is the run folder");
  if (fs::exists(target, ec) && !fs::is_directory(target, ec))
    throw CantCreateError(target.string() + ": exists and is not a folder");

  // what the baseline holds: manifest.json and each case's comparable files
  std::vector<std::string> files = {"manifest.json"};
  for (const auto& c : run.cases)
    for (const auto& f : comparable_files(run.root / c.dir)) files.push_back((fs::path(c.dir) / f).generic_string());
  std::sort(files.begin(), files.end());
  files.erase(std::unique(files.begin(), files.end()), files.end());

  // hashes of the old baseline, to list what changes
  std::map<std::string, std::string> old_hash;
  for (const auto& f : files_below(target)) old_hash[f] = io::sha256_file(target / f);

  io::StagedRun staged(target);  // a failure before commit() leaves the old baseline as it was
  for (const auto& f : files) io::write_file(staged.dir() / f, read_text(run.root / f));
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

  out << "baseline " << target.string() << " written from " << o.run_dir.string() << ": " << r.added.size()
      << " added, " << r.changed.size() << " changed, " << r.removed.size() << " removed, " << r.unchanged.size()
      << " unchanged\n";
  for (const auto& f : r.added) out << "  added    " << f << "\n";
  for (const auto& f : r.changed) out << "  changed  " << f << "\n";
  for (const auto& f : r.removed) out << "  removed  " << f << "\n";
}
}  // namespace

UpdateResult update_baseline(const Options& options) {
  std::ostream& out = options.out ? *options.out : std::cout;
  std::ostream& err = options.err ? *options.err : std::cerr;
  UpdateResult r;
  try {
    do_update(options, r, out);
  } catch (const std::exception& e) {
    UpdateResult f;
    f.exit_code = 2;
    f.error = e.what();
    err << "talus check --update: error: " << e.what() << "\n";
    return f;
  }
  return r;
}

}  // namespace talus::check
