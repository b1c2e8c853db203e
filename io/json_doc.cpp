// JsonDoc: strict JSON parsing (nlohmann-json SAX) plus a map from JSON pointer to file position.
//
// Two passes over the text:
//  1. nlohmann's SAX parser (iterative, no recursion) feeds a small DOM builder of ours, which
//     rejects duplicate keys, nesting deeper than kMaxDepth and non-finite numbers *before* the
//     offending value is built, so a 10,000-deep input never grows a deep DOM (or a deep stack).
//     Syntax errors and trailing garbage come from nlohmann with a byte offset, turned into
//     line:column here.
//  2. Our own tokenizer (below) walks the same text and records where every value starts.
//     nlohmann does not expose value positions: its SAX events carry no offsets and the DOM keeps
//     none, so the only way to say "file:line:col" for a value is to re-scan the text. The
//     tokenizer emits the same event sequence as nlohmann's SAX parser, so "the k-th event"
//     means the same token in both passes; a rejected event of pass 1 is located by pass 2.
#include <cmath>
#include <string>
#include <unordered_set>
#include <utility>
#include <vector>

#include <algorithm>

#include "io/io.h"
#include "io/paths.h"

using nlohmann::json;

namespace talus::io {

namespace {

constexpr size_t kMaxDepth = 256;

// --- positions ---------------------------------------------------------------------------------

struct LineCol {
  int line = 1, col = 1;
};

// 1-based line and column of byte `offset`; columns count UTF-8 code points (a tab counts 1)
LineCol line_col(std::string_view text, size_t offset) {
  offset = std::min(offset, text.size());
  LineCol lc;
  for (size_t i = 0; i < offset; ++i) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    if (c == '\n') {
      ++lc.line;
      lc.col = 1;
    } else if ((c & 0xC0) != 0x80) {
      ++lc.col;
    }
  }
  return lc;
}

// forward-only line/column counter (offsets must not decrease), linear over a whole document
struct LineColCursor {
  std::string_view text;
  size_t off = 0;
  LineCol lc;
  LineCol at(size_t offset) {
    offset = std::min(offset, text.size());
    for (; off < offset; ++off) {
      const unsigned char c = static_cast<unsigned char>(text[off]);
      if (c == '\n') {
        ++lc.line;
        lc.col = 1;
      } else if ((c & 0xC0) != 0x80) {
        ++lc.col;
      }
    }
    return lc;
  }
};

std::string loc(const std::string& file, LineCol lc) {
  return file + ":" + std::to_string(lc.line) + ":" + std::to_string(lc.col);
}

// JSON pointer escaping of one reference token (RFC 6901)
void append_token(std::string& ptr, std::string_view key) {
  ptr += '/';
  for (char c : key) {
    if (c == '~')
      ptr += "~0";
    else if (c == '/')
      ptr += "~1";
    else
      ptr += c;
  }
}

void append_utf8(std::string& out, unsigned cp) {
  if (cp < 0x80) {
    out += static_cast<char>(cp);
  } else if (cp < 0x800) {
    out += static_cast<char>(0xC0 | (cp >> 6));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  } else if (cp < 0x10000) {
    out += static_cast<char>(0xE0 | (cp >> 12));
    out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  } else {
    out += static_cast<char>(0xF0 | (cp >> 18));
    out += static_cast<char>(0x80 | ((cp >> 12) & 0x3F));
    out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  }
}

int hex4(std::string_view s, size_t i) {
  if (i + 4 > s.size()) return -1;
  int v = 0;
  for (size_t k = i; k < i + 4; ++k) {
    const char c = s[k];
    v <<= 4;
    if (c >= '0' && c <= '9')
      v |= c - '0';
    else if (c >= 'a' && c <= 'f')
      v |= c - 'a' + 10;
    else if (c >= 'A' && c <= 'F')
      v |= c - 'A' + 10;
    else
      return -1;
  }
  return v;
}

// decodes the inside of a JSON string literal (as nlohmann does), tolerant of bad input
std::string unescape(std::string_view raw) {
  std::string out;
  out.reserve(raw.size());
  for (size_t i = 0; i < raw.size(); ++i) {
    if (raw[i] != '\\' || i + 1 >= raw.size()) {
      out += raw[i];
      continue;
    }
    const char e = raw[++i];
    switch (e) {
      case 'b': out += '\b'; break;
      case 'f': out += '\f'; break;
      case 'n': out += '\n'; break;
      case 'r': out += '\r'; break;
      case 't': out += '\t'; break;
      case 'u': {
        int cp = hex4(raw, i + 1);
        if (cp < 0) break;
        i += 4;
        if (cp >= 0xD800 && cp <= 0xDBFF && i + 2 < raw.size() && raw[i + 1] == '\\' &&
            raw[i + 2] == 'u') {
          const int lo = hex4(raw, i + 3);
          if (lo >= 0xDC00 && lo <= 0xDFFF) {
            cp = 0x10000 + ((cp - 0xD800) << 10) + (lo - 0xDC00);
            i += 6;
          }
        }
        append_utf8(out, static_cast<unsigned>(cp));
        break;
      }
      default: out += e; break;  // \" \\ \/
    }
  }
  return out;
}

// --- the tokenizer (pass 2) -----------------------------------------------------------------------

// Walks JSON text, emitting nlohmann's SAX event sequence (start_object, key, end_object,
// start_array, end_array, one event per scalar) and recording the start of every value under its
// JSON pointer. Iterative (an explicit frame stack), bounds-checked, never throws on bad input:
// it only has to be right on text that nlohmann accepted (up to the event it stops at).
struct Tokenizer {
  std::string_view text;
  std::vector<std::pair<std::string, std::pair<int, int>>>* positions = nullptr;

