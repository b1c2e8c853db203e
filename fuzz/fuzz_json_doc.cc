// libFuzzer target: JsonDoc::parse on arbitrary bytes.
// Properties checked (a violation aborts, which libFuzzer reports as a crash):
//  - the only exception is ConfigError, and its message starts with the file name;
//  - a parsed document re-parses from its own dump to an equal value;
//  - where() answers for every value with "file:line:col: pointer".
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string>

#include "io/io.h"

using nlohmann::json;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const auto doc = talus::io::JsonDoc::parse(text, "fuzz.json");
    const auto again = talus::io::JsonDoc::parse(doc.root().dump(), "dump.json");
    if (again.root() != doc.root()) std::abort();
    if (doc.where(json::json_pointer()).rfind("fuzz.json:", 0) != 0) std::abort();
    int n = 0;
    const json flat = doc.root().flatten();  // (items() of a temporary would dangle)
    for (const auto& item : flat.items()) {
      if (++n > 2000) break;
      const std::string w = doc.where(json::json_pointer(item.key()));
      if (w.rfind("fuzz.json:", 0) != 0 || w.find(": /") == std::string::npos) std::abort();
    }
  } catch (const talus::ConfigError& e) {
    if (std::strncmp(e.what(), "fuzz.json:", 10) != 0) std::abort();
  }
  return 0;
}
