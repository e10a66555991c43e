// The researcher's Results (issue 14, docs/studio.md) over a copy of the tiny fixture project with
// one evaluation run by the evaluate job: the tables and charts are the report's figures, the
// feature usage and the failures draw their models' voxels over the sample in the 3D view.
#include <QTemporaryDir>
#include <QtCharts/QBarSeries>
#include <QtCharts/QChart>
#include <QtTest>
#include <filesystem>

#include "app/jobs/evaluate_job.h"
#include "app/jobs/report_job.h"
#include "ui/main_window.h"

namespace fs = std::filesystem;

class ResultsTest : public QObject {
  Q_OBJECT

 private slots:
  void initTestCase() {
    const fs::path tiny = TESSERA_TINY_PROJECT_DIR;
    if (!fs::exists(tiny / "complete")) QFAIL("the tiny_project fixture did not run");
    project_ = fs::path(dir_.path().toStdString()) / "tiny.db";
    fs::copy_file(tiny / "project.db", project_);
    tessera::EvaluateOptions options;
    options.project = project_;
    options.dataset = tiny / "tiny.h5";
    options.attributes = {"long_sleeves", "random_label"};
    options.protocol.rounds = 2;
    options.name = "studio_results";
    options.data.cache_dir = fs::path(dir_.path().toStdString()) / "cache";
    tessera::NullProgress progress;
    tessera::RunEvaluate(options, progress);
  }

  void showsTheReportsFiguresAndTheVoxels() {
    tessera::ui::MainWindow window;
    QVERIFY(window.OpenProject(QString::fromStdString(project_.string())));
    window.ShowResults();
    tessera::ui::ResultsView* results = window.resultsView();
    QVERIFY2(results->lastError().isEmpty(), qPrintable(results->lastError()));
    QCOMPARE(results->experiments()->count(), 1);
    QCOMPARE(results->experiments()->currentItem()->text(), QString("studio_results"));

    const auto db =
        tessera::ProjectDatabase::Open(project_, tessera::ProjectDatabase::Access::kRead);
    const auto report = tessera::ExperimentReport(db, "studio_results");
    // Fig. 3 and 4: the report's mean ± std texts, or its reason where a cell has none.
    const auto& fig3 = report["fig3"];
    QCOMPARE(results->fig3()->rowCount(), static_cast<int>(fig3["rows"].size()));
    QCOMPARE(results->fig3()->columnCount(), 3 + static_cast<int>(fig3["columns"].size()));
    for (int r = 0; r < results->fig3()->rowCount(); ++r) {
      const auto& row = fig3["rows"][static_cast<size_t>(r)];
      QCOMPARE(results->fig3()->item(r, 0)->text().toStdString(),
               row["attribute"].get<std::string>());
      for (size_t c = 0; c < fig3["columns"].size(); ++c) {
        const std::string expected = row["cells"][c].is_object()
                                         ? row["cells"][c]["text"].get<std::string>()
                                         : row["missing"][c].get<std::string>();
        QCOMPARE(results->fig3()->item(r, 3 + static_cast<int>(c))->text().toStdString(), expected);
      }
    }
    // Fig. 4: a row per attribute and method, the same texts. (The tiny set is too small for a
    // balanced test side, so its cells give their reason rather than a figure.)
    int row4 = 0;
    for (const auto& table : report["fig4"]["tables"]) {
      for (const auto& row : table["rows"]) {
        QCOMPARE(results->fig4()->item(row4, 1)->text().toStdString(),
                 row["method"].get<std::string>());
        const std::string first = row["cells"][0].is_object()
                                      ? row["cells"][0]["text"].get<std::string>()
                                      : row["missing"][0].get<std::string>();
        QCOMPARE(results->fig4()->item(row4, 2)->text().toStdString(), first);
        ++row4;
      }
    }
    QCOMPARE(results->fig4()->rowCount(), row4);

    // The charts: one bar set per Fig. 3 column, lines against distance.
    auto* bars = qobject_cast<QBarSeries*>(results->accuracyChart()->chart()->series().front());
    QVERIFY(bars != nullptr);
    QCOMPARE(bars->count(), static_cast<int>(report["fig3"]["columns"].size()));
    QVERIFY(!results->distanceChart()->chart()->series().isEmpty());

    // Fig. 5: the features of the chosen attribute, and its most used voxels over a person.
    results->usageAttribute()->setCurrentText("long_sleeves");
    QVERIFY(results->usage()->rowCount() > 0);
    QVERIFY(results->usageCloud()->cloud().has_value());
    QVERIFY(results->usageCloud()->cloud()->points.size() > 100);
    QVERIFY(results->usageCloud()->overlay().segments() >= 12);
    QCOMPARE(results->usageCloud()->overlay().segments() % 12, size_t{0});

    // Fig. 6: the failures, the selected one's crops and the voxels of the model that scored it.
    QVERIFY(!results->failureCases().empty());
    QCOMPARE(results->failures()->rowCount(), static_cast<int>(results->failureCases().size()));
    results->failures()->selectRow(1);
    QVERIFY(results->failureCloud()->cloud().has_value());
    QVERIFY(results->failureCloud()->overlay().segments() >= 12);
    QVERIFY(!results->failureTile().isNull());
  }

 private:
  QTemporaryDir dir_;
  fs::path project_;
};

QTEST_MAIN(ResultsTest)
#include "results_test.moc"
