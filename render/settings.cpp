#include "render/settings.h"

#include <algorithm>
#include <cmath>
#include <set>

#include "io/data_dir.h"
#include "io/errors.h"
#include "render/render.h"
#include "render/mesh.h"
#include "render/scene.h"


namespace talus::render {
namespace {

struct Ctx {
  const std::string& file;
  [[noreturn]] void fail(const std::string& ptr, const std::string& expected, const nlohmann::json& got) const {
    throw ConfigError(file + ": /render" + ptr + ": expected " + expected + ", got " + got.dump());
  }
  void keys(const nlohmann::json& j, const std::string& ptr, std::initializer_list<const char*> allowed) const {
    for (const auto& item : j.items()) {
      const std::string k = item.key();  // (clang 14 cannot capture a structured binding)
      if (std::none_of(allowed.begin(), allowed.end(), [&](const char* a) { return k == a; })) {
        std::string list;
        for (const char* a : allowed) list += std::string(list.empty() ? "" : ", ") + a;
        throw ConfigError(file + ": /render" + ptr + "/" + k + ": unknown key (expected one of " + list + ")");
      }
    }
  }
  int integer(const nlohmann::json& j, const std::string& ptr, int lo, int hi) const {
    if (!j.is_number_integer() || j.get<long long>() < lo || j.get<long long>() > hi)
      fail(ptr, "an integer in " + std::to_string(lo) + ".." + std::to_string(hi), j);
    return j.get<int>();
  }
  bool boolean(const nlohmann::json& j, const std::string& ptr) const {
    if (!j.is_boolean()) fail(ptr, "true or false", j);
    return j.get<bool>();
  }
  std::string camera(const nlohmann::json& j, const std::string& ptr) const {
    if (!j.is_string() || std::find(kCameraNames.begin(), kCameraNames.end(), j.get<std::string>()) == kCameraNames.end())
      fail(ptr, "one of \"sagittal\", \"frontal\", \"transverse\", \"oblique\"", j);
    return j.get<std::string>();
  }
};

}  // namespace

std::filesystem::path default_placement() { return io::data_dir() / "assets/meshes/placement.json"; }

RenderSettings parse_settings(const nlohmann::json& j, const std::string& file) {
  RenderSettings s;
  if (j.is_null()) return s;
  const Ctx c{file};
  if (!j.is_object()) c.fail("", "an object", j);
  c.keys(j, "", {"width", "height", "msaa", "cameras", "snapshot_times_s", "strip", "overlay", "trail", "placement", "video"});
  if (j.contains("width")) s.width = c.integer(j["width"], "/width", 16, 8192);
  if (j.contains("height")) s.height = c.integer(j["height"], "/height", 16, 8192);
  if (j.contains("msaa")) {
    s.msaa = c.integer(j["msaa"], "/msaa", 1, 16);
    if (s.msaa != 1 && s.msaa != 2 && s.msaa != 4 && s.msaa != 8) c.fail("/msaa", "1, 2, 4 or 8", j["msaa"]);
  }
  if (j.contains("cameras")) {
    const auto& a = j["cameras"];
    if (!a.is_array() || a.empty()) c.fail("/cameras", "a non-empty array of camera names", a);
    s.cameras.clear();
    std::set<std::string> seen;
    for (size_t i = 0; i < a.size(); ++i) {
      s.cameras.push_back(c.camera(a[i], "/cameras/" + std::to_string(i)));
      if (!seen.insert(s.cameras.back()).second) c.fail("/cameras/" + std::to_string(i), "a camera not listed before", a[i]);
    }
  }
  if (j.contains("snapshot_times_s")) {
    const auto& a = j["snapshot_times_s"];
    if (!a.is_array()) c.fail("/snapshot_times_s", "an array of times in s", a);
    s.snapshot_times_s.clear();
    for (size_t i = 0; i < a.size(); ++i) {
      if (!a[i].is_number() || !std::isfinite(a[i].get<double>()) || a[i].get<double>() < 0)
        c.fail("/snapshot_times_s/" + std::to_string(i), "a time >= 0 s", a[i]);
      s.snapshot_times_s.push_back(a[i].get<double>());
    }
  }
  if (j.contains("strip")) s.strip = c.boolean(j["strip"], "/strip");
  if (j.contains("overlay")) s.overlay = c.boolean(j["overlay"], "/overlay");
  if (j.contains("trail")) s.trail = c.boolean(j["trail"], "/trail");
  if (j.contains("placement")) {
    if (!j["placement"].is_string() || j["placement"].get<std::string>().empty()) c.fail("/placement", "a path to a placement.json", j["placement"]);
    s.placement = j["placement"].get<std::string>();
    if (s.placement.is_relative()) s.placement = io::data_dir() / s.placement;
  }
  if (j.contains("video")) {
    const auto& v = j["video"];
    if (v.is_boolean()) {
      s.video.enabled = v.get<bool>();
    } else if (v.is_object()) {
      c.keys(v, "/video", {"enabled", "format", "fps", "slowdown", "width", "height", "camera"});
      if (v.contains("enabled")) s.video.enabled = c.boolean(v["enabled"], "/video/enabled");
      if (v.contains("format")) {
        if (!v["format"].is_string() || (v["format"] != "webm" && v["format"] != "mp4")) c.fail("/video/format", "\"webm\" or \"mp4\"", v["format"]);
        s.video.format = v["format"].get<std::string>();
      }
      if (v.contains("fps")) s.video.fps = c.integer(v["fps"], "/video/fps", 1, 240);
      if (v.contains("slowdown")) {
        const auto& x = v["slowdown"];
        if (!x.is_number() || !(x.get<double>() >= 1) || !(x.get<double>() <= 100)) c.fail("/video/slowdown", "a number in 1..100", x);
        s.video.slowdown = x.get<double>();
      }
      if (v.contains("width")) s.video.width = c.integer(v["width"], "/video/width", 16, 8192);
      if (v.contains("height")) s.video.height = c.integer(v["height"], "/video/height", 16, 8192);
      if (s.video.width % 2) c.fail("/video/width", "an even number", v["width"]);
      if (s.video.height % 2) c.fail("/video/height", "an even number", v["height"]);
      if (v.contains("camera")) s.video.camera = c.camera(v["camera"], "/video/camera");
    } else {
      c.fail("/video", "an object or false", v);
    }
  }
  return s;
}

void validate_settings(const nlohmann::json& settings, const std::string& file) { parse_settings(settings, file); }

void check_meshes(const nlohmann::json& settings, const std::string& file) {
  const RenderSettings s = parse_settings(settings, file);
  const Placement p = load_placement(s.placement.empty() ? default_placement() : s.placement);
  for (const auto& m : p.meshes) load_mesh(m.file);  // MeshError / MissingInputError naming the file
}

}  // namespace talus::render
