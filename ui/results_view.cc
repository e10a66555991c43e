#include "ui/results_view.h"

#include <QHBoxLayout>
#include <QHeaderView>
#include <QSplitter>
#include <QVBoxLayout>
#include <QtCharts/QBarCategoryAxis>
#include <QtCharts/QBarSeries>
#include <QtCharts/QBarSet>
#include <QtCharts/QLineSeries>
#include <QtCharts/QValueAxis>

#include "app/jobs/results_job.h"
#include "ui/error_text.h"

namespace tessera::ui {
namespace {

using nlohmann::json;

QString Text(const json& j) {
  return j.is_string() ? QString::fromStdString(j.get<std::string>()) : QString();
}

QString CountText(const json& j) { return j.is_number() ? QString::number(j.get<double>()) : "—"; }

// A cell of a figure's row: its mean ± std, or why it has none.
QString EntryText(const json& row, size_t i) {
  const json& cell = row["cells"][i];
  if (cell.is_object()) return Text(cell["text"]);
  const json& missing = row["missing"][i];
  return missing.is_string() ? Text(missing) : QString("—");
}

QTableWidget* MakeTable(QWidget* parent) {
  auto* table = new QTableWidget(parent);
  table->setEditTriggers(QAbstractItemView::NoEditTriggers);
  table->setSelectionBehavior(QAbstractItemView::SelectRows);
  table->verticalHeader()->hide();
  table->horizontalHeader()->setStretchLastSection(true);
  return table;
}

void SetRow(QTableWidget* table, int row, const QStringList& cells) {
  for (int c = 0; c < cells.size(); ++c) table->setItem(row, c, new QTableWidgetItem(cells[c]));
}

QChart* NewChart(const QString& title) {
  auto* chart = new QChart;
  chart->setTitle(title);
  chart->legend()->setAlignment(Qt::AlignBottom);
  return chart;
}

}  // namespace

ResultsView::ResultsView(const ProjectSession& session, QWidget* parent)
    : QWidget(parent),
      session_(session),
      experiments_(new QListWidget(this)),
      tabs_(new QTabWidget(this)),
      summary_(new QLabel(this)),
      checks_(new QPlainTextEdit(this)),
      fig3_(MakeTable(this)),
      fig4_(MakeTable(this)),
      accuracy_chart_(new QChartView(this)),
      distance_chart_(new QChartView(this)),
      usage_attribute_(new QComboBox(this)),
      usage_(MakeTable(this)),
      usage_caption_(new QLabel(this)),
      usage_cloud_(new CloudPanel(this)),
      failures_(MakeTable(this)),
      failure_tile_(new ImageView("no image crops (a dataset of pre-segmented clouds)", this)),
      failure_caption_(new QLabel(this)),
      failure_cloud_(new CloudPanel(this)) {
  summary_->setWordWrap(true);
  // Names from the project and its files are shown as text, never as markup
  // (docs/RELIABILITY.md, Hostile names).
  for (QLabel* label : {summary_, usage_caption_, failure_caption_})
    label->setTextFormat(Qt::PlainText);
  auto* tables = new QWidget(this);
  auto* tables_layout = new QVBoxLayout(tables);
  tables_layout->addWidget(
      new QLabel("Fig. 3: accuracy on sequence 1 (mean ± std over the rounds)"));
  tables_layout->addWidget(fig3_, 1);
  tables_layout->addWidget(
      new QLabel("Fig. 4: accuracy per subset, of one model per round trained on sequences 1-4"));
  tables_layout->addWidget(fig4_, 2);

  auto* charts = new QWidget(this);
  auto* charts_layout = new QVBoxLayout(charts);
  charts_layout->addWidget(accuracy_chart_, 1);
  charts_layout->addWidget(distance_chart_, 1);

  auto* usage = new QWidget(this);
  auto* usage_left = new QVBoxLayout;
  usage_left->addWidget(usage_attribute_);
  usage_left->addWidget(usage_, 1);
  usage_caption_->setWordWrap(true);
  usage_left->addWidget(usage_caption_);
  auto* usage_layout = new QHBoxLayout(usage);
  usage_layout->addLayout(usage_left, 2);
  usage_layout->addWidget(usage_cloud_, 3);

  auto* failures = new QSplitter(Qt::Horizontal, this);
  failures->addWidget(failures_);
  auto* failure_right = new QWidget(this);
  auto* failure_layout = new QVBoxLayout(failure_right);
  failure_layout->addWidget(failure_tile_, 1);
  failure_caption_->setWordWrap(true);
  failure_layout->addWidget(failure_caption_);
  failure_layout->addWidget(failure_cloud_, 2);
  failures->addWidget(failure_right);

  tabs_->addTab(tables, "Tables");
  tabs_->addTab(charts, "Charts");
  tabs_->addTab(usage, "Feature usage");
  tabs_->addTab(failures, "Failures");
  checks_->setReadOnly(true);
  tabs_->addTab(checks_, "Checks");
  experiments_->setMaximumWidth(280);
  auto* right = new QWidget(this);
  auto* right_layout = new QVBoxLayout(right);
  right_layout->setContentsMargins(0, 0, 0, 0);
  right_layout->addWidget(summary_);
  right_layout->addWidget(tabs_, 1);
  auto* split = new QSplitter(this);
  split->addWidget(experiments_);
  split->addWidget(right);
  split->setStretchFactor(1, 4);
  auto* layout = new QHBoxLayout(this);
  layout->addWidget(split);

  connect(experiments_, &QListWidget::currentTextChanged, this, &ResultsView::ShowExperiment);
  connect(usage_attribute_, &QComboBox::currentTextChanged, this, &ResultsView::ShowUsage);
  connect(failures_, &QTableWidget::currentCellChanged, this,
          [this](int row) { ShowFailure(row); });
}

void ResultsView::Refresh() {
  if (!session_.IsOpen()) return;
  const QString chosen = experiment_;
  const QSignalBlocker quiet(experiments_);
  experiments_->clear();
  for (const ExperimentRow& e : session_.database().Experiments())
    if (e.kind == "evaluate") experiments_->addItem(QString::fromStdString(e.name));
  const auto found = experiments_->findItems(chosen, Qt::MatchExactly);
  const int row = found.isEmpty() ? experiments_->count() - 1 : experiments_->row(found.front());
  experiments_->setCurrentRow(row);  // the newest at first
  if (row >= 0) ShowExperiment(experiments_->item(row)->text());
}

void ResultsView::Fail(const std::exception& e) {
  error_ = ErrorLineOf(e);
  emit message(error_);
}

void ResultsView::ShowExperiment(const QString& name) {
  if (name.isEmpty()) return;
  try {
    report_ = ExperimentReport(session_.database(), name.toStdString());
  } catch (const std::exception& e) {
    Fail(e);
    return;
  }
  experiment_ = name;
  error_.clear();
  const json& x = report_["experiment"];
  summary_->setText(QString("%1 · %2 · grid %3 · %4 rounds · %5 samples of %6 persons")
                        .arg(name, Text(x["dataset_file"]), Text(x["grid"]), CountText(x["rounds"]),
                             CountText(x["samples"]), CountText(x["persons"])));
  // The report's checks: the random-label band, a set too easy, what could not be shown.
  QStringList lines;
  for (const json& w : report_["warnings"]) lines << "warning: " + Text(w);
  for (const json& s : report_["statements"]) lines << Text(s);
  checks_->setPlainText(lines.join("\n"));
  FillFig3(report_["fig3"]);
  FillFig4(report_["fig4"]);
  FillCharts(report_);
  {
    const QSignalBlocker quiet(usage_attribute_);
    usage_attribute_->clear();
    for (const json& a : report_["fig5"]) usage_attribute_->addItem(Text(a["attribute"]));
  }
  ShowUsage(usage_attribute_->currentText());
  FillFailures();
}

void ResultsView::FillFig3(const json& fig3) {
  QStringList header{"attribute", "n pos", "n neg"};
  for (const json& c : fig3["columns"]) header << Text(c["label"]);
  fig3_->clear();
  fig3_->setColumnCount(static_cast<int>(header.size()));
  fig3_->setHorizontalHeaderLabels(header);
  fig3_->setRowCount(static_cast<int>(fig3["rows"].size()));
  int r = 0;
  for (const json& row : fig3["rows"]) {
    QStringList cells{Text(row["attribute"]), CountText(row["n_pos"]), CountText(row["n_neg"])};
    for (size_t i = 0; i < row["cells"].size(); ++i) cells << EntryText(row, i);
    SetRow(fig3_, r++, cells);
  }
  fig3_->resizeColumnsToContents();
}

void ResultsView::FillFig4(const json& fig4) {
  QStringList header{"attribute", "method"};
  for (const json& s : fig4["subsets"]) header << Text(s["name"]);
  fig4_->clear();
  fig4_->setColumnCount(static_cast<int>(header.size()));
  fig4_->setHorizontalHeaderLabels(header);
  int rows = 0;
  for (const json& t : fig4["tables"]) rows += static_cast<int>(t["rows"].size());
  fig4_->setRowCount(rows);
  int r = 0;
  for (const json& t : fig4["tables"]) {
    for (const json& row : t["rows"]) {
      QStringList cells{Text(t["attribute"]), Text(row["method"])};
      for (size_t i = 0; i < row["cells"].size(); ++i) cells << EntryText(row, i);
      SetRow(fig4_, r++, cells);
    }
  }
  fig4_->resizeColumnsToContents();
}

void ResultsView::FillCharts(const json& report) {
  // Accuracy per attribute (categories) and feature set (bar sets), Fig. 3's columns.
  QChart* accuracy = NewChart("Accuracy on sequence 1 per attribute and feature set (%)");
  auto* bars = new QBarSeries;
  const json& fig3 = report["fig3"];
  QStringList attributes;
  for (const json& row : fig3["rows"]) attributes << Text(row["attribute"]);
  for (size_t c = 0; c < fig3["columns"].size(); ++c) {
    auto* set = new QBarSet(Text(fig3["columns"][c]["label"]));
    for (const json& row : fig3["rows"]) {
      const json& cell = row["cells"][c];
      *set << (cell.is_object() ? 100.0 * cell["mean"].get<double>() : 0.0);
    }
    bars->append(set);
  }
  accuracy->addSeries(bars);
  auto* categories = new QBarCategoryAxis;
  categories->append(attributes);
  accuracy->addAxis(categories, Qt::AlignBottom);
  bars->attachAxis(categories);
  auto* percent = new QValueAxis;
  percent->setRange(0, 100);
  percent->setTitleText("accuracy (%)");
  accuracy->addAxis(percent, Qt::AlignLeft);
  bars->attachAxis(percent);
  accuracy_chart_->setChart(accuracy);

  // Frame accuracy against distance, each attribute's main cell (0.5 m bins).
  QChart* distance = NewChart("Accuracy against distance to the sensor (main cell, test frames)");
  auto* metres = new QValueAxis;
  metres->setTitleText("distance (m)");
  auto* share = new QValueAxis;
  share->setRange(0, 100);
  share->setTitleText("accuracy (%)");
  distance->addAxis(metres, Qt::AlignBottom);
  distance->addAxis(share, Qt::AlignLeft);
  double lo = 1e9, hi = 0.0;
  for (const auto& [attribute, d] : report["distance"].items()) {
    auto* line = new QLineSeries;
    line->setName(QString::fromStdString(attribute));
    for (const json& bin : d["bins"]) {
      const double n = bin.value("n", 0.0);
      if (n <= 0.0) continue;
      const double from = bin.value("from", 0.0);
      line->append(from + 0.25, 100.0 * bin.value("right", 0.0) / n);
      lo = std::min(lo, from);
      hi = std::max(hi, from + 0.5);
    }
    distance->addSeries(line);
    line->attachAxis(metres);
    line->attachAxis(share);
  }
  if (hi > lo) metres->setRange(lo, hi);
  distance_chart_->setChart(distance);
}

void ResultsView::ShowUsage(const QString& attribute) {
  usage_->clear();
  usage_->setColumnCount(4);
  usage_->setHorizontalHeaderLabels({"feature", "stumps", "per model", "share of n_weak"});
  usage_->setRowCount(0);
  for (const json& a : report_["fig5"]) {
    if (Text(a["attribute"]) != attribute) continue;
    usage_->setRowCount(static_cast<int>(a["features"].size()));
    int r = 0;
    for (const json& f : a["features"]) {
      SetRow(usage_, r++,
             {Text(f["name"]), CountText(f["stumps"]),
              QString::number(f["per_model"].get<double>(), 'f', 1),
              QString::number(100.0 * f["share"].get<double>(), 'f', 1) + "%"});
    }
  }
  usage_->resizeColumnsToContents();
  if (attribute.isEmpty()) return;
  try {
    const VoxelView view =
        FeatureUsageView(session_.database(), experiment_.toStdString(), attribute.toStdString());
    usage_caption_->setText(QString::fromStdString(view.caption));
    usage_cloud_->ShowCrop(view.person, view.voxels, "no sample to draw the voxels over");
  } catch (const std::exception& e) {
    Fail(e);
  }
}

void ResultsView::FillFailures() {
  cases_.clear();
  try {
    cases_ = ListFailures(session_.database().path(), experiment_.toStdString(), "", "", 12);
  } catch (const std::exception& e) {
    Fail(e);
  }
  const QSignalBlocker quiet(failures_);
  failures_->clear();
  failures_->setColumnCount(8);
  failures_->setHorizontalHeaderLabels(
      {"attribute", "cell", "round", "person", "frame", "distance", "label → predicted", "score"});
  failures_->setRowCount(static_cast<int>(cases_.size()));
  for (size_t i = 0; i < cases_.size(); ++i) {
    const FailureCase& f = cases_[i];
    SetRow(failures_, static_cast<int>(i),
           {QString::fromStdString(f.attribute), QString::fromStdString(f.cell),
            QString::number(f.run), QString::fromStdString(f.person),
            f.frame >= 0 ? QString::number(f.frame) : "?",
            std::isfinite(f.distance) ? QString::number(f.distance, 'f', 2) + " m" : "?",
            QString("%1 → %2").arg(f.label ? "yes" : "no", f.predicted ? "yes" : "no"),
            QString::number(f.score, 'f', 3)});
  }
  failures_->resizeColumnsToContents();
  if (!cases_.empty()) {
    failures_->selectRow(0);
    ShowFailure(0);
  } else {
    failure_tile_->SetImage({});
    failure_cloud_->ShowCrop({}, {}, "no wrong prediction");
  }
}

void ResultsView::ShowFailure(int row) {
  if (row < 0 || static_cast<size_t>(row) >= cases_.size()) return;
  try {
    const FailureView view = LoadFailure(session_.database(), experiment_.toStdString(),
                                         cases_[static_cast<size_t>(row)]);
    failure_tile_->SetImage(ToQImage(view.tile));
    failure_caption_->setText(QString::fromStdString(view.cloud.caption));
    failure_cloud_->ShowCrop(view.cloud.person, view.cloud.voxels,
                             "the dataset file is not there: no cloud");
  } catch (const std::exception& e) {
    Fail(e);
  }
}

}  // namespace tessera::ui
