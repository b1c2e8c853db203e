// File access of the regression checker (see files.h).
#include "check/files.h"

namespace talus::check {
namespace fs = std::filesystem;

std::string read_text(const fs::path& path) { return io::read_file(path); }

void write_text(const fs::path& path, std::string_view data) { io::write_file(path, data); }

std::string Json::where(const nlohmann::json::json_pointer& ptr) const {
  if (!doc.empty()) return doc.front().where(ptr);
  std::string p = ptr.to_string();
  return file + ": " + (p.empty() ? "/" : p);
}

Json load_json(const fs::path& path) {
  Json j;
  j.doc.push_back(io::JsonDoc::load(path));
  j.root = j.doc.front().root();
  j.file = j.doc.front().file();
  return j;
}

Csv load_csv(const fs::path& path) { return io::read_csv(path); }

}  // namespace talus::check
