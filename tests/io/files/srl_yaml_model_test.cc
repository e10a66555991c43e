// The SRL authors' published models on the real test cloud (../shared/realdata/srl): the sums the
// documented reference semantics give (docs/srl_models.md), the converted model file giving the
// same, and the files that are not models refused with one line.
#include "io/files/srl_yaml_model.h"

#include <gtest/gtest.h>

#include "core/classifier/classifier.h"
#include "core/util/error.h"
#include "io/files/model_file.h"
#include "io/pcd/pcd_file.h"
#include "tests/support/test_support.h"

namespace tessera {
namespace {

using testing::ExpectErrorNamingFile;

struct Pinned {
  const char* file;
  const char* attribute;
  float sum;  // float32, as the reference returns it
  int label;
};

// The sums docs/srl_models.md's semantics give; an independent transcription of the same
// document in Python gave the same floats (4.89668512, -4.50763845, 15.5252094).
constexpr Pinned kPinned[] = {
    {"gender.yaml", "gender", 4.89668512f, 1},
    {"long-hair.yaml", "long_hair", -4.50763845f, 0},
    {"long-trousers.yaml", "long_trousers", 15.5252094f, 1},
};

TEST(SrlPublishedModels, GiveThePinnedSumsOnTheRealCloudAlsoConverted) {
  TESSERA_REQUIRE_REALDATA(models, "srl/models");
  TESSERA_REQUIRE_REALDATA(cloud_file, "srl/test_cloud.pcd");
  const PointCloud cloud = ReadPcd(cloud_file);
  const testing::TempDir dir;
  for (const Pinned& p : kPinned) {
    const AttributeModel model = ReadModelFile(models / p.file);
    ASSERT_TRUE(model.reference.has_value()) << p.file;
    EXPECT_EQ(model.attribute, p.attribute);
    EXPECT_EQ(static_cast<float>(SrlReferenceSum(*model.reference, cloud)), p.sum) << p.file;
    Classifier direct(model);
    const Classification c = direct.Classify(cloud);
    EXPECT_EQ(c.score, static_cast<double>(p.sum)) << p.file;
    EXPECT_EQ(c.label, p.label) << p.file;
    // The Tessera model file of it, read back and run by the core classifier.
    const auto json = dir / (std::string(p.attribute) + ".json");
    WriteModelFile(json, model);
    Classifier converted(ReadModelFile(json));
    EXPECT_EQ(converted.Classify(cloud).score, static_cast<double>(p.sum)) << p.file;
  }
}

TEST(SrlPublishedModels, TheModelSizesAreTheFiles) {
  TESSERA_REQUIRE_REALDATA(models, "srl/models");
  const AttributeModel gender = ReadSrlYamlModel(models / "gender.yaml");
  EXPECT_EQ(gender.reference->volumes.size(), 81u);
  EXPECT_EQ(gender.reference->trees.size(), 100u);
  EXPECT_EQ(gender.reference->scale_z_to, 1.8f);
  // Tree 0 of gender.yaml: variable 74, volume 66's standard deviation, le 0.15061044692993164,
  // the left leaf with more training samples (3168 against 2010).
  const SrlTree& t = gender.reference->trees[0];
  EXPECT_EQ(t.volume, 66u);
  EXPECT_EQ(t.feature, 4);
  EXPECT_EQ(t.threshold, 0.15061044692993164f);
  EXPECT_TRUE(t.missing_goes_left);
}

TEST(SrlPublishedModels, TheCsvThatIsNotAModelIsRefused) {
  TESSERA_REQUIRE_REALDATA(file, "srl/models/jacket-not-a-model.yaml");
  ExpectErrorNamingFile([&] { ReadModelFile(file); }, file, "it is a CSV table");
}

// Found by the model_file fuzz target: OpenCV 4.6's parser loops forever on this 48-byte file (a
// sequence at the top, a later item less indented); it is refused before OpenCV reads it.
TEST(SrlYamlModel, AFileThatDoesNotOpenWithAKeyIsRefusedBeforeOpenCv) {
  const std::filesystem::path file =
      testing::SourcePath("tests/fuzz/regressions/model_file/top_level_sequence_dedented.yaml");
  ExpectErrorNamingFile([&] { ReadModelFile(file); }, file,
                        "it is not a mapping of keys as OpenCV writes");
}

TEST(SrlPublishedModels, DamagedFilesAreRefusedNamingWhatIsWrong) {
  TESSERA_REQUIRE_REALDATA(gender, "srl/models/gender.yaml");
  const std::string text = testing::ReadFileBytes(gender);
  const testing::TempDir dir;
  auto expect = [&](const std::string& name, const std::string& bytes, const std::string& part) {
    const auto path = dir / name;
    testing::WriteFileBytes(path, bytes);
    ExpectErrorNamingFile([&] { ReadModelFile(path); }, path, part);
  };
  expect("truncated.yaml", text.substr(0, text.size() / 2), "not an SRL reference model");
  std::string names = text;
  names.replace(names.find("  - Sphericity"), 14, "  - Roundness");
  expect("names.yaml", names, "feature_names");
  std::string var = text;
  var.replace(var.find("var: 74"), 7, "var: 999");
  expect("var.yaml", var, "var 999 is beyond the variables");
  expect("empty.yaml", "", "does not begin with %YAML");
}

}  // namespace
}  // namespace tessera
