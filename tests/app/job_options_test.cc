// The shared descriptions of the jobs' options (app/jobs/job_options.h): every option's text
// round-trips, the parsers refuse with the option's name, and the descriptions set the fields the
// jobs read.
#include "app/jobs/job_options.h"

#include <gtest/gtest.h>

#include "app/jobs/detect_job.h"
#include "app/jobs/evaluate_job.h"
#include "app/jobs/export_job.h"
#include "app/jobs/import_job.h"
#include "app/jobs/report_job.h"
#include "app/jobs/train_job.h"
#include "core/util/error.h"

namespace tessera {
namespace {

void ExpectRoundTrip(const JobOptions& options) {
  for (const JobOption& o : options.all()) {
    const std::string before = o.value();
    o.assign(before);
    EXPECT_EQ(o.value(), before) << o.name;
  }
}

TEST(JobOptions, EveryJobsOptionsRoundTrip) {
  ExportOptions e;
  JobOptions export_options;
  DescribeExportOptions(e, export_options);
  ExpectRoundTrip(export_options);
  EvaluateOptions v;
  JobOptions evaluate_options;
  DescribeEvaluateOptions(v, evaluate_options);
  ExpectRoundTrip(evaluate_options);
  TrainJobOptions t;
  JobOptions train_options;
  DescribeTrainOptions(t, train_options);
  ExpectRoundTrip(train_options);
  ImportOptions i;
  i.paths = {"/data/a,b", "/data/c"};  // a path may hold a comma
  i.reader.intrinsics = Intrinsics{640, 480, 525.0, 525.0, 319.5, 239.5};
  JobOptions import_options;
  DescribeImportOptions(i, import_options);
  ExpectRoundTrip(import_options);
  EXPECT_EQ(i.paths.size(), 2u);
  EXPECT_EQ(i.reader.intrinsics->cx, 319.5);
  DetectOptions d;
  JobOptions detect_options;
  DescribeDetectOptions(d, detect_options);
  ExpectRoundTrip(detect_options);
  ReportOptions r;
  JobOptions report_options;
  DescribeReportOptions(r, report_options);
  ExpectRoundTrip(report_options);
}

TEST(JobOptions, TextsReachTheJobsFields) {
  ExportOptions e;
  JobOptions options;
  DescribeExportOptions(e, options);
  options.Find("--source").assign("detector,manual");
  options.Find("--frame-step").assign("3,srl_2=5");
  options.Find("--recording").assign("4,7");
  options.Find("--layout").assign("srl");
  options.Find("--min-distance").assign("0.75");
  options.Find("--blur-faces").assign("true");
  EXPECT_EQ(e.sources,
            (std::vector<DetectionSource>{DetectionSource::kDetector, DetectionSource::kManual}));
  EXPECT_EQ(e.default_step, 3);
  EXPECT_EQ(e.StepFor("srl_2"), 5);
  EXPECT_EQ(e.recordings, (std::vector<int64_t>{4, 7}));
  EXPECT_EQ(e.layout, ExportLayout::kSrl);
  EXPECT_DOUBLE_EQ(e.min_distance, 0.75);
  EXPECT_TRUE(e.blur_faces);
  EXPECT_EQ(options.Find("--frame-step").value(), "3,srl_2=5");

  TrainJobOptions t;
  JobOptions train;
  DescribeTrainOptions(t, train);
  train.Find("--no-balance").assign("true");
  train.Find("--box").assign("0.5,0.7,1.6");
  train.Find("--threads").assign("3");
  train.Find("--boost").assign("discrete");
  EXPECT_FALSE(t.balance);
  EXPECT_DOUBLE_EQ(t.data.box.box_width, 0.5);
  EXPECT_DOUBLE_EQ(t.data.box.box_depth, 0.7);
  EXPECT_EQ(t.data.threads, 3);
  EXPECT_EQ(t.learner.boost.threads, 3);
  EXPECT_EQ(t.learner.boost.kind, BoostKind::kDiscrete);
}

std::string Refusal(const JobOptions& options, const std::string& name, const std::string& text) {
  try {
    options.Find(name).assign(text);
  } catch (const InputError& e) {
    return ErrorLine(e.where(), e.what());
  }
  return "accepted";
}

TEST(JobOptions, RefusalsNameTheOption) {
  ExportOptions e;
  JobOptions options;
  DescribeExportOptions(e, options);
  EXPECT_EQ(Refusal(options, "--min-votes", "two"), "--min-votes: 'two' is not a whole number");
  EXPECT_EQ(Refusal(options, "--min-distance", "near"), "--min-distance: 'near' is not a number");
  EXPECT_EQ(Refusal(options, "--source", "camera"),
            "--source: 'camera' is not ground_truth, manual or detector");
  EXPECT_EQ(Refusal(options, "--frame-step", "srl_2=x"),
            "--frame-step: 'srl_2=x' is not N or KIND=N");
  EXPECT_EQ(Refusal(options, "--layout", "zip"), "--layout: 'zip' is not hdf5 or srl");
  EXPECT_EQ(Refusal(options, "--blur-faces", "maybe"), "--blur-faces: is true or false");
  EvaluateOptions v;
  JobOptions evaluate;
  DescribeEvaluateOptions(v, evaluate);
  EXPECT_EQ(Refusal(evaluate, "--box", "1,2"),
            "--box: '1,2' is not W,D,H in metres (e.g. 0.6,0.6,1.8)");
  EXPECT_EQ(Refusal(evaluate, "--grid", "all"), "--grid: 'all' is not one of demo, paper");
  EXPECT_EQ(Refusal(evaluate, "--seed", "-1"), "--seed: must be 0 or more");
  EXPECT_EQ(Refusal(evaluate, "--far-distance", "far"), "--far-distance: 'far' is not a number");
  evaluate.Find("--far-distance").assign("-0.5");
  EXPECT_THROW(v.Check(), InputError);
  evaluate.Find("--far-distance").assign("1.2");
  EXPECT_EQ(v.protocol.far_distance, 1.2);
  EXPECT_NO_THROW(v.Check());
  EXPECT_THROW(evaluate.Find("--nope"), std::out_of_range);
  ImportOptions i;
  JobOptions import;
  DescribeImportOptions(i, import);
  EXPECT_EQ(Refusal(import, "--intrinsics", "640,480"),
            "--intrinsics: expected W,H,FX,FY,CX,CY (e.g. 640,480,525,525,319.5,239.5)");
  DetectOptions d;
  JobOptions detect;
  DescribeDetectOptions(d, detect);
  detect.Find("--detector").assign("pcl");
  EXPECT_EQ(d.detector, DetectorKind::kPcl);
}

}  // namespace
}  // namespace tessera
