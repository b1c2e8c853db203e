#include "tests/reports/test_util.h"

#include <expat.h>
#include <png.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <sys/wait.h>

namespace fs = std::filesystem;

namespace talus::reports::testing {

bool Element::has_class(const std::string& c) const {
  auto it = attrs.find("class");
  if (it == attrs.end()) return false;
  std::istringstream in(it->second);
  std::string w;
  while (in >> w)
    if (w == c) return true;
  return false;
}

std::string Element::attr(const std::string& k) const {
  auto it = attrs.find(k);
  return it == attrs.end() ? std::string() : it->second;
}

std::vector<const Element*> XmlDoc::by_name(const std::string& name) const {
  std::vector<const Element*> out;
  for (const Element& e : elements)
    if (e.name == name) out.push_back(&e);
  return out;
}

std::vector<const Element*> XmlDoc::by_class(const std::string& name, const std::string& cls) const {
  std::vector<const Element*> out;
  for (const Element& e : elements)
    if ((name.empty() || e.name == name) && e.has_class(cls)) out.push_back(&e);
  return out;
}

std::vector<const Element*> XmlDoc::within(const Element& root, const std::string& name) const {
  std::vector<const Element*> out;
  int ri = static_cast<int>(&root - elements.data());
  for (std::size_t i = static_cast<std::size_t>(ri) + 1; i < elements.size(); ++i) {
    if (elements[i].depth <= root.depth) break;
    if (elements[i].name == name) out.push_back(&elements[i]);
  }
  return out;
}

namespace {
struct Ctx {
  XmlDoc* doc;
  std::vector<int> open;
};
void XMLCALL on_start(void* ud, const XML_Char* name, const XML_Char** atts) {
  auto* c = static_cast<Ctx*>(ud);
  Element e;
  e.name = name;
  for (int i = 0; atts[i]; i += 2) e.attrs[atts[i]] = atts[i + 1];
  e.parent = c->open.empty() ? -1 : c->open.back();
  e.depth = static_cast<int>(c->open.size());
  c->doc->elements.push_back(std::move(e));
  c->open.push_back(static_cast<int>(c->doc->elements.size()) - 1);
}
void XMLCALL on_end(void* ud, const XML_Char*) { static_cast<Ctx*>(ud)->open.pop_back(); }
void XMLCALL on_text(void* ud, const XML_Char* s, int len) {
  auto* c = static_cast<Ctx*>(ud);
  for (int i : c->open) c->doc->elements[static_cast<std::size_t>(i)].text.append(s, static_cast<std::size_t>(len));
}
}  // namespace

XmlDoc parse_xml(const std::string& text) {
  XmlDoc doc;
  Ctx ctx{&doc, {}};
  XML_Parser p = XML_ParserCreate("UTF-8");
  XML_SetUserData(p, &ctx);
  XML_SetElementHandler(p, on_start, on_end);
  XML_SetCharacterDataHandler(p, on_text);
  if (XML_Parse(p, text.data(), static_cast<int>(text.size()), 1) == XML_STATUS_ERROR) {
    doc.error = std::string(XML_ErrorString(XML_GetErrorCode(p))) + " at line " +
                std::to_string(XML_GetCurrentLineNumber(p)) + ", column " + std::to_string(XML_GetCurrentColumnNumber(p));
  }
  XML_ParserFree(p);
  return doc;
}

std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  if (!f) throw std::runtime_error("cannot read " + p.string());
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

Proc run(const std::string& cmd) {
  Proc r;
  fs::path err = fs::temp_directory_path() / ("talus-report-test-" + std::to_string(::getpid()) + ".err");
  std::string full = cmd + " 2>" + err.string();
  FILE* f = ::popen(full.c_str(), "r");
  if (!f) return r;
  char buf[4096];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) r.out.append(buf, n);
  int status = ::pclose(f);
  r.rc = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::error_code ec;
  if (fs::exists(err, ec)) {
    r.err = slurp(err);
    fs::remove(err, ec);
  }
  return r;
}

Image read_png(const fs::path& path) {
  FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) throw std::runtime_error("cannot open " + path.string());
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png_create_info_struct(png);
  Image img;
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, &info, nullptr);
    std::fclose(f);
    throw std::runtime_error("libpng cannot decode " + path.string());
  }
  png_init_io(png, f);
  png_read_info(png, info);
  png_set_expand(png);
  png_set_strip_16(png);
  png_set_gray_to_rgb(png);
  png_set_add_alpha(png, 0xff, PNG_FILLER_AFTER);
  png_read_update_info(png, info);
  img.w = static_cast<int>(png_get_image_width(png, info));
  img.h = static_cast<int>(png_get_image_height(png, info));
  img.rgba.resize(static_cast<std::size_t>(img.w) * static_cast<std::size_t>(img.h) * 4);
  std::vector<png_bytep> rows(static_cast<std::size_t>(img.h));
  for (int y = 0; y < img.h; ++y) rows[static_cast<std::size_t>(y)] = &img.rgba[static_cast<std::size_t>(y) * img.w * 4];
  png_read_image(png, rows.data());
  png_read_end(png, nullptr);
  png_destroy_read_struct(&png, &info, nullptr);
  std::fclose(f);
  return img;
}

fs::path scratch(const std::string& name) {
  fs::path p = fs::path(TALUS_REPORTS_TEST_OUT) / name;
  std::error_code ec;
  fs::remove_all(p, ec);
  fs::create_directories(p);
  return p;
}

}  // namespace talus::reports::testing