  // filled when the scan stops at event `stop`
  size_t hit_offset = 0;
  std::string hit_pointer;
  bool hit = false;

  static bool is_ws(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }

  // returns true if event `stop` was reached (then hit_* are set)
  bool scan(size_t stop) {
    struct Frame {
      bool object;
      bool want_key;
      size_t index;
      size_t base_len;  // length of the container's own pointer
    };
    std::vector<Frame> frames;
    std::string ptr;
    LineColCursor cursor{text, 0, LineCol{}};
    size_t event = 0;
    size_t i = 0;
    const size_t n = text.size();
    if (n >= 3 && text.compare(0, 3, "\xEF\xBB\xBF") == 0) i = 3;  // nlohmann skips a UTF-8 BOM

    auto emit = [&](size_t offset) {
      if (event == stop) {
        hit = true;
        hit_offset = offset;
        hit_pointer = ptr;
        return true;
      }
      ++event;
      return false;
    };
    auto record = [&](size_t offset) {
      if (positions == nullptr) return;
      const LineCol lc = cursor.at(offset);
      positions->emplace_back(ptr, std::make_pair(lc.line, lc.col));
    };
    auto string_end = [&](size_t start) {  // start at the opening quote; returns index past closing
      size_t k = start + 1;
      while (k < n && text[k] != '"') k += (text[k] == '\\') ? 2 : 1;
      return std::min(k + 1, n);
    };

    while (true) {
      while (i < n && is_ws(text[i])) ++i;
      if (i >= n) return false;
      const char c = text[i];
      if (!frames.empty()) {
        Frame& f = frames.back();
        if (c == ',') {
          if (f.object) f.want_key = true;
          ++i;
          continue;
        }
        if (c == '}' || c == ']') {
          ptr.resize(f.base_len);
          if (emit(i)) return true;
          frames.pop_back();
          ++i;
          if (frames.empty()) return false;  // the root value is complete
          continue;
        }
        if (f.object && f.want_key) {
          if (c != '"') return false;
          const size_t end = string_end(i);
          ptr.resize(f.base_len);
          append_token(ptr, unescape(text.substr(i + 1, end > i + 1 ? end - i - 2 : 0)));
          if (emit(i)) return true;
          f.want_key = false;
          i = end;
          while (i < n && is_ws(text[i])) ++i;
          if (i >= n || text[i] != ':') return false;
          ++i;
          continue;
        }
        if (!f.object) {
          ptr.resize(f.base_len);
          append_token(ptr, std::to_string(f.index++));
        }
      }
      // a value starts at i; ptr is its pointer
      record(i);
      if (c == '{' || c == '[') {
        if (emit(i)) return true;
        frames.push_back({c == '{', c == '{', 0, ptr.size()});
        ++i;
        continue;
      }
      size_t end;
      if (c == '"') {
        end = string_end(i);
      } else {
        end = i;
        while (end < n && !is_ws(text[end]) && text[end] != ',' && text[end] != ']' &&
               text[end] != '}' && text[end] != ':')
          ++end;
        if (end == i) end = i + 1;
      }
      if (emit(i)) return true;
      i = end;
      if (frames.empty()) return false;  // a scalar root
    }
  }
};

// --- the DOM builder (pass 1) -----------------------------------------------------------------

enum class Fail { none, syntax, depth, duplicate, non_finite };

struct Builder {
  json& root;
  std::vector<json*> stack;                         // open containers, innermost last
  std::vector<std::unordered_set<std::string>> keys;  // keys seen, one set per open object
  json* member = nullptr;                           // value slot of the last key
  size_t events = 0;                                // events accepted so far

