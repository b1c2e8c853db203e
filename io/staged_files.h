// What write_file, read_csv and StagedRun share about the staging folders of this process
// (internal to io/): a file written by write_file under a registered staging folder is not fsynced
// on its own, its size and SHA-256 are taken from the bytes in memory for the file list, and a
// table read_csv parsed from such a file is parsed once (the findings and the report both read a
// case's timeseries.csv).
//
// Why no fsync per file there: StagedRun::commit calls syncfs on the staging folder's file system
// after the file list is written and before the folder is renamed into place, which writes back
// and waits for every file and folder entry of the run, so the run that appears under the target
// path is on disk as a whole, as before. It syncs through a descriptor of the staging folder
// opened when the folder was made, so it reports any write error of the file system since then
// (Linux >= 5.8), as the fsyncs did for each file. A crash before that leaves only the staging
// folder, which is never the run (README "Nothing lost"). Files written by other means inside
// the staging folder (videos) relied on that syncfs already.
#pragma once
#include <sys/stat.h>

#include <filesystem>
#include <optional>
#include <string>

#include "io/io.h"

namespace talus::io::staged_files {

// `dir` (absolute and normal, as StagedRun makes it) is a staging folder until end(dir)
void begin(const std::filesystem::path& dir);
// forgets the folder and what was written in it (idempotent)
void end(const std::filesystem::path& dir);
// true if `path` lies in a registered staging folder (then write_file neither fsyncs it nor
// hashes it from disk later)
bool covers(const std::filesystem::path& path);
// remembers the SHA-256 of what write_file just put at `path` (st: the file's status after the rename)
void remember(const std::filesystem::path& path, const struct stat& st, std::string sha256);
// the SHA-256 remembered for `path` if the file is still the one write_file wrote: same device,
// inode, size, modification and change times (a file replaced since is another inode; talus
// rewrites no file in place, and one rewritten so by another program would have to keep its size
// and both times to the nanosecond); nothing otherwise, and the caller hashes the file from disk
std::optional<std::string> sha256_of(const std::filesystem::path& path, const struct stat& st);

// the table read_csv parsed from `path` (a file of a staging folder) earlier in this process, if
// the file is still that one (as sha256_of)
std::optional<Table> table_of(const std::filesystem::path& path, const struct stat& st);
// keeps a copy of what read_csv parsed from `path` (st: the file's status when it was read) if the
// file lies in a staging folder and the tables kept stay within kTableBytes of numbers
inline constexpr size_t kTableBytes = size_t{32} << 20;
void remember_table(const std::filesystem::path& path, const struct stat& st, const Table& table);

}  // namespace talus::io::staged_files
