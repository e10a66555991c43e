// `tessera train`, `classify` and `evaluate` as a user runs them on the tiny fixture's dataset
// file, and their answers to bad input (one line, status 2, nothing written).
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <nlohmann/json.hpp>

#include "tests/app/cli_runner.h"
#include "tests/support/test_support.h"

namespace tessera::testing {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const fs::path kTiny = TESSERA_TINY_PROJECT_DIR;

class CliTrain : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!fs::exists(kTiny / "complete")) GTEST_FAIL() << "the tiny_project fixture did not run";
    dataset_ = kTiny / "tiny.h5";
    fs::copy_file(kTiny / "project.db", project_);
  }
  std::string Common() const {
    return "--dataset '" + dataset_.string() + "' --cache '" + (dir_ / "cache").string() + "'";
  }
  CliRun Train(const std::string& args) { return RunTessera("train " + Common() + " " + args); }
  static json WithoutDate(json model) {
    model["provenance"].erase("created_at");
    return model;
  }
  static json ReadJson(const fs::path& path) {
    std::ifstream in(path);
    return json::parse(in);
  }

  TempDir dir_;
  fs::path dataset_;
  fs::path project_ = dir_ / "project.db";
};

TEST_F(CliTrain, TrainsAModelThatClassifiesItsOwnDataset) {
  const fs::path model = dir_ / "sleeves.json";
  const CliRun run =
      Train("--attribute long_sleeves --weak 20 --json --out '" + model.string() + "'");
  ASSERT_EQ(run.status, 0) << run.err;
  const json result = json::parse(run.out);
  EXPECT_GT(result["samples"].get<int>(), 20);
  EXPECT_EQ(result["positives"], result["negatives"]);  // balanced by undersampling
  EXPECT_EQ(result["stumps"], 20);
  EXPECT_TRUE(result["cache_built"].get<bool>());
  EXPECT_LT(result["voxels_kept"].get<int>(), result["voxels"].get<int>());
  const json file = ReadJson(model);
  EXPECT_EQ(file["attribute"], "long_sleeves");
  EXPECT_EQ(file["feature_set"], "ycbcr");
  EXPECT_EQ(file["stumps"].size(), 20u);
  EXPECT_FALSE(file["provenance"]["dataset_hash"].get<std::string>().empty());

  // The classifier on the raw clouds gives the scores training saw in the feature matrix: on
  // the training side the model is right on most samples.
  const CliRun classify =
      RunTessera("classify --json --model '" + model.string() + "' '" + dataset_.string() + "'");
  ASSERT_EQ(classify.status, 0) << classify.err;
  const json classified = json::parse(classify.out);
  int right = 0, labelled = 0;
  for (const json& cloud : classified["clouds"]) {
    const json& r = cloud["results"][0];
    if (!r.contains("dataset_label") || r["dataset_label"].get<int>() < 0) continue;
    ++labelled;
    right += r["label"] == r["dataset_label"];
  }
  EXPECT_GT(labelled, 50);
  EXPECT_GT(right, labelled * 8 / 10);
  EXPECT_GT(classified["clouds_per_second"].get<double>(), 0.0);
}

TEST_F(CliTrain, SameSeedGivesTheSameModelWithOneOrTwoThreads) {
  const fs::path one = dir_ / "one.json", two = dir_ / "two.json";
  ASSERT_EQ(Train("-q --attribute random_label --weak 15 --threads 1 --out '" + one.string() + "'")
                .status,
            0);
  ASSERT_EQ(Train("-q --attribute random_label --weak 15 --threads 2 --out '" + two.string() + "'")
                .status,
            0);
  EXPECT_EQ(WithoutDate(ReadJson(one)), WithoutDate(ReadJson(two)));
}

TEST_F(CliTrain, OpenCvBackendWritesTheSameKindOfModel) {
  const fs::path model = dir_ / "opencv.json";
  const CliRun run = Train(
      "-q --backend opencv --features baseline --attribute long_sleeves --weak 10 "
      "--out '" +
      model.string() + "'");
  ASSERT_EQ(run.status, 0) << run.err;
  const json file = ReadJson(model);
  EXPECT_EQ(file["feature_set"], "baseline");
  EXPECT_FALSE(file["preprocessing"]["scale"].get<bool>());
  EXPECT_EQ(file["provenance"]["backend"], "opencv");
  for (const json& stump : file["stumps"]) EXPECT_LT(stump["feature"].get<int>(), 9);
}

