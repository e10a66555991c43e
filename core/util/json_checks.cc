#include "core/util/json_checks.h"

#include <cmath>
#include <stdexcept>

namespace tessera::json_checks {

void Fail(const std::string& path, const std::string& what) {
  throw std::invalid_argument(path + ": " + what);
}

std::string Item(const std::string& array, size_t i) {
  return array + "[" + std::to_string(i) + "]";
}

std::string Path(const std::string& parent, const char* field) {
  return parent.empty() ? field : parent + "." + field;
}

Json Parse(std::string_view text) {
  try {
    return Json::parse(text.begin(), text.end());
  } catch (const Json::exception& e) {  // parse_error, or out_of_range for 1e999
    // Drop nlohmann's "[json.exception.parse_error.101] " prefix; the rest says where.
    std::string what = e.what();
    const size_t bracket = what.find("] ");
    if (what.starts_with("[json.exception") && bracket != std::string::npos) {
      what.erase(0, bracket + 2);
    }
    throw std::invalid_argument("not JSON: " + what);
  }
}

const Json& Object(const Json& v, const std::string& path,
                   std::initializer_list<const char*> fields) {
  if (!v.is_object()) Fail(path, "expected an object");
  for (const char* field : fields) {
    if (!v.contains(field)) Fail(path, std::string("missing field ") + field);
  }
  for (const auto& [key, value] : v.items()) {
    bool known = false;
    for (const char* field : fields) known = known || key == field;
    if (!known) Fail(path, "unknown field " + key);
  }
  return v;
}

double Number(const Json& object, const std::string& parent, const char* field) {
  const Json& v = object.at(field);
  const std::string path = Path(parent, field);
  if (!v.is_number()) Fail(path, "expected a number");
  const double x = v.get<double>();
  if (!std::isfinite(x)) Fail(path, "not a finite number");
  return x;
}

int64_t Integer(const Json& object, const std::string& parent, const char* field, int64_t lo,
                int64_t hi) {
  const Json& v = object.at(field);
  const std::string path = Path(parent, field);
  if (!v.is_number_integer()) Fail(path, "expected an integer");
  if (v.is_number_unsigned() && v.get<uint64_t>() > static_cast<uint64_t>(hi)) {
    Fail(path, v.dump() + " is out of range " + std::to_string(lo) + ".." + std::to_string(hi));
  }
  const auto x = v.get<int64_t>();
  if (x < lo || x > hi) {
    Fail(path,
         std::to_string(x) + " is out of range " + std::to_string(lo) + ".." + std::to_string(hi));
  }
  return x;
}

int Index(const Json& v, const std::string& path, size_t count, const char* items) {
  if (!v.is_number_integer()) Fail(path, "expected an integer");
  const bool in_range = v.is_number_unsigned() ? v.get<uint64_t>() < count
                                               : v.get<int64_t>() >= 0 &&
                                                     v.get<int64_t>() < static_cast<int64_t>(count);
  if (!in_range) {
    Fail(path, v.dump() + " is out of range (" + std::to_string(count) + " " + items + ")");
  }
  return v.get<int>();
}

bool Bool(const Json& v, const std::string& path) {
  if (!v.is_boolean()) Fail(path, "expected true or false");
  return v.get<bool>();
}

std::string String(const Json& object, const std::string& parent, const char* field) {
  const Json& v = object.at(field);
  if (!v.is_string()) Fail(Path(parent, field), "expected a string");
  return v.get<std::string>();
}

void CheckFormatAndVersion(const Json& root, const char* what, const char* format,
                           const char* version_field, int version) {
  if (!root.is_object()) Fail(what, "expected a JSON object");
  if (!root.contains("format") || !root.at("format").is_string() ||
      root.at("format").get<std::string>() != format) {
    Fail("format", std::string("expected ") + format);
  }
  if (!root.contains(version_field)) Fail(what, std::string("missing field ") + version_field);
  const Json& v = root.at(version_field);
  if (!v.is_number_integer()) Fail(version_field, "expected an integer");
  if (v.dump() != std::to_string(version)) {
    throw std::invalid_argument(std::string(version_field) + " " + v.dump() +
                                " is not supported (this Tessera reads " +
                                std::to_string(version) + ")");
  }
}

}  // namespace tessera::json_checks
