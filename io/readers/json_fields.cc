#include "io/readers/json_fields.h"

#include <cmath>
#include <utility>

#include "core/util/error.h"

namespace tessera::readers {
using json = nlohmann::json;

namespace {

const json& EmptyArray() {
  static const json empty = json::array();
  return empty;
}

template <int N>
Eigen::Matrix<double, N, 1> NumbersOf(const JsonFields& fields, const char* key,
                                      const json& value) {
  if (!value.is_array() || value.size() != N) {
    fields.Fail(key, "must be an array of " + std::to_string(N) + " numbers");
  }
  Eigen::Matrix<double, N, 1> numbers;
  for (int i = 0; i < N; ++i) {
    const json& element = value[static_cast<size_t>(i)];
    if (!element.is_number() || !std::isfinite(element.get<double>())) {
      fields.Fail(key, "must be an array of " + std::to_string(N) + " numbers");
    }
    numbers[i] = element.get<double>();
  }
  return numbers;
}

}  // namespace

json ParseJson(const std::string& text, const std::string& where) {
  try {
    return json::parse(text);
  } catch (const json::parse_error& error) {
    throw InputError(where, "not valid JSON (at byte " + std::to_string(error.byte) + ")");
  } catch (const json::exception&) {
    // A number beyond double's range is an out_of_range error, not a parse error (found by
    // fuzzing, docs/RELIABILITY.md, Fuzzing).
    throw InputError(where, "not valid JSON (a number out of range)");
  }
}

JsonFields::JsonFields(const json& object, std::string where, std::string path)
    : object_(object), where_(std::move(where)), path_(std::move(path)) {
  if (!object_.is_object()) {
    throw InputError(where_, (path_.empty() ? std::string("the content") : "'" + path_ + "'") +
                                 " must be a JSON object");
  }
}

bool JsonFields::Has(const char* key) const {
  const auto found = object_.find(key);
  return found != object_.end() && !found->is_null();
}

std::string JsonFields::Path(const std::string& key) const {
  return path_.empty() ? key : path_ + "." + key;
}

void JsonFields::Fail(const std::string& key, const std::string& what) const {
  throw InputError(where_, "'" + Path(key) + "' " + what);
}

const json& JsonFields::Member(const char* key) const {
  if (!Has(key)) Fail(key, "is missing");
  return object_.at(key);
}

double JsonFields::Number(const char* key) const {
  const json& value = Member(key);
  if (!value.is_number() || !std::isfinite(value.get<double>())) Fail(key, "must be a number");
  return value.get<double>();
}

std::optional<double> JsonFields::OptionalNumber(const char* key) const {
  if (!Has(key)) return std::nullopt;
  return Number(key);
}

long JsonFields::Integer(const char* key) const {
  const json& value = Member(key);
  if (!value.is_number_integer()) Fail(key, "must be an integer");
  return value.get<long>();
}

std::string JsonFields::String(const char* key) const {
  const json& value = Member(key);
  if (!value.is_string() || value.get<std::string>().empty()) {
    Fail(key, "must be a non-empty string");
  }
  return value.get<std::string>();
}

std::optional<std::string> JsonFields::OptionalString(const char* key) const {
  if (!Has(key)) return std::nullopt;
  const json& value = object_.at(key);
  if (!value.is_string()) Fail(key, "must be a string");
  return value.get<std::string>();
}

std::optional<bool> JsonFields::OptionalBool(const char* key) const {
  if (!Has(key)) return std::nullopt;
  const json& value = object_.at(key);
  if (!value.is_boolean()) Fail(key, "must be true or false");
  return value.get<bool>();
}

std::optional<Eigen::Vector3d> JsonFields::OptionalVector3(const char* key) const {
  if (!Has(key)) return std::nullopt;
  return NumbersOf<3>(*this, key, object_.at(key));
}

std::optional<Eigen::Vector2d> JsonFields::OptionalVector2(const char* key) const {
  if (!Has(key)) return std::nullopt;
  return NumbersOf<2>(*this, key, object_.at(key));
}

std::optional<PixelBox> JsonFields::OptionalBox(const char* key) const {
  if (!Has(key)) return std::nullopt;
  const json& value = object_.at(key);
  if (!value.is_array() || value.size() != 4) Fail(key, "must be [x0, y0, x1, y1]");
  for (const json& element : value) {
    if (!element.is_number_integer()) Fail(key, "must be [x0, y0, x1, y1] in whole pixels");
  }
  PixelBox box{value[0].get<int>(), value[1].get<int>(), value[2].get<int>(), value[3].get<int>()};
  if (box.IsEmpty()) Fail(key, "is empty (needs x0 < x1 and y0 < y1)");
  return box;
}

const json& JsonFields::OptionalArray(const char* key) const {
  if (!Has(key)) return EmptyArray();
  const json& value = object_.at(key);
  if (!value.is_array()) Fail(key, "must be an array");
  return value;
}

JsonFields JsonFields::Element(const char* key, size_t i) const {
  return JsonFields(OptionalArray(key).at(i), where_, Path(key) + "[" + std::to_string(i) + "]");
}

JsonFields JsonFields::Object(const char* key) const {
  return JsonFields(Member(key), where_, Path(key));
}

}  // namespace tessera::readers
