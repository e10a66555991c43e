#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "core/types/ground_truth.h"

// Typed access to the members of a JSON object whose errors name the file (or file:line) and the
// member, e.g. "recording.json: 'persons[2].code' must be a non-empty string".
namespace tessera::readers {

// Parses `text`; InputError at `where` ("file" or "file:line") when it is not valid JSON.
nlohmann::json ParseJson(const std::string& text, const std::string& where);

class JsonFields {
 public:
  // `object` must outlive this; `path` is the member path of `object` ("" at the top).
  JsonFields(const nlohmann::json& object, std::string where, std::string path);

  bool Has(const char* key) const;
  std::string Path(const std::string& key) const;
  [[noreturn]] void Fail(const std::string& key, const std::string& what) const;

  double Number(const char* key) const;
  std::optional<double> OptionalNumber(const char* key) const;
  long Integer(const char* key) const;
  std::string String(const char* key) const;  // non-empty
  std::optional<std::string> OptionalString(const char* key) const;
  std::optional<bool> OptionalBool(const char* key) const;
  std::optional<Eigen::Vector3d> OptionalVector3(const char* key) const;
  std::optional<Eigen::Vector2d> OptionalVector2(const char* key) const;
  std::optional<PixelBox> OptionalBox(const char* key) const;
  // An array member (empty when absent); each element's fields are `Element(key, i)`.
  const nlohmann::json& OptionalArray(const char* key) const;
  JsonFields Element(const char* key, size_t i) const;
  JsonFields Object(const char* key) const;
  const nlohmann::json& object() const { return object_; }
  const std::string& where() const { return where_; }

 private:
  const nlohmann::json& Member(const char* key) const;

  const nlohmann::json& object_;
  std::string where_;
  std::string path_;
};

}  // namespace tessera::readers
