// CSV tables (io.h): numeric ones (one header line of column names, then rows of numbers,
// std::from_chars) and tables of text cells with RFC 4180 quoting.
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <optional>
#include <unordered_set>

#include "io/io.h"
#include "io/staged_files.h"

namespace talus::io {

int Table::column(std::string_view name) const {
  for (size_t j = 0; j < columns.size(); ++j)
    if (columns[j] == name) return static_cast<int>(j);
  return -1;
}

std::vector<double> Table::series(std::string_view name) const {
  const int j = column(name);
  if (j < 0) {
    std::string list;
    for (const auto& c : columns) list += (list.empty() ? "" : ", ") + c;
    throw ConfigError("table has no column '" + std::string(name) + "' (columns: " + list + ")");
  }
  std::vector<double> out;
  out.reserve(rows.size());
  for (const auto& r : rows) out.push_back(r[static_cast<size_t>(j)]);
  return out;
}

namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

std::string printable(std::string_view s) {
  std::string out;
  for (char c : s.substr(0, 40)) out += (static_cast<unsigned char>(c) < 0x20) ? '?' : c;
  if (s.size() > 40) out += "...";
  return out;
}

// one line at a time; line numbers are 1-based, the header is line 1
class CsvParser {
 public:
  explicit CsvParser(std::string file) : file_(std::move(file)) {}

  void line(std::string_view text) {
    ++line_no_;
    if (!text.empty() && text.back() == '\r') text.remove_suffix(1);
    if (line_no_ == 1) return header(text);
    if (text.empty()) {  // only allowed as trailing lines
      ++blank_run_;
      return;
    }
    if (blank_run_ > 0) fail(line_no_ - blank_run_, "expected a row of numbers, got an empty line");
    const size_t ncol = table_.columns.size();
    std::vector<double> row;
    row.reserve(ncol);
    size_t start = 0;
    while (true) {
      const size_t comma = text.find(',', start);
      const std::string_view cell =
          trim(text.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start));
      if (row.size() == ncol)
        fail(line_no_, "expected " + std::to_string(ncol) + " cells, got " +
                           std::to_string(count_cells(text)));
      row.push_back(number(cell, row.size()));
      if (comma == std::string_view::npos) break;
      start = comma + 1;
    }
    if (row.size() != ncol)
      fail(line_no_, "expected " + std::to_string(ncol) + " cells, got " + std::to_string(row.size()));
    table_.rows.push_back(std::move(row));
  }

  Table finish() {
    if (line_no_ == 0) fail(1, "expected a header line, got an empty file");
    return std::move(table_);
  }

  void reserve_rows(size_t n) { table_.rows.reserve(n); }

 private:
  [[noreturn]] void fail(size_t line, const std::string& what) const {
    throw ConfigError(file_ + ":" + std::to_string(line) + ": " + what);
  }

  static size_t count_cells(std::string_view text) {
    size_t n = 1;
    for (char c : text) n += (c == ',');
    return n;
  }

  // the header's cells are split and unquoted as in every CSV of talus (parse_text_csv), then trimmed
  void header(std::string_view text) {
    std::vector<std::string> names{std::string()};
    if (!trim(text).empty()) names = parse_text_csv(text, file_).columns;
    std::unordered_set<std::string> seen;
    for (const std::string& cell : names) {
      std::string name(trim(cell));
      if (name.empty())
        fail(1, "column " + std::to_string(table_.columns.size() + 1) + ": expected a column name, got an empty one");
      if (!seen.insert(name).second) fail(1, "expected unique column names, got '" + printable(name) + "' twice");
      table_.columns.push_back(std::move(name));
    }
  }

  double number(std::string_view cell, size_t j) const {
    double v = 0;
    const char* first = cell.data();
    const char* last = first + cell.size();
    if (!cell.empty() && *first == '+') ++first;  // from_chars does not take a leading '+'
    auto [p, ec] = std::from_chars(first, last, v);
    if (ec == std::errc::result_out_of_range && p == last) {
      // underflow to zero/subnormal is a value; overflow is not
      std::string s(first, last);
      errno = 0;
      v = std::strtod(s.c_str(), nullptr);
      if (!std::isinf(v)) return v;
    } else if (ec == std::errc() && p == last && first != last) {
      return v;
    }
    fail(line_no_, "column " + std::to_string(j + 1) + " (" + printable(table_.columns[j]) +
                       "): expected a number, got '" + printable(cell) + "'");
  }

  std::string file_;
  Table table_;
  size_t line_no_ = 0;
  size_t blank_run_ = 0;
};

}  // namespace

