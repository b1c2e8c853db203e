#include "runner/json_reader.h"

#include <cmath>

namespace talus::runner {

void Errors::throw_if_any() const {
  if (list_.empty()) return;
  std::string msg;
  for (size_t i = 0; i < list_.size(); ++i) {
    if (i) msg += "\n";
    msg += list_[i];
  }
  throw ConfigError(msg);
}

std::string describe(const json* v) {
  if (v == nullptr) return "nothing (the key is missing)";
  switch (v->type()) {
    case json::value_t::null: return "null";
    case json::value_t::boolean: return std::string("the boolean ") + (v->get<bool>() ? "true" : "false");
    case json::value_t::string: {
      std::string s = v->get<std::string>();
      if (s.size() > 40) s = s.substr(0, 40) + "...";
      return "the string \"" + s + "\"";
    }
    case json::value_t::number_integer:
    case json::value_t::number_unsigned:
    case json::value_t::number_float: return "the number " + v->dump();
    case json::value_t::array: return "an array of " + std::to_string(v->size());
    case json::value_t::object: return "an object";
    default: return "an unsupported value";
  }
}

ObjectReader::ObjectReader(const io::JsonDoc& doc, const json& value, Pointer ptr, Errors& errors,
                           std::vector<std::string> allowed)
    : doc_(doc), v_(value), ptr_(std::move(ptr)), errors_(errors) {
  if (!v_.is_object()) {
    errors_.add(doc_.where(ptr_) + ": expected an object, got " + describe(&v_));
    ok_ = false;
    return;
  }
  std::string valid;
  for (const auto& a : allowed) valid += (valid.empty() ? "" : ", ") + a;
  for (auto it = v_.begin(); it != v_.end(); ++it) {
    bool known = false;
    for (const auto& a : allowed) known = known || a == it.key();
    if (!known)
      errors_.add(doc_.where(ptr_ / it.key()) + ": unknown key \"" + it.key() + "\"; valid keys here: " + valid);
  }
}

bool ObjectReader::has(const std::string& key) const { return ok_ && v_.contains(key); }
const json* ObjectReader::get(const std::string& key) const {
  if (!ok_) return nullptr;
  auto it = v_.find(key);
  return it == v_.end() ? nullptr : &*it;
}
std::string ObjectReader::where(const std::string& key) const {
  if (get(key)) return doc_.where(ptr_ / key);
  // a missing key: the place of its object, the pointer of the key ("/model", never "//model")
  std::string w = doc_.where(ptr_);
  if (ptr_.empty() && !w.empty() && w.back() == '/') w.pop_back();
  return w + "/" + key;
}
void ObjectReader::error(const std::string& key, const std::string& expected, const json* got) const {
  errors_.add(where(key) + ": expected " + expected + ", got " + describe(got));
}

std::optional<std::string> ObjectReader::string(const std::string& key, bool required) {
  const json* v = get(key);
  if (!v) { if (required && ok_) error(key, "a string", v); return std::nullopt; }
  if (!v->is_string()) { error(key, "a string", v); return std::nullopt; }
  return v->get<std::string>();
}

std::optional<double> ObjectReader::number(const std::string& key, bool required, double min, double max, bool min_open) {
  const json* v = get(key);
  auto range = [&] {
    return "a number " + std::string(min_open ? "> " : ">= ") + json(min).dump() + " and <= " + json(max).dump();
  };
  if (!v) { if (required && ok_) error(key, range(), v); return std::nullopt; }
  if (!v->is_number()) { error(key, range(), v); return std::nullopt; }
  const double x = v->get<double>();
  if (!std::isfinite(x) || x < min || x > max || (min_open && x == min)) { error(key, range(), v); return std::nullopt; }
  return x;
}

std::optional<long> ObjectReader::integer(const std::string& key, bool required, long min, long max) {
  const json* v = get(key);
  const std::string what = "an integer from " + std::to_string(min) + " to " + std::to_string(max);
  if (!v) { if (required && ok_) error(key, what, v); return std::nullopt; }
  if (!v->is_number_integer() && !v->is_number_unsigned()) { error(key, what, v); return std::nullopt; }
  const long x = v->get<long>();
  if (x < min || x > max) { error(key, what, v); return std::nullopt; }
  return x;
}

std::optional<bool> ObjectReader::boolean(const std::string& key, bool required) {
  const json* v = get(key);
  if (!v) { if (required && ok_) error(key, "true or false", v); return std::nullopt; }
  if (!v->is_boolean()) { error(key, "true or false", v); return std::nullopt; }
  return v->get<bool>();
}

namespace {
template <int N>
std::optional<Eigen::Matrix<double, N, 1>> read_vec(ObjectReader& r, const std::string& key, bool required) {
  const json* v = r.get(key);
  const std::string what = "an array of " + std::to_string(N) + " finite numbers";
  if (!v) { if (required && r.ok()) r.error(key, what, v); return std::nullopt; }
  if (!v->is_array() || v->size() != N) { r.error(key, what, v); return std::nullopt; }
  Eigen::Matrix<double, N, 1> out;
  for (int i = 0; i < N; ++i) {
    const json& e = (*v)[static_cast<size_t>(i)];
    if (!e.is_number() || !std::isfinite(e.get<double>())) {
      r.errors().add(r.doc().where(r.path(key) / std::to_string(i)) + ": expected a finite number, got " + describe(&e));
      return std::nullopt;
    }
    out(i) = e.get<double>();
  }
  return out;
}
}  // namespace

std::optional<Eigen::Vector3d> ObjectReader::vec3(const std::string& key, bool required) { return read_vec<3>(*this, key, required); }
std::optional<Eigen::Vector4d> ObjectReader::vec4(const std::string& key, bool required) { return read_vec<4>(*this, key, required); }

const json* ObjectReader::array(const std::string& key, bool required) {
  const json* v = get(key);
  if (!v) { if (required && ok_) error(key, "an array", v); return nullptr; }
  if (!v->is_array()) { error(key, "an array", v); return nullptr; }
  return v;
}

const json* ObjectReader::object(const std::string& key, bool required) {
  const json* v = get(key);
  if (!v) { if (required && ok_) error(key, "an object", v); return nullptr; }
  if (!v->is_object()) { error(key, "an object", v); return nullptr; }
  return v;
}

}  // namespace talus::runner
