// Validating reader over a JSON document: checks keys, types, ranges and finiteness, and
// collects every error (file:line:col: /json/path: expected X, got Y) so a file is reported in
// one pass. Used by the model and experiment loaders.
#pragma once
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <nlohmann/json.hpp>

#include "io/io.h"

namespace talus::runner {

using json = nlohmann::json;
using Pointer = nlohmann::json::json_pointer;

class Errors {
 public:
  void add(std::string msg) { list_.push_back(std::move(msg)); }
  bool empty() const { return list_.empty(); }
  size_t size() const { return list_.size(); }
  const std::vector<std::string>& messages() const { return list_; }
  // throws ConfigError with every message on its own line
  void throw_if_any() const;
 private:
  std::vector<std::string> list_;
};

// a JSON object being read: every key must be listed, unknown keys are errors naming the valid ones
class ObjectReader {
 public:
  ObjectReader(const io::JsonDoc& doc, const json& value, Pointer ptr, Errors& errors,
               std::vector<std::string> allowed);
  bool ok() const { return ok_; }
  bool has(const std::string& key) const;
  const json* get(const std::string& key) const;
  Pointer path(const std::string& key) const { return ptr_ / key; }
  std::string where(const std::string& key) const;
  void error(const std::string& key, const std::string& expected, const json* got) const;

  std::optional<std::string> string(const std::string& key, bool required = true);
  std::optional<double> number(const std::string& key, bool required, double min, double max, bool min_open = false);
  std::optional<long> integer(const std::string& key, bool required, long min, long max);
  std::optional<bool> boolean(const std::string& key, bool required = true);
  std::optional<Eigen::Vector3d> vec3(const std::string& key, bool required = true);
  std::optional<Eigen::Vector4d> vec4(const std::string& key, bool required = true);
  const json* array(const std::string& key, bool required = true);
  const json* object(const std::string& key, bool required = true);

  const io::JsonDoc& doc() const { return doc_; }
  Errors& errors() const { return errors_; }
  const Pointer& ptr() const { return ptr_; }

 private:
  const io::JsonDoc& doc_;
  const json& v_;
  Pointer ptr_;
  Errors& errors_;
  bool ok_ = true;
};

std::string describe(const json* v);  // "a string \"abc\"", "the number 3", "nothing", ...

}  // namespace talus::runner
