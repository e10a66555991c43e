#pragma once

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "core/synth/annotators.h"
#include "core/synth/person.h"
#include "core/types/point_cloud.h"
#include "io/readers/recording.h"

namespace tessera {

// The files of a `tessera synth` output folder beside the recordings (schemas/synth_output.md).
// Each writer throws InputError naming the file when it cannot write it (disk full, no folder).

// persons.json: the population with body, appearance, true attributes and ambiguous cases.
void WritePersonsJson(const std::filesystem::path& path,
                      const std::vector<synth::PersonSpec>& persons);

// votes.csv: header `annotator,person,attribute,value`, one line per simulated vote.
void WriteVotesCsv(const std::filesystem::path& path,
                   const std::vector<synth::SimulatedVote>& votes);

// The label the simulated annotators give: the majority of their yes/no votes. A tie or fewer than
// two yes/no votes is settled as an adjudicator would, by looking: the truth. person -> attribute
// -> 0/1.
using PersonLabels = std::map<std::string, std::map<std::string, int>>;
PersonLabels MajorityLabels(const std::vector<synth::PersonSpec>& persons,
                            const std::vector<synth::SimulatedVote>& votes);

// A person's line of groundtruth.txt when the labels come from a project (age unknown: 0;
// glasses and hat, which Tessera does not label by default, 0).
struct SrlGroundtruthRow {
  int number = 0;  // person_XXX
  int age = 0;
  std::map<std::string, int> labels;  // attribute -> 0/1; absent attributes are written as 0
};

// The SRL Human Attribute layout (../shared/realdata/README.md): kinect2/clouds/person_XXX/
// person_XXX_S_F_cloud.pcd and _pose.txt, groundtruth.txt with the 12 columns of the real file.
// Persons are numbered by their position in the population (person_001, ...), as SRL numbers them.
class SrlLayoutWriter {
 public:
  explicit SrlLayoutWriter(std::filesystem::path root);

  // `crop` in the crop frame (docs/design.md, Person crop). frame: 1-based within the sequence.
  void AddCrop(int person_number, int sequence, int frame, const PointCloud& crop,
               const CropPose& pose) const;
  // groundtruth.txt from `labels` (the annotators' majority), groundtruth_true.txt from the truth.
  void WriteGroundtruth(const std::vector<synth::PersonSpec>& persons,
                        const PersonLabels& labels) const;
  void WriteGroundtruth(const std::vector<SrlGroundtruthRow>& rows) const;

 private:
  std::filesystem::path root_;
};

}  // namespace tessera
