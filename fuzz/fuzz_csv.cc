// libFuzzer target: parse_csv (the parser behind read_csv) on arbitrary bytes.
// Properties: only ConfigError escapes, naming "file:line"; every row has one value per column.
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string_view>

#include "io/io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const talus::io::Table t = talus::io::parse_csv(text, "fuzz.csv");
    if (t.columns.empty()) std::abort();
    for (const auto& row : t.rows)
      if (row.size() != t.columns.size()) std::abort();
    for (size_t j = 0; j < t.columns.size(); ++j)
      if (t.column(t.columns[j]) != static_cast<int>(j)) std::abort();
  } catch (const talus::ConfigError& e) {
    if (std::strncmp(e.what(), "fuzz.csv:", 9) != 0) std::abort();
  }
  return 0;
}
