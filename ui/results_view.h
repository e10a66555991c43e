#pragma once

#include <QComboBox>
#include <QLabel>
#include <QListWidget>
#include <QPlainTextEdit>
#include <QTabWidget>
#include <QTableWidget>
#include <QWidget>
#include <QtCharts/QChartView>
#include <nlohmann/json.hpp>
#include <vector>

#include "app/jobs/report_job.h"
#include "ui/cloud_panel.h"
#include "ui/image_view.h"
#include "ui/project_session.h"

namespace tessera::ui {

// The researcher's Results (docs/studio.md, Results): the project's experiments; for the chosen
// one the tables of Fig. 3 and Fig. 4 as mean ± std, charts of the accuracy per attribute and
// feature set and against distance, Fig. 5's feature usage with the most used voxels drawn over a
// person in the 3D view, and Fig. 6's failure browser (the most confident mistakes, their RGB and
// depth crops, the sample's cloud with the voxels of the model that scored it). Everything shown
// is what `tessera report` computes (app/jobs/report_job.h, results_job.h).
class ResultsView : public QWidget {
  Q_OBJECT

 public:
  ResultsView(const ProjectSession& session, QWidget* parent = nullptr);

  void Refresh();  // the experiments again, keeping the chosen one
  void ShowExperiment(const QString& name);
  void ShowUsage(const QString& attribute);
  void ShowFailure(int row);

  QListWidget* experiments() const { return experiments_; }
  QTabWidget* tabs() const { return tabs_; }
  QTableWidget* fig3() const { return fig3_; }
  QTableWidget* fig4() const { return fig4_; }
  QChartView* accuracyChart() const { return accuracy_chart_; }
  QChartView* distanceChart() const { return distance_chart_; }
  QComboBox* usageAttribute() const { return usage_attribute_; }
  QTableWidget* usage() const { return usage_; }
  CloudPanel* usageCloud() const { return usage_cloud_; }
  QTableWidget* failures() const { return failures_; }
  const QImage& failureTile() const { return failure_tile_->image(); }
  CloudPanel* failureCloud() const { return failure_cloud_; }
  const QString& lastError() const { return error_; }
  const std::vector<FailureCase>& failureCases() const { return cases_; }

 signals:
  void message(const QString& text);

 private:
  void FillFig3(const nlohmann::json& fig3);
  void FillFig4(const nlohmann::json& fig4);
  void FillCharts(const nlohmann::json& report);
  void FillFailures();
  void Fail(const std::exception& e);

  const ProjectSession& session_;
  QListWidget* experiments_;
  QTabWidget* tabs_;
  QLabel* summary_;
  QPlainTextEdit* checks_;
  QTableWidget* fig3_;
  QTableWidget* fig4_;
  QChartView* accuracy_chart_;
  QChartView* distance_chart_;
  QComboBox* usage_attribute_;
  QTableWidget* usage_;
  QLabel* usage_caption_;
  CloudPanel* usage_cloud_;
  QTableWidget* failures_;
  ImageView* failure_tile_;
  QLabel* failure_caption_;
  CloudPanel* failure_cloud_;
  QString experiment_;
  nlohmann::json report_;
  std::vector<FailureCase> cases_;
  QString error_;
};

}  // namespace tessera::ui
