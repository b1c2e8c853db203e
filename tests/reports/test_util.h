// Helpers of the report tests: a strict XML reader (expat) giving a flat element list, file and
// process helpers, and a PNG decoder (libpng).
#pragma once
#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace talus::reports::testing {

struct Element {
  std::string name;
  std::map<std::string, std::string> attrs;
  std::string text;  // all character data inside, descendants included
  int parent = -1;
  int depth = 0;
  bool has_class(const std::string& c) const;
  std::string attr(const std::string& k) const;
};

struct XmlDoc {
  std::vector<Element> elements;  // document order
  std::string error;              // empty if well-formed
  std::vector<const Element*> by_name(const std::string& name) const;
  std::vector<const Element*> by_class(const std::string& name, const std::string& cls) const;
  // descendants of elements[i] with this name
  std::vector<const Element*> within(const Element& e, const std::string& name) const;
};

// parses with expat; on a well-formedness error `error` names line and column
XmlDoc parse_xml(const std::string& text);

std::string slurp(const std::filesystem::path& p);

struct Proc {
  int rc = -1;
  std::string out, err;
};
// runs a shell command line, capturing stdout and stderr
Proc run(const std::string& cmd);

struct Image {
  int w = 0, h = 0;
  std::vector<unsigned char> rgba;
};
// decodes any PNG to 8-bit RGBA; throws std::runtime_error on failure
Image read_png(const std::filesystem::path& p);

// a fresh folder under the test's binary dir
std::filesystem::path scratch(const std::string& name);

}  // namespace talus::reports::testing
