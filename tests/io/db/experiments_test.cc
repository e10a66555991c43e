#include <gtest/gtest.h>

#include "core/util/error.h"
#include "io/db/project_database.h"
#include "tests/io/db/db_test_util.h"
#include "tests/support/test_support.h"

namespace tessera {
namespace {

using testing::TempDir;

class Experiments : public ::testing::Test {
 protected:
  void SetUp() override {
    ProjectDatabase::Create(path_);
    auto db = ProjectDatabase::Open(path_, ProjectDatabase::Access::kWrite);
    db.AddRecording(testing::MakeIndex(dir_ / "rec", "lab", 1, {"p1", "p2"}), {});
  }

  static PredictionRow Prediction(const std::string& cell, int run, int64_t sample,
                                  const std::string& attribute, const std::string& person) {
    PredictionRow p;
    p.cell = cell;
    p.run = run;
    p.sample = sample;
    p.attribute = attribute;
    p.person_code = person;
    p.label = 1;
    p.predicted = 0;
    p.score = -0.25;
    return p;
  }

  TempDir dir_;
  std::filesystem::path path_ = dir_ / "project.db";
};

TEST_F(Experiments, StoresAndReadsBackWithPredictions) {
  auto db = ProjectDatabase::Open(path_, ProjectDatabase::Access::kWrite);
  ExperimentRow e;
  e.name = "first";
  e.kind = "evaluate";
  e.options_json = R"({"rounds":2})";
  e.results_json = R"({"a":1})";
  e.dataset_file = "/data/demo.h5";
  const int64_t id = db.AddExperiment(e, {Prediction("ours/ycbcr/seq1", 0, 7, "gender", "p1"),
                                          Prediction("ours/ycbcr/seq1", 1, 7, "gender", "p1"),
                                          Prediction("hog/seq1", 0, 3, "long_hair", "p2"),
                                          Prediction("hog/seq1", 0, 4, "long_hair", "nobody")});
  const auto all = db.Experiments();
  ASSERT_EQ(all.size(), 1u);
  EXPECT_EQ(all[0].id, id);
  EXPECT_EQ(all[0].name, "first");
  EXPECT_EQ(all[0].options_json, e.options_json);
  EXPECT_EQ(all[0].results_json, e.results_json);
  EXPECT_FALSE(all[0].created_at.empty());
  EXPECT_EQ(db.FindExperiment("first").id, id);
  EXPECT_EQ(db.FindExperiment(std::to_string(id)).name, "first");

  const auto predictions = db.Predictions(id);
  ASSERT_EQ(predictions.size(), 4u);
  const auto hair = db.Predictions(id, "long_hair");
  ASSERT_EQ(hair.size(), 2u);
  EXPECT_EQ(hair[0].person_code, "p2");
  EXPECT_EQ(hair[1].person_code, "");  // unknown persons are kept without one
  EXPECT_DOUBLE_EQ(hair[0].score, -0.25);
  EXPECT_EQ(hair[0].label, 1);
  EXPECT_EQ(hair[0].predicted, 0);
}

TEST_F(Experiments, RefusesTakenNameAndUnknownAttributeChangingNothing) {
  auto db = ProjectDatabase::Open(path_, ProjectDatabase::Access::kWrite);
  ExperimentRow e;
  e.name = "x";
  db.AddExperiment(e, {});
  EXPECT_THROW(db.AddExperiment(e, {}), InputError);
  e.name = "y";
  EXPECT_THROW(db.AddExperiment(e, {Prediction("c", 0, 1, "no_such_attribute", "p1")}), InputError);
  EXPECT_EQ(db.Experiments().size(), 1u);
  EXPECT_THROW(db.FindExperiment("y"), InputError);
}

TEST_F(Experiments, RemoveDeletesPredictions) {
  auto db = ProjectDatabase::Open(path_, ProjectDatabase::Access::kWrite);
  ExperimentRow e;
  e.name = "gone";
  const int64_t id = db.AddExperiment(e, {Prediction("c", 0, 1, "gender", "p1")});
  EXPECT_TRUE(db.RemoveExperiment(id));
  EXPECT_FALSE(db.RemoveExperiment(id));
  EXPECT_TRUE(db.Predictions(id).empty());
}

}  // namespace
}  // namespace tessera
