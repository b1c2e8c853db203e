// Binary glTF reading (see glb.h).
#include "check/glb.h"

#include <cstdint>
#include <cstring>

#include "check/files.h"
#include "io/errors.h"

namespace talus::check {
using nlohmann::json;

namespace {
std::uint32_t u32(const std::string& s, size_t at) {
  std::uint32_t v = 0;
  for (int k = 3; k >= 0; --k) v = (v << 8) | static_cast<unsigned char>(s[at + static_cast<size_t>(k)]);
  return v;
}
void put32(std::string& s, std::uint32_t v) {
  for (int k = 0; k < 4; ++k) s += static_cast<char>((v >> (8 * k)) & 0xFF);
}
int components_of(const std::string& type) {
  if (type == "SCALAR") return 1;
  if (type == "VEC2") return 2;
  if (type == "VEC3") return 3;
  if (type == "VEC4") return 4;
  if (type == "MAT2") return 4;
  if (type == "MAT3") return 9;
  if (type == "MAT4") return 16;
  return 0;
}
int size_of(int component_type) {
  switch (component_type) {
    case 5120: case 5121: return 1;
    case 5122: case 5123: return 2;
    case 5125: case 5126: return 4;
    default: return 0;
  }
}
}  // namespace

Glb read_glb(const std::filesystem::path& path) {
  const std::string s = read_text(path);
  Glb g;
  g.file = path.string();
  auto bad = [&](const std::string& why) { throw ConfigError(g.file + ": not a readable binary glTF (" + why + ")"); };
  if (s.size() < 20 || u32(s, 0) != 0x46546C67u) bad("no glTF header");
  if (u32(s, 4) != 2) bad("version " + std::to_string(u32(s, 4)) + ", expected 2");
  if (u32(s, 8) != s.size()) bad("length " + std::to_string(u32(s, 8)) + " in the header, file has " + std::to_string(s.size()));
  size_t at = 12;
  bool have_json = false;
  while (at + 8 <= s.size()) {
    const std::uint32_t len = u32(s, at), type = u32(s, at + 4);
    if (at + 8 + len > s.size()) bad("chunk at byte " + std::to_string(at) + " runs past the end");
    const std::string data = s.substr(at + 8, len);
    if (type == 0x4E4F534Au) {
      try {
        g.doc = json::parse(data);
      } catch (const json::exception& e) {
        bad(std::string("JSON chunk: ") + e.what());
      }
      have_json = true;
    } else if (type == 0x004E4942u && g.bin.empty()) {
      g.bin = data;
    }
    at += 8 + len;
  }
  if (!have_json || !g.doc.is_object()) bad("no JSON chunk");
  return g;
}

std::string Glb::bytes(int accessor) const {
  auto bad = [&](const std::string& why) {
    throw ConfigError(file + ": /accessors/" + std::to_string(accessor) + ": " + why);
  };
  if (!doc.contains("accessors") || !doc["accessors"].is_array() || accessor < 0 ||
      static_cast<size_t>(accessor) >= doc["accessors"].size())
    bad("no such accessor");
  const json& a = doc["accessors"][static_cast<size_t>(accessor)];
  const int n = components_of(a.value("type", "")), size = size_of(a.value("componentType", 0));
  const long long count = a.value("count", 0LL);
  if (!n || !size || count < 0) bad("unknown type or componentType");
  if (a.contains("sparse")) bad("sparse accessors are not decoded");
  if (!a.contains("bufferView")) return std::string(static_cast<size_t>(count * n * size), '\0');  // all zeros
  const int v = a["bufferView"].get<int>();
  if (!doc.contains("bufferViews") || v < 0 || static_cast<size_t>(v) >= doc["bufferViews"].size()) bad("no such bufferView");
  const json& bv = doc["bufferViews"][static_cast<size_t>(v)];
  if (bv.value("buffer", 0) != 0) bad("only buffer 0 (the BIN chunk) is read");
  const size_t elem = static_cast<size_t>(n * size);
  const size_t stride = bv.value("byteStride", 0) ? static_cast<size_t>(bv["byteStride"].get<int>()) : elem;
  const size_t start = bv.value("byteOffset", size_t{0}) + a.value("byteOffset", size_t{0});
  const size_t end_view = bv.value("byteOffset", size_t{0}) + bv.value("byteLength", size_t{0});
  std::string out;
  for (long long i = 0; i < count; ++i) {
    const size_t p = start + static_cast<size_t>(i) * stride;
    if (p + elem > end_view || p + elem > bin.size()) bad("runs past its bufferView or the BIN chunk");
    out.append(bin, p, elem);
  }
  return out;
}

std::vector<double> Glb::floats(int accessor, int& components) const {
  const json& a = doc["accessors"].at(static_cast<size_t>(accessor));
  if (a.value("componentType", 0) != 5126)
    throw ConfigError(file + ": /accessors/" + std::to_string(accessor) + ": componentType " +
                      std::to_string(a.value("componentType", 0)) + " is not decoded (float 5126 only)");
  const std::string b = bytes(accessor);
  components = components_of(a.value("type", ""));
  std::vector<double> v(b.size() / 4);
  for (size_t i = 0; i < v.size(); ++i) {
    float f;
    std::memcpy(&f, b.data() + 4 * i, 4);
    v[i] = f;
  }
  return v;
}

std::string make_glb(const json& doc, const std::string& bin) {
  std::string j = doc.dump(), b = bin;
  while (j.size() % 4) j += ' ';
  while (b.size() % 4) b += '\0';
  std::string out;
  put32(out, 0x46546C67u);
  put32(out, 2);
  put32(out, static_cast<std::uint32_t>(12 + 8 + j.size() + (b.empty() ? 0 : 8 + b.size())));
  put32(out, static_cast<std::uint32_t>(j.size()));
  put32(out, 0x4E4F534Au);
  out += j;
  if (!b.empty()) {
    put32(out, static_cast<std::uint32_t>(b.size()));
    put32(out, 0x004E4942u);
    out += b;
  }
  return out;
}

}  // namespace talus::check
