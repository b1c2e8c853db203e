// Binary glTF 2.0 (.glb) reading for the checker: the JSON chunk, the BIN chunk, and float
// accessors decoded (Khronos glTF 2.0 specification, sections 4.4 "GLB File Format" and 3.6
// "Binary Data Storage"). Only what the comparison of node transforms and animations needs.
#pragma once
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace talus::check {

struct Glb {
  nlohmann::json doc;  // the JSON chunk
  std::string bin;     // the BIN chunk (buffer 0), may be empty
  std::string file;    // for messages
  // the values of a float accessor (componentType 5126, not sparse), `components` per element
  // (SCALAR 1, VEC3 3, VEC4 4, MAT4 16); ConfigError naming the file and accessor otherwise
  std::vector<double> floats(int accessor, int& components) const;
  // the raw bytes of an accessor's elements (any component type), for byte comparison
  std::string bytes(int accessor) const;
};
// ConfigError naming the file when it is not a well-formed GLB; MissingInputError when unreadable
Glb read_glb(const std::filesystem::path& path);
// a GLB in memory (tests write them): header, JSON chunk padded with spaces, BIN chunk padded with 0
std::string make_glb(const nlohmann::json& doc, const std::string& bin);

}  // namespace talus::check