  Fail fail = Fail::none;
  std::string dup_key;
  size_t err_byte = 0;
  std::string err_token, err_what;
  int err_id = 0;

  explicit Builder(json& r) : root(r) {}

  json* add(json&& v) {
    if (stack.empty()) {
      root = std::move(v);
      return &root;
    }
    json& top = *stack.back();
    if (top.is_array()) {
      top.get_ref<json::array_t&>().push_back(std::move(v));
      return &top.get_ref<json::array_t&>().back();
    }
    *member = std::move(v);
    return member;
  }
  bool scalar(json&& v) {
    add(std::move(v));
    ++events;
    return true;
  }
  bool null() { return scalar(json(nullptr)); }
  bool boolean(bool b) { return scalar(json(b)); }
  bool number_integer(json::number_integer_t v) { return scalar(json(v)); }
  bool number_unsigned(json::number_unsigned_t v) { return scalar(json(v)); }
  bool number_float(json::number_float_t v, const json::string_t&) {
    if (!std::isfinite(v)) {
      fail = Fail::non_finite;
      return false;
    }
    return scalar(json(v));
  }
  bool string(json::string_t& s) { return scalar(json(std::move(s))); }
  bool binary(json::binary_t& b) { return scalar(json::binary(std::move(b))); }
  bool open(json::value_t type) {
    if (stack.size() >= kMaxDepth) {
      fail = Fail::depth;
      return false;
    }
    stack.push_back(add(json(type)));
    ++events;
    return true;
  }
  bool start_object(std::size_t) {
    if (!open(json::value_t::object)) return false;
    keys.emplace_back();
    return true;
  }
  bool start_array(std::size_t) { return open(json::value_t::array); }
  bool end_object() {
    stack.pop_back();
    keys.pop_back();
    ++events;
    return true;
  }
  bool end_array() {
    stack.pop_back();
    ++events;
    return true;
  }
  bool key(json::string_t& k) {
    if (!keys.back().insert(k).second) {
      fail = Fail::duplicate;
      dup_key = k;
      return false;
    }
    member = &(*stack.back())[k];
    ++events;
    return true;
  }
  bool parse_error(std::size_t byte, const std::string& token, const json::exception& ex) {
    fail = Fail::syntax;
    err_byte = byte;
    err_token = token;
    err_what = ex.what();
    err_id = ex.id;
    return false;
  }
};

// at most 40 bytes of `s`, control characters and broken UTF-8 shown as '?'
std::string shorten(std::string_view s) {
  constexpr size_t kMax = 40;
  std::string out;
  size_t i = 0;
  while (i < s.size() && out.size() < kMax) {
    const unsigned char c = static_cast<unsigned char>(s[i]);
    size_t len = c < 0x80 ? 1 : (c >> 5) == 6 ? 2 : (c >> 4) == 14 ? 3 : (c >> 3) == 30 ? 4 : 0;
    bool valid = len > 0 && i + len <= s.size();
    for (size_t k = 1; valid && k < len; ++k) valid = (static_cast<unsigned char>(s[i + k]) & 0xC0) == 0x80;
    if (!valid || c < 0x20 || c == 0x7F) {
      out += '?';
      ++i;
    } else {
      out.append(s.substr(i, len));
      i += len;
    }
  }
  if (i < s.size()) out += "...";
  return out;
}

struct SyntaxError {
  size_t offset;        // byte offset of the offending token (or character)
  std::string message;  // "syntax error ...: expected X, got Y"
};

// nlohmann reports "syntax error while parsing CONTEXT - PROBLEM; expected X" with the number of
// characters read (the offending one included) and its token text; turn that into the place of
// the offending token and an "expected X, got Y" message
SyntaxError describe_syntax_error(std::string_view text, size_t byte, const std::string& token,
                                  const std::string& what) {
  std::string s = what.substr(std::min(what.size(), what.find("syntax error")));
  std::string context = "value", expected, got, problem;
  const std::string wp = "syntax error while parsing ";
  const size_t dash = s.find(" - ");
  if (s.compare(0, wp.size(), wp) == 0 && dash != std::string::npos && dash > wp.size())
    context = s.substr(wp.size(), dash - wp.size());
  std::string rest = dash == std::string::npos ? s : s.substr(dash + 3);
  const size_t exp = rest.rfind("; expected ");
  if (exp != std::string::npos) {
    expected = rest.substr(exp + 11);
    rest.resize(exp);
  }
  size_t off = std::min(byte > 0 ? byte - 1 : 0, text.size());  // the last character read
  const size_t last_read = rest.find("; last read: ");
  if (last_read == std::string::npos) {
    // a whole token nobody expected: point at its first character
    if (rest.rfind("unexpected ", 0) == 0) got = rest.substr(11);
    // nlohmann's token text is reset only for strings and numbers; other tokens have a known size
    size_t len = 1;  // [ ] { } , :
    if (got == "'true'" || got == "'null'")
      len = 4;
    else if (got == "'false'")
      len = 5;
    else if (got == "string literal" || got == "number literal")
      len = token.size();
    if (byte > text.size())
      off = text.size();  // end of input
    else if (len <= byte)
      off = byte - len;
  } else {
    // the lexer could not read a token (nlohmann's token text may carry earlier characters, so
    // take it from the file instead)
    problem = rest.substr(0, last_read);
    size_t start = off;
    if (problem.rfind("invalid string", 0) == 0) {
      got = "'" + shorten(token) + "'";
      const size_t end = std::min(byte, text.size());
      if (problem.find("missing closing quote") != std::string::npos && token.size() <= end)
        off = end - token.size();  // an unterminated string: point at its opening quote
    } else {
      auto word = [](char c) {
        return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '+' ||
               c == '-' || c == '.';
      };
      while (start > 0 && word(text[start - 1])) --start;
      // the word read so far, with the offending character if it is part of the word
      const size_t end = (off < text.size() && (word(text[off]) || off == start)) ? off + 1 : off;
      got = "'" + shorten(text.substr(start, end - start)) + "'";
      off = start;
    }
  }
  if (expected.empty()) expected = context == "value" ? "a JSON value" : "a valid " + context;
  std::string out = "syntax error" + (context == "value" ? std::string() : " in " + context) +
                    ": expected " + expected + ", got " + (got.empty() ? "'" + shorten(token) + "'" : got);
  if (!problem.empty()) out += " (" + problem + ")";
  return {off, out};
}

std::string json_quote(const std::string& s) {
  return json(s).dump(-1, ' ', false, json::error_handler_t::replace);
}

}  // namespace

