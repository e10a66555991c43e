#include "io/readers/tessera_ground_truth.h"

#include <algorithm>
#include <cstdio>
#include <set>
#include <string>

#include "core/util/error.h"
#include "io/readers/json_fields.h"
#include "io/readers/reader_util.h"

namespace tessera::tessera_format {
namespace fs = std::filesystem;
using readers::JsonFields;

namespace {

Hand HandOf(const JsonFields& fields) {
  Hand hand;
  hand.side = fields.OptionalString("side").value_or("");
  if (hand.side != "left" && hand.side != "right" && !hand.side.empty()) {
    fields.Fail("side", "must be \"left\", \"right\" or \"\"");
  }
  hand.world = fields.OptionalVector3("world");
  hand.pixel = fields.OptionalVector2("pixel");
  hand.visible = fields.OptionalBool("visible");
  return hand;
}

void CheckBox(const JsonFields& fields, const PixelBox& box, const Intrinsics& k) {
  if (box.x0 < 0 || box.y0 < 0 || box.x1 > k.width || box.y1 > k.height) {
    fields.Fail("box", "reaches outside the " + std::to_string(k.width) + "x" +
                           std::to_string(k.height) + " image");
  }
}

PersonObservation PersonOf(const JsonFields& fields, const RecordingIndex& index) {
  const long number = fields.Integer("person");
  if (number < 1 || number > static_cast<long>(index.persons.size())) {
    fields.Fail("person", "must be between 1 and " + std::to_string(index.persons.size()) +
                              " (the persons of recording.json)");
  }
  PersonObservation person;
  person.person_code = index.persons[static_cast<size_t>(number - 1)].code;
  if (const auto code = fields.OptionalString("code"); code && *code != person.person_code) {
    fields.Fail("code", "is '" + *code + "' but person " + std::to_string(number) +
                            " of recording.json is '" + person.person_code + "'");
  }
  person.track = fields.OptionalString("track").value_or("");
  person.box = fields.OptionalBox("box");
  if (person.box) CheckBox(fields, *person.box, *index.intrinsics);
  person.head_top_world = fields.OptionalVector3("head_top");
  person.centroid_world = fields.OptionalVector3("centroid");
  person.visible_fraction = fields.OptionalNumber("visible_fraction");
  if (person.visible_fraction &&
      (*person.visible_fraction < 0.0 || *person.visible_fraction > 1.0)) {
    fields.Fail("visible_fraction", "must be between 0 and 1");
  }
  person.head_visible_fraction = fields.OptionalNumber("head_visible_fraction");
  if (person.head_visible_fraction &&
      (*person.head_visible_fraction < 0.0 || *person.head_visible_fraction > 1.0)) {
    fields.Fail("head_visible_fraction", "must be between 0 and 1");
  }
  person.posture = fields.OptionalString("posture").value_or("");
  if (!person.posture.empty() &&
      std::find(std::begin(kPostures), std::end(kPostures), person.posture) == std::end(kPostures))
    fields.Fail("posture", "must be standing, walking, sitting or bending");
  person.distance = fields.OptionalNumber("distance");
  if (person.distance && *person.distance < 0.0) fields.Fail("distance", "must not be negative");
  person.orientation_deg = fields.OptionalNumber("orientation_deg");
  for (size_t i = 0; i < fields.OptionalArray("hands").size(); ++i) {
    person.hands.push_back(HandOf(fields.Element("hands", i)));
  }
  return person;
}

FrameEntry EntryOf(const JsonFields& fields, const RecordingIndex& index, FrameFiles files) {
  FrameEntry entry;
  entry.index = fields.Integer("frame");
  if (entry.index < 0) fields.Fail("frame", "must not be negative");
  entry.timestamp = fields.Number("timestamp");
  const std::string name = FrameFileName(entry.index);
  entry.depth = fs::path("depth") / name;
  if (files.rgb) entry.rgb = fs::path("rgb") / name;
  if (files.masks) entry.mask = fs::path("masks") / name;
  std::set<std::string> seen;
  for (size_t i = 0; i < fields.OptionalArray("persons").size(); ++i) {
    const JsonFields person = fields.Element("persons", i);
    entry.persons.push_back(PersonOf(person, index));
    if (!seen.insert(entry.persons.back().person_code).second) {
      person.Fail("person", "appears twice in the frame");
    }
  }
  return entry;
}

void CheckOrder(const FrameEntry& entry, const FrameEntry& previous, const std::string& where) {
  if (entry.index <= previous.index) {
    throw InputError(where, "frame " + std::to_string(entry.index) + " follows frame " +
                                std::to_string(previous.index) + " (frames must increase)");
  }
  if (entry.timestamp < previous.timestamp) {
    throw InputError(where, "timestamp goes back in time");
  }
}

}  // namespace

std::string FrameFileName(long frame) {
  char name[32];
  std::snprintf(name, sizeof name, "%06ld.png", frame);
  return name;
}

std::vector<FrameEntry> ReadGroundTruth(const fs::path& file, const RecordingIndex& index,
                                        FrameFiles files) {
  readers::LineReader reader(file);
  std::vector<FrameEntry> frames;
  std::string line;
  while (reader.Next(line)) {
    if (readers::Trim(line).empty()) continue;
    const std::string where = reader.where();
    const nlohmann::json object = readers::ParseJson(line, where);
    frames.push_back(EntryOf(JsonFields(object, where, ""), index, files));
    if (frames.size() > 1) CheckOrder(frames.back(), frames[frames.size() - 2], where);
  }
  if (frames.empty()) throw InputError(file, "lists no frames");
  return frames;
}

}  // namespace tessera::tessera_format