TEST_F(CliTrain, BadInputIsOneLineAndWritesNothing) {
  const fs::path out = dir_ / "m.json";
  const std::string to = " --out '" + out.string() + "'";
  ExpectInputError(Train("--attribute no_such" + to), "no_such");
  ExpectInputError(Train("--attribute long_sleeves --features purple" + to), "purple");
  ExpectInputError(RunTessera("train --dataset '" + (dir_ / "missing.h5").string() +
                              "' --attribute long_sleeves" + to),
                   "missing.h5");
  ExpectInputError(Train("--attribute long_sleeves --weak 0" + to), "weak");
  EXPECT_FALSE(fs::exists(out));
  WriteFileBytes(out, "keep");
  ExpectInputError(Train("--attribute long_sleeves" + to), "exists");
  EXPECT_EQ(ReadFileBytes(out), "keep");
}

TEST_F(CliTrain, ClassifyRefusesDamagedModelsAndMissingInputs) {
  const fs::path model = dir_ / "bad.json";
  WriteFileBytes(model, R"({"format": "tessera-attribute-model", "schema_version": 1)");
  ExpectInputError(
      RunTessera("classify --model '" + model.string() + "' '" + dataset_.string() + "'"),
      "bad.json");
  const fs::path good = dir_ / "good.json";
  ASSERT_EQ(Train("-q --attribute long_sleeves --weak 5 --out '" + good.string() + "'").status, 0);
  ExpectInputError(
      RunTessera("classify --model '" + good.string() + "' '" + (dir_ / "none.pcd").string() + "'"),
      "none.pcd");
  // An unreadable cloud behind a path of 16 characters or more once aborted with a double free
  // (docs/RELIABILITY.md, Aggregates and exceptions); as a file and inside a folder.
  const fs::path folder = dir_ / "clouds_with_a_long_name";
  fs::create_directories(folder);
  const fs::path truncated = folder / "abcdefghijkl.pcd";
  WriteFileBytes(truncated,
                 "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 10\n"
                 "HEIGHT 1\nPOINTS 10\nDATA binary\n");
  for (const fs::path& input : {truncated, folder}) {
    ExpectInputError(
        RunTessera("classify --model '" + good.string() + "' '" + input.string() + "'"),
        "abcdefghijkl.pcd");
  }
  // A second model after one --model is an input, and is named as the model it is.
  ExpectInputError(RunTessera("classify --model '" + good.string() + "' '" + good.string() + "' '" +
                              truncated.string() + "'"),
                   "give each model its own --model");
}

TEST_F(CliTrain, EvaluateStoresAnExperimentWithPredictions) {
  const std::string before = ReadFileBytes(project_);
  const CliRun run =
      RunTessera("evaluate --json --project '" + project_.string() + "' " + Common() +
                 " --rounds 1 --weak 10 --attributes long_sleeves,random_label "
                 "--name smoke");
  ASSERT_EQ(run.status, 0) << run.err;
  const json result = json::parse(run.out);
  // Every cell of the grid is there with its one round, which either has a result or says why
  // not (on 3 subjects a split may well leave one class out of the training side); the stored
  // predictions are the test frames of the rounds with a result.
  const json& results = result["results"];
  EXPECT_TRUE(results["hog_available"].get<bool>());
  int64_t frames = 0;
  for (const char* attribute : {"long_sleeves", "random_label"}) {
    const json& cells = results["attributes"][attribute]["cells"];
    EXPECT_EQ(cells.size(), results["cells"].size());
    for (const json& c : results["cells"]) {
      const json& rounds = cells[c["key"].get<std::string>()]["rounds"];
      ASSERT_EQ(rounds.size(), 1u) << c["key"];
      if (rounds[0].contains("skipped")) {
        EXPECT_TRUE(rounds[0]["skipped"] == "one_class_in_training" ||
                    rounds[0]["skipped"] == "no_test_samples")
            << rounds[0];
        continue;
      }
      const json& f = rounds[0]["frames"];
      frames += f["tp"].get<int64_t>() + f["tn"].get<int64_t>() + f["fp"].get<int64_t>() +
                f["fn"].get<int64_t>();
    }
  }
  EXPECT_EQ(result["predictions"].get<int64_t>(), frames);
  // A second run of the same name is refused and leaves the project as it is.
  const std::string after = ReadFileBytes(project_);
  EXPECT_NE(after, before);
  ExpectInputError(RunTessera("evaluate --project '" + project_.string() + "' " + Common() +
                              " --rounds 1 --name smoke"),
                   "smoke");
  EXPECT_EQ(ReadFileBytes(project_), after);
}

