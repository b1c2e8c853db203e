// libFuzzer target: JsonDoc::parse on arbitrary bytes.
// Properties checked (a violation aborts, which libFuzzer reports as a crash):
//  - the only exception is ConfigError, and its message starts with the file name;
//  - a parsed document re-parses from its own dump to an equal value;
//  - where() of every value names a position where that value's text starts (so our tokenizer
//    and nlohmann agree on the document's structure).
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "io/io.h"

using nlohmann::json;

namespace {

// byte offset of a 1-based (line, column in UTF-8 code points) position
size_t offset_of(const std::string& text, const std::vector<size_t>& line_starts, long line, long col) {
  if (line < 1 || static_cast<size_t>(line) > line_starts.size() || col < 1) std::abort();
  size_t off = line_starts[static_cast<size_t>(line - 1)];
  for (long c = 1; c < col; ++c) {
    if (off >= text.size()) std::abort();
    ++off;
    while (off < text.size() && (static_cast<unsigned char>(text[off]) & 0xC0) == 0x80) ++off;
  }
  return off;
}

bool starts_like(const json& v, char c) {
  switch (v.type()) {
    case json::value_t::object: return c == '{';
    case json::value_t::array: return c == '[';
    case json::value_t::string: return c == '"';
    case json::value_t::boolean: return c == (v.get<bool>() ? 't' : 'f');
    case json::value_t::null: return c == 'n';
    default: return c == '-' || (c >= '0' && c <= '9');
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const auto doc = talus::io::JsonDoc::parse(text, "fuzz.json");
    const auto again = talus::io::JsonDoc::parse(doc.root().dump(), "dump.json");
    if (again.root() != doc.root()) std::abort();
    std::vector<size_t> line_starts{0};
    for (size_t i = 0; i < text.size(); ++i)
      if (text[i] == '\n') line_starts.push_back(i + 1);
    // every container and every leaf (flatten() lists leaves; walk up to get the containers)
    std::vector<json::json_pointer> ptrs{json::json_pointer()};
    const json flat = doc.root().flatten();  // (items() of a temporary would dangle)
    for (const auto& item : flat.items()) {
      if (ptrs.size() > 4000) break;
      json::json_pointer p(item.key());
      while (!p.empty()) {
        ptrs.push_back(p);
        p = p.parent_pointer();
      }
    }
    for (const auto& p : ptrs) {
      const std::string w = doc.where(p);  // "fuzz.json:LINE:COL: POINTER"
      long line = 0, col = 0;
      int consumed = 0;
      if (std::sscanf(w.c_str(), "fuzz.json:%ld:%ld: %n", &line, &col, &consumed) != 2 || consumed == 0) std::abort();
      const size_t off = offset_of(text, line_starts, line, col);
      if (off >= text.size() || !starts_like(doc.root()[p], text[off])) std::abort();
    }
  } catch (const talus::ConfigError& e) {
    if (std::strncmp(e.what(), "fuzz.json:", 10) != 0) std::abort();
  }
  return 0;
}
