// The report job on a hand-built experiment whose results follow evaluate_job.cc's ResultsJson
// and whose predictions point at rows of a small dataset file written here.
#include "app/jobs/report_job.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <set>
#include <sstream>

#include "core/util/error.h"
#include "io/dataset/dataset_file.h"
#include "io/db/project_database.h"
#include "tests/support/test_support.h"

namespace tessera {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;
using testing::TempDir;

const std::vector<std::string> kAttributes = {"gender",    "long_trousers", "long_sleeves",
                                              "long_hair", "jacket",        "random_label"};
constexpr int kPersons = 6;
constexpr int kSamples = 48;
constexpr int kTestPersons = 20;  // per round, in the persons counts
const std::vector<std::string> kSubsets = {"seq1", "seq1-3", "seq1-4", "far"};
const std::string kMainCell = "ours/ycbcr/seq1-4";

int PersonLabel(int person, size_t attribute) {
  return static_cast<int>((static_cast<size_t>(person) + attribute) % 2);
}

// `code` and `recording` name the persons and their recording (person_<n>, synthetic_rec).
void WriteDataset(const fs::path& path, const std::string& code = "person_",
                  const std::string& recording = "synthetic_rec") {
  DatasetHeader header;
  header.attributes = kAttributes;
  header.source_project = "test";
  header.tool_version = "test";
  header.export_options_json = "{}";
  std::vector<DatasetPerson> persons;
  for (int p = 0; p < kPersons; ++p) {
    DatasetPerson person;
    person.code = code + std::to_string(p);
    person.subject = "subject_" + std::to_string(p);
    person.dataset = "synthetic";
    for (size_t a = 0; a < kAttributes.size(); ++a) {
      person.labels.push_back(static_cast<int8_t>(PersonLabel(p, a)));
      person.votes.push_back({2, 1, 0});
      person.basis.push_back(0);
      person.truth.push_back(-1);
    }
    persons.push_back(std::move(person));
  }
  DatasetWriter writer(path, header, persons);
  for (int i = 0; i < kSamples; ++i) {
    DatasetSample s;
    s.person = persons[static_cast<size_t>(i % kPersons)].code;
    s.recording_id = 1;
    s.recording = recording;
    s.sequence = 1 + i % 4;
    s.frame = 100 + i;
    s.distance = 0.6 + 0.1 * i;
    s.cloud.width = 0;
    s.cloud.height = 1;
    s.crop_rgb = cv::Mat(kCropHeight, kCropWidth, CV_8UC3, cv::Scalar(200, 40 + i, 90));
    s.crop_depth = cv::Mat(kCropHeight, kCropWidth, CV_16UC1, cv::Scalar(2000 + 10 * i));
    s.crop_depth(cv::Rect(0, 0, 10, 10)).setTo(0);
    s.crop_mask = cv::Mat(kCropHeight, kCropWidth, CV_8UC1, cv::Scalar(255));
    writer.Append(s);
  }
  writer.Finish(std::vector<AttributeAgreement>(kAttributes.size()));
}

// evaluate_job stores null for a score no round could measure (a test side of one class).
json Summary(double mean) {
  if (std::isnan(mean)) return nullptr;
  return {{"mean", mean}, {"std", 0.02}, {"n", 2}};
}

// A cell whose two rounds score `accuracy`, or `per_round` when given.
json Cell(double accuracy, const std::vector<double>& per_round = {}) {
  json round = {{"accuracy", accuracy},
                {"balanced_test_samples", 40},
                {"frames", {{"accuracy", accuracy}, {"ma", accuracy}, {"f1", accuracy}}},
                {"persons", {{"tp", 6}, {"tn", 8}, {"fp", 3}, {"fn", kTestPersons - 17}}},
                {"train_samples", 60},
                {"train_accuracy", 0.97}};
  json rounds = json::array();
  for (int r = 0; r < 2; ++r) {
    round["round"] = r;
    if (!per_round.empty()) round["accuracy"] = per_round[static_cast<size_t>(r)];
    rounds.push_back(round);
  }
  if (!per_round.empty()) accuracy = (per_round[0] + per_round[1]) / 2;
  json cell = {
      {"rounds", rounds},
      {"summary",
       {{"accuracy", Summary(accuracy)},
        {"pooled_accuracy", accuracy - 0.005},
        {"frame_ma", Summary(accuracy)},
        {"frame_f1", Summary(accuracy - 0.01)},
        {"person_accuracy", Summary(accuracy)},
        {"person_ma", Summary(accuracy)},
        {"person_f1", Summary(accuracy)},
        {"train_accuracy", Summary(0.97)}}},
      {"models", 2},
      {"feature_usage", {{"density", 60}, {"ycbcr_mean_cb", 50}, {"height", 30}, {"points", 60}}},
      {"distance_bins",
       {{{"from", 1.5}, {"n", 10}, {"right", 5}}, {{"from", 0.5}, {"n", 12}, {"right", 9}}}}};
  return cell;
}

// Per-round accuracies of some cells, by attribute and cell key.
using RoundsOf = std::map<std::pair<std::string, std::string>, std::vector<double>>;

// An older demo grid, ours with Y'CbCr and HOG on the four subsets, so that it lacks cells; the
// cells given round by round join it.
json Results(const std::map<std::string, double>& accuracy_of, const RoundsOf& rounds_of = {}) {
  json cells = json::array();
  std::vector<std::string> keys;
  for (const std::string& s : kSubsets) keys.push_back("ours/ycbcr/" + s);
  for (const std::string& s : kSubsets) keys.push_back("hog/" + s);
  for (const auto& [cell, rounds] : rounds_of) {
    if (std::find(keys.begin(), keys.end(), cell.second) == keys.end()) keys.push_back(cell.second);
  }
  for (const std::string& k : keys) cells.push_back({{"key", k}});
  json attributes = json::object();
  for (size_t a = 0; a < kAttributes.size(); ++a) {
    const std::string& name = kAttributes[a];
    json per_cell = json::object();
    for (const std::string& k : keys) {
      const auto it = accuracy_of.find(name);
      const auto rounds = rounds_of.find({name, k});
      per_cell[k] = Cell(it != accuracy_of.end() ? it->second : 0.8,
                         rounds != rounds_of.end() ? rounds->second : std::vector<double>{});
    }
    attributes[name] = {{"persons", {{"yes", 3}, {"no", 3}, {"unlabelled", 0}}},
                        {"left_out", {{"too_few_votes", 0}, {"ties", 0}}},
                        {"cells", per_cell}};
  }
  return {{"grid", "demo"},
          {"rounds", 2},
          {"seed", 1},
          {"frame_step", 5},
          {"far_distance", 0.8},
          {"weak", 100},
          {"backend", "own"},
          {"boost", "discrete"},
          {"hog_available", true},
          {"samples", kSamples},
          {"persons", kPersons},
          {"subjects", kPersons},
          {"cells", cells},
          {"attributes", attributes}};
}

// jacket has few mistakes (fewer than a sheet holds), the others many; each sample is tested in
// both rounds, so a wrong sample must be shown once.
bool Wrong(const std::string& attribute, int sample) {
  return attribute == "jacket" ? sample % 10 == 0 : sample % 3 == 0;
}

std::vector<PredictionRow> Predictions(const std::string& code = "person_") {
  std::vector<PredictionRow> rows;
  for (size_t a = 0; a < kAttributes.size(); ++a) {
    for (const std::string& cell : {kMainCell, std::string("hog/seq1-4")}) {
      for (int run = 0; run < 2; ++run) {
        for (int i = 0; i < kSamples; ++i) {
          PredictionRow p;
          p.cell = cell;
          p.run = run;
          p.sample = i;
          p.attribute = kAttributes[a];
          p.person_code = code + std::to_string(i % kPersons);
          p.label = PersonLabel(i % kPersons, a);
          const bool wrong = cell == kMainCell ? Wrong(p.attribute, i) : i % 2 == 1;
          p.predicted = wrong ? 1 - p.label : p.label;
          const double confidence = 0.1 + 0.01 * i + 0.001 * run;
          p.score = p.predicted == 1 ? confidence : -confidence;
          rows.push_back(std::move(p));
        }
      }
    }
  }
  return rows;
}

std::string ReadText(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

class ReportJob : public ::testing::Test {
 protected:
  void SetUp() override {
    ProjectDatabase::Create(project_);
    WriteDataset(dataset_);
  }

  std::string AddExperiment(const std::string& name,
                            const std::map<std::string, double>& accuracy_of = {},
                            const RoundsOf& rounds_of = {}, const std::string& code = "person_") {
    ExperimentRow row;
    row.name = name;
    row.kind = "evaluate";
    row.dataset_file = dataset_.string();
    row.results_json = Results(accuracy_of, rounds_of).dump();
    ProjectDatabase db = ProjectDatabase::Open(project_, ProjectDatabase::Access::kWrite);
    db.AddExperiment(row, Predictions(code));
    return name;
  }

  ReportResult Report(const std::string& experiment, const fs::path& out, bool force = false) {
    ReportOptions options;
    options.project = project_;
    options.experiment = experiment;
    options.out_dir = out;
    options.force = force;
    NullProgress progress;
    return RunReport(options, progress);
  }

  static json ReadJson(const fs::path& out) { return json::parse(ReadText(out / "report.json")); }

  TempDir dir_;
  fs::path project_ = dir_ / "project.db";
  fs::path dataset_ = dir_ / "data.h5";
};

TEST_F(ReportJob, WritesTablesChartsAndFailureSheets) {
  AddExperiment("demo");
  const fs::path out = dir_ / "demo-report";
  const ReportResult result = Report("demo", out);
  EXPECT_EQ(result.out_dir, out);
  EXPECT_TRUE(result.crops);

  const std::string html = ReadText(out / "report.html");
  for (const std::string& a : kAttributes) EXPECT_NE(html.find(a), std::string::npos) << a;
  EXPECT_NE(html.find("not run"), std::string::npos);  // this grid has no baseline column

  const json doc = ReadJson(out);
  const json& fig3 = doc["fig3"];
  ASSERT_EQ(fig3["rows"].size(), 6u);
  ASSERT_EQ(fig3["columns"].size(), 7u);
  for (const json& row : fig3["rows"]) {
    ASSERT_EQ(row["cells"].size(), 7u);
    EXPECT_EQ(row["n_pos"], 3);
    EXPECT_TRUE(row["cells"][0].is_null());  // ours/baseline/seq1: not in this grid
    EXPECT_EQ(row["missing"][0], "not run");
    EXPECT_NEAR(row["cells"][5]["mean"].get<double>(), 0.8, 1e-12);  // ours/ycbcr/seq1
    EXPECT_NEAR(row["cells"][6]["std"].get<double>(), 0.02, 1e-12);  // hog/seq1
  }
  ASSERT_EQ(doc["fig4"]["tables"].size(), 5u);
  for (const json& table : doc["fig4"]["tables"]) {
    ASSERT_EQ(table["rows"].size(), 3u);
    for (const json& row : table["rows"]) EXPECT_EQ(row["cells"].size(), 4u);
    EXPECT_TRUE(table["rows"][1]["cells"][2].is_null());  // [1] is not in this grid
    EXPECT_FALSE(table["rows"][2]["cells"][2].is_null());
  }
  // The paper's figure beside each cell: Fig. 3's and Fig. 4's sequence-1 cells differ.
  EXPECT_NEAR(fig3["rows"][0]["paper"][5].get<double>(), 0.913, 1e-12);  // gender, +Y'CbCr
  EXPECT_NEAR(fig3["rows"][4]["paper"][0].get<double>(), 0.628, 1e-12);  // jacket, [1]
  EXPECT_NEAR(fig3["rows"][5]["paper"][6].get<double>(), 0.497, 1e-12);  // random label, HOG
  EXPECT_NEAR(doc["fig4"]["tables"][0]["rows"][2]["paper"][0].get<double>(), 0.904, 1e-12);
  EXPECT_NEAR(doc["fig4"]["tables"][1]["rows"][0]["paper"][3].get<double>(), 0.607, 1e-12);
  EXPECT_NE(html.find("paper 91.3%"), std::string::npos);
  EXPECT_NE(html.find("paper 60.7%"), std::string::npos);
  // Fig. 4's cells also give the rounds' frames pooled, as the paper's figures are taken.
  EXPECT_NEAR(doc["fig4"]["tables"][0]["rows"][2]["cells"][2]["pooled"].get<double>(), 0.795,
              1e-12);
  EXPECT_NE(html.find("pooled 79.5%"), std::string::npos);
  const json& usage = doc["fig5"][0];
  EXPECT_EQ(usage["cell"], kMainCell);
  EXPECT_EQ(usage["features"][0]["name"], "density");  // ties sorted by name: density, points
  EXPECT_NEAR(usage["features"][0]["per_model"].get<double>(), 30.0, 1e-12);
  EXPECT_NEAR(usage["features"][0]["share"].get<double>(), 0.3, 1e-12);
  EXPECT_FALSE(doc["metrics"].empty());

  ASSERT_FALSE(result.charts.empty());
  for (const std::string& chart : result.charts) {
    const cv::Mat image = cv::imread((out / chart).string());
    ASSERT_FALSE(image.empty()) << chart;
    EXPECT_EQ(image.cols, 900) << chart;
    EXPECT_EQ(image.rows, 450) << chart;
    EXPECT_NE(html.find(chart), std::string::npos) << chart;
  }
  EXPECT_TRUE(fs::exists(out / "charts/accuracy_distance.png"));
  EXPECT_TRUE(fs::exists(out / "charts/fig3_accuracy.png"));
}

// Names come from other people's files and projects: in the HTML each is text, never markup
// (docs/RELIABILITY.md, Hostile names).
TEST_F(ReportJob, EscapesHostileNamesInTheHtml) {
  const std::string hostile = "<script>alert('x')</script>\"onload=\"&";
  WriteDataset(dataset_, hostile + "_", hostile);
  AddExperiment(hostile, {}, {}, hostile + "_");
  const fs::path out = dir_ / "hostile";
  Report(hostile, out);
  const std::string html = ReadText(out / "report.html");
  EXPECT_EQ(html.find("<script"), std::string::npos);
  EXPECT_EQ(html.find("\"onload"), std::string::npos);
  EXPECT_EQ(html.find("'x'"), std::string::npos);
  EXPECT_NE(html.find("&lt;script&gt;alert(&#39;x&#39;)&lt;/script&gt;&quot;onload=&quot;&amp;"),
            std::string::npos);
  // The names did reach the page: the title, and the failure sheets' persons and recording.
  EXPECT_NE(html.find("<title>&lt;script&gt;"), std::string::npos);
  EXPECT_NE(html.find("&lt;/script&gt;&quot;onload=&quot;&amp;_0"), std::string::npos);
}

TEST_F(ReportJob, ShowsTheMostConfidentMistakesOfTheMainCellOncePerSample) {
  AddExperiment("demo");
  const fs::path out = dir_ / "r";
  Report("demo", out);
  const json doc = ReadJson(out);
  ASSERT_EQ(doc["failures"]["attributes"].size(), kAttributes.size());
  for (const json& a : doc["failures"]["attributes"]) {
    const std::string attribute = a["attribute"];
    EXPECT_EQ(a["cell"], kMainCell);
    int wrong = 0;
    for (int i = 0; i < kSamples; ++i) wrong += Wrong(attribute, i) ? 1 : 0;
    EXPECT_EQ(a["wrong_samples"], wrong);
    EXPECT_EQ(a["wrong_predictions"], 2 * wrong);
    ASSERT_EQ(a["cases"].size(), static_cast<size_t>(std::min(12, wrong))) << attribute;
    std::set<int64_t> samples;
    double previous = 1e9;
    for (const json& f : a["cases"]) {
      EXPECT_NE(f["predicted"], f["label"]);
      EXPECT_TRUE(samples.insert(f["sample"].get<int64_t>()).second);
      const double confidence = std::abs(f["score"].get<double>());
      EXPECT_LE(confidence, previous);
      previous = confidence;
      EXPECT_EQ(f["frame"], 100 + f["sample"].get<int>());
      const cv::Mat tile = cv::imread((out / f["image"].get<std::string>()).string());
      ASSERT_FALSE(tile.empty());
      EXPECT_EQ(tile.cols, 2 * 2 * kCropWidth + 24);
      const cv::Vec3b crop = tile.at<cv::Vec3b>(20, 20);  // imread: B, G, R
      EXPECT_EQ(crop[2], 200);
      EXPECT_EQ(crop[0], 90);
      if (&f == &a["cases"][0]) {
        const cv::Mat sheet = cv::imread((out / a["sheet"].get<std::string>()).string());
        ASSERT_FALSE(sheet.empty());
        EXPECT_EQ(sheet.at<cv::Vec3b>(36 + 20, 20), crop);  // below the sheet's title
      }
    }
    EXPECT_EQ(a["cases"][0]["sample"], attribute == "jacket" ? 40 : 45);  // the largest |score|
    EXPECT_EQ(a["cases"][0]["run"], 1);
  }
}

TEST_F(ReportJob, WarnsWhenAnAttributeIsTooEasy) {
  AddExperiment("easy", {{"long_hair", 0.99}});
  AddExperiment("fair", {{"long_hair", 0.9}, {"random_label", 0.99}});
  Report("easy", dir_ / "easy");
  Report("fair", dir_ / "fair");
  const json easy = ReadJson(dir_ / "easy"), fair = ReadJson(dir_ / "fair");
  ASSERT_EQ(easy["warnings"].size(), 1u);
  EXPECT_NE(easy["warnings"][0].get<std::string>().find("too easy to mean anything"),
            std::string::npos);
  EXPECT_NE(easy["warnings"][0].get<std::string>().find("long_hair"), std::string::npos);
  EXPECT_NE(ReadText(dir_ / "easy/report.html").find("too easy"), std::string::npos);
  EXPECT_TRUE(fair["warnings"].empty());  // the control is no attribute to be too easy
  EXPECT_EQ(ReadText(dir_ / "fair/report.html").find("too easy"), std::string::npos);
}

TEST_F(ReportJob, SaysWhetherTheRandomLabelLiesInTheBinomialBand) {
  // n = 20 test persons: 0.5 +- 2.576 * sqrt(0.25 / 20) = [21.2%, 78.8%].
  AddExperiment("inside", {{"random_label", 0.55}});
  AddExperiment("outside", {{"random_label", 0.85}});
  Report("inside", dir_ / "inside");
  Report("outside", dir_ / "outside");
  const json inside = ReadJson(dir_ / "inside"), outside = ReadJson(dir_ / "outside");
  const json& check = inside["checks"]["random_label"][0];
  EXPECT_EQ(check["n_persons"], kTestPersons);
  EXPECT_NEAR(check["low"].get<double>(), 0.5 - 2.576 * std::sqrt(0.25 / kTestPersons), 1e-12);
  EXPECT_TRUE(check["within"].get<bool>());
  EXPECT_FALSE(outside["checks"]["random_label"][0]["within"].get<bool>());
  const auto says = [](const json& doc, const std::string& text) {
    for (const json& s : doc["statements"]) {
      if (s.get<std::string>().find(text) != std::string::npos) return true;
    }
    return false;
  };
  EXPECT_TRUE(says(inside, "55.0% lies within the binomial 99% band around 50% for 20 test"));
  EXPECT_FALSE(says(inside, "lies outside"));
  EXPECT_TRUE(says(outside, "85.0% lies outside the binomial 99% band"));
  EXPECT_NE(ReadText(dir_ / "outside/report.html").find("lies outside"), std::string::npos);
}

std::string StatementAbout(const json& doc, const std::string& start) {
  for (const json& s : doc["statements"]) {
    const std::string text = s.get<std::string>();
    if (text.rfind(start, 0) == 0) return text;
  }
  return "";
}

// Round by round: gender's ours beats HOG in both rounds by about the same (sure), and the
// baseline by little (not sure); long hair's Y'CbCr falls below the baseline in both (sure).
TEST_F(ReportJob, SaysWhetherThePaperOrderingHoldsAndHowSure) {
  AddExperiment("ordering", {},
                {{{"gender", "ours/ycbcr/seq1"}, {0.80, 0.84}},
                 {{"gender", "hog/seq1"}, {0.60, 0.62}},
                 {{"gender", "ours/baseline/seq1"}, {0.78, 0.80}},
                 {{"long_hair", "ours/ycbcr/seq1"}, {0.81, 0.82}},
                 {{"long_hair", "hog/seq1"}, {0.60, 0.60}},
                 {{"long_hair", "ours/baseline/seq1"}, {0.95, 0.97}}});
  Report("ordering", dir_ / "r");
  const json doc = ReadJson(dir_ / "r");
  EXPECT_EQ(StatementAbout(doc, "gender, sequence 1:"),
            "gender, sequence 1: ours above HOG by 21.0 points (higher in 2 of 2 rounds, p = "
            "0.023); Y'CbCr above the baseline by 3.0 points (higher in 2 of 2 rounds, p = "
            "0.150): the paper's ordering holds, but not sure at 5% with these rounds.");
  EXPECT_NE(StatementAbout(doc, "long_hair, sequence 1:")
                .find("Y'CbCr below the baseline by 14.5 points (higher in 0 of 2 rounds, p = "
                      "0.0"),
            std::string::npos);
  EXPECT_NE(StatementAbout(doc, "long_hair, sequence 1:")
                .find("the paper's ordering does not hold, sure at 5%."),
            std::string::npos);
  // Cells that score the same in every round are level: ours is not above HOG.
  EXPECT_NE(StatementAbout(doc, "jacket, sequence 1:").find("level with HOG"), std::string::npos);
  EXPECT_EQ(StatementAbout(doc, "random_label, sequence 1:"), "");
  json gender;
  for (const json& o : doc["checks"]["ordering"]) {
    if (o["attribute"] == "gender") gender = o;
  }
  ASSERT_TRUE(gender.is_object());
  EXPECT_TRUE(gender["holds"].get<bool>());
  EXPECT_FALSE(gender["sure"].get<bool>());
  EXPECT_TRUE(gender["comparisons"][0]["sure"].get<bool>());
  EXPECT_NEAR(gender["comparisons"][0]["mean_difference"].get<double>(), 0.21, 1e-12);
}

TEST_F(ReportJob, SaysWhenTheControlCouldNotBeMeasured) {
  AddExperiment("unmeasured", {{"random_label", std::nan("")}});
  Report("unmeasured", dir_ / "r");
  const json doc = ReadJson(dir_ / "r");
  EXPECT_TRUE(doc["checks"]["random_label"].empty());
  const std::string statements = doc["statements"].dump();
  EXPECT_NE(statements.find("random_label was evaluated without a measurable accuracy"),
            std::string::npos);
  EXPECT_NE(statements.find("No accuracy could be measured for random_label (a test side of one "
                            "class in every round)."),
            std::string::npos);
  EXPECT_TRUE(doc["fig3"]["rows"][5]["cells"][5].is_null());
  EXPECT_EQ(doc["fig3"]["rows"][5]["missing"][5], "no result");
}

TEST_F(ReportJob, RefusesAnExistingFolderUnlessForced) {
  AddExperiment("demo");
  const fs::path out = dir_ / "existing";
  fs::create_directory(out);
  std::ofstream(out / "keep.txt") << "mine";
  EXPECT_THROW(Report("demo", out), InputError);
  EXPECT_EQ(ReadText(out / "keep.txt"), "mine");
  EXPECT_FALSE(fs::exists(out / "report.html"));
  for (const auto& entry : fs::directory_iterator(dir_.path())) {
    EXPECT_EQ(entry.path().filename().string().find(".existing"), std::string::npos);
  }
  Report("demo", out, true);
  EXPECT_FALSE(fs::exists(out / "keep.txt"));
  EXPECT_TRUE(fs::exists(out / "report.html"));
}

TEST_F(ReportJob, UnknownExperimentIsBadInput) {
  AddExperiment("demo");
  EXPECT_THROW(Report("nope", dir_ / "x"), InputError);
  EXPECT_THROW(Report("99", dir_ / "x"), InputError);
  EXPECT_FALSE(fs::exists(dir_ / "x"));
  EXPECT_THROW(ListFailures(project_, "nope", "", "", 5), InputError);
}

TEST_F(ReportJob, WithoutTheDatasetFileTheReportHasNoCrops) {
  AddExperiment("demo");
  fs::remove(dataset_);
  const fs::path out = dir_ / "r";
  const ReportResult result = Report("demo", out);
  EXPECT_FALSE(result.crops);
  const json doc = ReadJson(out);
  bool said = false;
  for (const json& s : doc["statements"]) {
    said = said || s.get<std::string>().find("is missing") != std::string::npos;
  }
  EXPECT_TRUE(said);
  EXPECT_NE(ReadText(out / "report.html").find("is missing"), std::string::npos);
  for (const json& a : doc["failures"]["attributes"]) {
    EXPECT_FALSE(a["cases"].empty());
    for (const json& f : a["cases"]) {
      EXPECT_TRUE(f["image"].is_null());
      EXPECT_TRUE(f["frame"].is_null());
      EXPECT_TRUE(f["distance"].is_null());
    }
  }
  EXPECT_TRUE(fs::is_empty(out / "failures"));
}

TEST_F(ReportJob, ListFailuresRanksAsTheReport) {
  AddExperiment("demo");
  const fs::path out = dir_ / "r";
  Report("demo", out);
  const json doc = ReadJson(out);
  const std::vector<FailureCase> listed = ListFailures(project_, "demo", "long_hair", "", 12);
  const json& shown = doc["failures"]["attributes"][3];
  ASSERT_EQ(shown["attribute"], "long_hair");
  ASSERT_EQ(listed.size(), shown["cases"].size());
  for (size_t i = 0; i < listed.size(); ++i) {
    EXPECT_EQ(listed[i].sample, shown["cases"][i]["sample"].get<int64_t>());
    EXPECT_EQ(listed[i].cell, kMainCell);
    EXPECT_EQ(listed[i].frame, 100 + listed[i].sample);
  }
  EXPECT_EQ(ListFailures(project_, "demo", "", "", 3).size(), 3 * kAttributes.size());
  const std::vector<FailureCase> hog = ListFailures(project_, "1", "gender", "hog/seq1-4", 0);
  EXPECT_EQ(hog.size(), static_cast<size_t>(kSamples / 2));
  for (const FailureCase& f : hog) EXPECT_EQ(f.sample % 2, 1);
  EXPECT_THROW(ListFailures(project_, "demo", "wears_hat", "", 3), InputError);
  EXPECT_THROW(ListFailures(project_, "demo", "", "ours/baseline/seq1", 3), InputError);
}

}  // namespace
}  // namespace tessera