// Same seed, same numbers, whatever the thread count (docs/design.md, Determinism): the results and
// every stored prediction of two runs with 1 and 2 threads are equal.
TEST_F(CliTrain, EvaluateGivesTheSameNumbersWithOneOrTwoThreads) {
  json results[2];
  for (int threads = 1; threads <= 2; ++threads) {
    const CliRun run =
        RunTessera("evaluate --json --project '" + project_.string() + "' " + Common() +
                   " --rounds 2 --weak 10 --attributes long_sleeves,random_label --threads " +
                   std::to_string(threads) + " --name threads" + std::to_string(threads));
    ASSERT_EQ(run.status, 0) << run.err;
    results[threads - 1] = json::parse(run.out)["results"];
  }
  EXPECT_EQ(results[0], results[1]);
  const CliRun failures = RunTessera("failures --json --project '" + project_.string() +
                                     "' threads1 --attribute long_sleeves");
  const CliRun failures2 = RunTessera("failures --json --project '" + project_.string() +
                                      "' threads2 --attribute long_sleeves");
  ASSERT_EQ(failures.status, 0) << failures.err;
  EXPECT_EQ(failures.out, failures2.out);
}

// The SRL authors' published model, as a user converts it and classifies with both files.
TEST(CliConvertModel, ThePublishedModelClassifiesAlikeConvertedAndBadFilesChangeNothing) {
  TESSERA_REQUIRE_REALDATA(models, "srl/models");
  TESSERA_REQUIRE_REALDATA(cloud, "srl/test_cloud.pcd");
  const TempDir dir;
  const fs::path out = dir / "gender.json";
  const CliRun convert = RunTessera("convert-model '" + (models / "gender.yaml").string() + "' '" +
                                    out.string() + "'");
  ASSERT_EQ(convert.status, 0) << convert.err;
  EXPECT_NE(convert.out.find("81 volumes, 100 trees"), std::string::npos) << convert.out;
  auto first_line = [&](const fs::path& model) {
    const CliRun run =
        RunTessera("classify --model '" + model.string() + "' '" + cloud.string() + "'");
    EXPECT_EQ(run.status, 0) << run.err;
    return run.out.substr(0, run.out.find('\n'));
  };
  const std::string yaml = first_line(models / "gender.yaml");
  EXPECT_NE(yaml.find("gender +4.8967 yes"), std::string::npos) << yaml;
  EXPECT_EQ(first_line(out), yaml);

  // --trees: each tree's feature value, where the real training set was split (docs/accuracy.md).
  const CliRun trees =
      RunTessera("classify --json --trees --model '" + out.string() + "' '" + cloud.string() + "'");
  ASSERT_EQ(trees.status, 0) << trees.err;
  const json values = json::parse(trees.out)["clouds"][0]["results"][0]["trees"];
  ASSERT_EQ(values.size(), 100u);
  EXPECT_NEAR(values[1].get<double>(), -202.29955, 1e-4);  // tree 1: a Cr sum
  const CliRun tessera_model =
      RunTessera("classify --json --trees --model '" +
                 SourcePath("examples/classify_pcd/example_model.json").string() + "' '" +
                 cloud.string() + "'");
  EXPECT_EQ(tessera_model.status, 2);
  EXPECT_NE(tessera_model.err.find("--trees needs a model with the SRL reference"),
            std::string::npos)
      << tessera_model.err;

  const fs::path refused = dir / "jacket.json";
  const CliRun jacket =
      RunTessera("convert-model '" + (models / "jacket-not-a-model.yaml").string() + "' '" +
                 refused.string() + "'");
  EXPECT_EQ(jacket.status, 2);
  EXPECT_NE(jacket.err.find("it is a CSV table"), std::string::npos) << jacket.err;
  EXPECT_EQ(std::count(jacket.err.begin(), jacket.err.end(), '\n'), 1) << jacket.err;
  EXPECT_FALSE(fs::exists(refused));
  const std::string before = ReadFileBytes(out);
  const CliRun missing =
      RunTessera("convert-model '" + (dir / "none.yaml").string() + "' '" + out.string() + "'");
  EXPECT_EQ(missing.status, 2);
  EXPECT_EQ(ReadFileBytes(out), before);  // the existing output stays as it was
}

}  // namespace
}  // namespace tessera::testing