Table parse_csv(std::string_view text, std::string file) {
  CsvParser parser(std::move(file));
  size_t start = 0;
  while (start < text.size()) {
    size_t nl = text.find('\n', start);
    if (nl == std::string_view::npos) nl = text.size();
    parser.line(text.substr(start, nl - start));
    start = nl + 1;
  }
  return parser.finish();
}

Table read_csv(const std::filesystem::path& path) {
  // streams the file in blocks (a 500,000-row table is ~250 MB of text; only the rows are kept)
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw MissingInputError("cannot read " + path.string() + ": " + std::strerror(errno));
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  struct stat st {};
  const bool regular = ::fstat(fd, &st) == 0 && S_ISREG(st.st_mode);
  // a file of a staging folder parsed before in this process (a case's series: the findings, then the report)
  if (regular && staged_files::covers(path))
    if (std::optional<Table> t = staged_files::table_of(path, st)) return std::move(*t);
  CsvParser parser(path.string());
  const size_t file_size = regular ? static_cast<size_t>(st.st_size) : 0;
  size_t lines = 0;
  constexpr size_t kBlock = 1 << 20;
  std::unique_ptr<char[]> buf(new char[kBlock]);
  std::string carry;  // an incomplete line from the previous block
  for (;;) {
    const ssize_t n = ::read(fd, buf.get(), kBlock);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw MissingInputError("cannot read " + path.string() + ": " + std::strerror(errno));
    }
    if (n == 0) break;
    std::string_view block(buf.get(), static_cast<size_t>(n));
    size_t start = 0;
    while (true) {
      const size_t nl = block.find('\n', start);
      if (nl == std::string_view::npos) {
        carry.append(block.substr(start));
        break;
      }
      size_t length;
      if (!carry.empty()) {
        carry.append(block.substr(start, nl - start));
        parser.line(carry);
        length = carry.size();
        carry.clear();
      } else {
        parser.line(block.substr(start, nl - start));
        length = nl - start;
      }
      // after the first row, guess the row count from its length (one allocation, not ~20)
      if (++lines == 2 && file_size > 0) parser.reserve_rows(file_size / (length + 1) + 16);
      start = nl + 1;
    }
  }
  if (!carry.empty()) parser.line(carry);
  Table table = parser.finish();
  if (regular) staged_files::remember_table(path, st, table);
  return table;
}

int TextTable::column(std::string_view name) const {
  for (size_t i = 0; i < columns.size(); ++i)
    if (columns[i] == name) return static_cast<int>(i);
  return -1;
}

TextTable parse_text_csv(std::string_view text, const std::string& file) {
  std::vector<std::vector<std::string>> records;
  std::vector<int> starts;
  std::vector<std::string> row;
  std::string cell;
  bool quoted = false, any = false;
  int line = 1, record_line = 1, quote_line = 1;
  auto end_row = [&] {
    row.push_back(cell);
    cell.clear();
    if (!(row.size() == 1 && row[0].empty() && !any)) {  // a blank line is no row
      records.push_back(std::move(row));
      starts.push_back(record_line);
    }
    row.clear();
    any = false;
  };
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (quoted) {
      if (c == '"' && i + 1 < text.size() && text[i + 1] == '"') {
        cell += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        if (c == '\n') ++line;
        cell += c;
      }
      continue;
    }
    if (c == '"') {
      quoted = true;
      any = true;
      quote_line = line;
    } else if (c == ',') {
      row.push_back(cell);
      cell.clear();
      any = true;
    } else if (c == '\n') {
      end_row();
      record_line = ++line;
    } else if (c != '\r') {
      cell += c;
      any = true;
    }
  }
  if (quoted) throw ConfigError(file + ":" + std::to_string(quote_line) + ": a quoted cell is not closed");
  if (!cell.empty() || !row.empty() || any) end_row();
  if (records.empty()) throw ConfigError(file + ":1: empty table (expected a header line)");
  TextTable t;
  t.columns = std::move(records.front());
  for (size_t i = 1; i < records.size(); ++i) {
    if (records[i].size() != t.columns.size())
      throw ConfigError(file + ":" + std::to_string(starts[i]) + ": expected " + std::to_string(t.columns.size()) +
                        " cells, got " + std::to_string(records[i].size()));
    t.rows.push_back(std::move(records[i]));
    t.lines.push_back(starts[i]);
  }
  return t;
}

bool parse_number(const std::string& cell, double& value) {
  if (cell.empty()) return false;
  char* end = nullptr;
  value = std::strtod(cell.c_str(), &end);
  return end == cell.c_str() + cell.size();
}

}  // namespace talus::io
