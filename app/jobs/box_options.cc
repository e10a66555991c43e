#include "app/jobs/box_options.h"

#include <cerrno>
#include <cstdlib>
#include <stdexcept>
#include <vector>

#include "core/util/error.h"

namespace tessera {
namespace {

// A number in metres, the whole text and nothing else.
bool ParseMetres(const std::string& text, double& value) {
  if (text.empty()) return false;
  char* end = nullptr;
  errno = 0;
  value = std::strtod(text.c_str(), &end);
  return errno == 0 && end == text.c_str() + text.size();
}

std::string Metres(double value) {
  std::string text = std::to_string(value);
  while (text.size() > 1 && text.back() == '0') text.pop_back();
  if (text.back() == '.') text.pop_back();
  return text;
}

}  // namespace

void AssignBox(const std::string& box, TessellationOptions& options) {
  std::vector<std::string> parts(1);
  for (const char c : box) {
    if (c == ',') {
      parts.emplace_back();
    } else {
      parts.back() += c;
    }
  }
  std::vector<double> sides(parts.size());
  bool numbers = parts.size() == 3;
  for (std::size_t i = 0; numbers && i < parts.size(); ++i)
    numbers = ParseMetres(parts[i], sides[i]);
  if (!numbers)
    throw InputError("--box", "'" + box + "' is not W,D,H in metres (e.g. 0.6,0.6,1.8)");
  try {
    CheckBox(sides[0], sides[1], sides[2]);
  } catch (const std::invalid_argument& e) {
    throw InputError("--box", e.what());
  }
  options.box_width = sides[0];
  options.box_depth = sides[1];
  options.box_height = sides[2];
}

void AssignTheta(const std::string& theta, TessellationOptions& options) {
  double value = 0.0;
  if (!ParseMetres(theta, value))
    throw InputError("--theta", "'" + theta + "' is not a length in metres (e.g. 0.1)");
  try {
    CheckTheta(value);
  } catch (const std::invalid_argument& e) {
    throw InputError("--theta", e.what());
  }
  options.theta = value;
}

void DescribeBoxOptions(TessellationOptions& box, JobOptions& out) {
  out.Add({"--box",
           OptionKind::kText,
           "parent volume W,D,H in metres",
           {},
           false,
           [&box] {
             return Metres(box.box_width) + "," + Metres(box.box_depth) + "," +
                    Metres(box.box_height);
           },
           [&box](const std::string& text) { AssignBox(text, box); }});
  out.Add({"--theta",
           OptionKind::kNumber,
           "protrusion tolerance in metres",
           {},
           false,
           [&box] { return Metres(box.theta); },
           [&box](const std::string& text) { AssignTheta(text, box); }});
}

}  // namespace tessera