JsonDoc JsonDoc::parse(std::string text, std::string file_name) {
  JsonDoc doc;
  doc.file_ = std::move(file_name);
  // nlohmann's lexer takes a NUL byte for the end of the input, which would accept anything
  // after it: JSON text never holds one (RFC 8259), so it is refused where it is
  if (const size_t nul = text.find('\0'); nul != std::string::npos)
    throw ConfigError(loc(doc.file_, line_col(text, nul)) + ": expected JSON text, got a NUL byte");
  Builder b(doc.root_);
  const bool ok = json::sax_parse(text, &b, json::input_format_t::json, /*strict=*/true);

  Tokenizer tok;
  tok.text = text;
  tok.positions = &doc.positions_;
  if (ok && b.fail == Fail::none) {
    tok.scan(static_cast<size_t>(-1));
    std::sort(doc.positions_.begin(), doc.positions_.end());
    return doc;
  }

  const std::string& f = doc.file_;
  switch (b.fail) {
    case Fail::syntax:
      if (b.err_id == 406) {  // number overflow: the number is event number `events`
        if (tok.scan(b.events))
          throw ConfigError(loc(f, line_col(text, tok.hit_offset)) + ": " +
                            (tok.hit_pointer.empty() ? "/" : tok.hit_pointer) +
                            ": expected a finite number, got " + shorten(b.err_token));
      }
      {
        const SyntaxError e = describe_syntax_error(text, b.err_byte, b.err_token, b.err_what);
        throw ConfigError(loc(f, line_col(text, e.offset)) + ": " + e.message);
      }
    case Fail::depth:
      tok.positions = nullptr;
      tok.scan(b.events);
      throw ConfigError(loc(f, line_col(text, tok.hit_offset)) + ": expected at most " +
                        std::to_string(kMaxDepth) +
                        " nested arrays/objects, got deeper nesting");
    case Fail::duplicate: {
      tok.scan(b.events);
      std::string first;
      auto it = std::find_if(doc.positions_.begin(), doc.positions_.end(),
                             [&](const auto& e) { return e.first == tok.hit_pointer; });
      if (it != doc.positions_.end())
        first = " (first at line " + std::to_string(it->second.first) + ", column " +
                std::to_string(it->second.second) + ")";
      throw ConfigError(loc(f, line_col(text, tok.hit_offset)) + ": " + tok.hit_pointer +
                        ": expected each key once per object, got duplicate key " +
                        json_quote(b.dup_key) + first);
    }
    case Fail::non_finite:
      tok.scan(b.events);
      throw ConfigError(loc(f, line_col(text, tok.hit_offset)) + ": " +
                        (tok.hit_pointer.empty() ? "/" : tok.hit_pointer) +
                        ": expected a finite number, got a non-finite one");
    case Fail::none:
      break;
  }
  throw ConfigError(f + ": invalid JSON");
}

JsonDoc JsonDoc::load(const std::filesystem::path& path) {
  check_input_file(path, max_input_bytes());
  return parse(read_file(path), path.string());
}

std::string JsonDoc::where(const json::json_pointer& ptr) const {
  const std::string asked = ptr.empty() ? "/" : ptr.to_string();
  json::json_pointer p = ptr;
  while (true) {
    const std::string key = p.to_string();
    auto it = std::lower_bound(positions_.begin(), positions_.end(), key,
                               [](const auto& e, const std::string& k) { return e.first < k; });
    if (it != positions_.end() && it->first == key)
      return file_ + ":" + std::to_string(it->second.first) + ":" +
             std::to_string(it->second.second) + ": " + asked;
    if (p.empty()) break;
    p = p.parent_pointer();
  }
  return file_ + ":1:1: " + asked;
}

}  // namespace talus::io
