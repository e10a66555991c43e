#pragma once

#include <cstdint>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

// Checked reading of the JSON documents core parses from text (model files): every failure is a
// std::invalid_argument naming the JSON path ("svm.alpha[3]: not a finite number"), which the io
// layer turns into the one line naming the file (docs/design.md, Errors).
namespace tessera::json_checks {

using Json = nlohmann::ordered_json;

[[noreturn]] void Fail(const std::string& path, const std::string& what);
std::string Item(const std::string& array, size_t i);
std::string Path(const std::string& parent, const char* field);

// Parses `text`; "not JSON: ..." without nlohmann's exception prefix.
Json Parse(std::string_view text);

// Every listed field must be there and nothing else may be (a misspelt optional field would
// otherwise be ignored without a word).
const Json& Object(const Json& v, const std::string& path,
                   std::initializer_list<const char*> fields);

double Number(const Json& object, const std::string& parent, const char* field);
int64_t Integer(const Json& object, const std::string& parent, const char* field, int64_t lo,
                int64_t hi);
// An index into an array of `count` items.
int Index(const Json& v, const std::string& path, size_t count, const char* items);
bool Bool(const Json& v, const std::string& path);
std::string String(const Json& object, const std::string& parent, const char* field);

// Checked before anything else, so that another kind of JSON file, or a newer file of this
// kind, is reported as such and not by its first unexpected field. `what` names the document.
void CheckFormatAndVersion(const Json& root, const char* what, const char* format,
                           const char* version_field, int version);

}  // namespace tessera::json_checks
