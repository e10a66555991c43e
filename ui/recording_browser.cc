#include "ui/recording_browser.h"

#include <QFileDialog>
#include <QHBoxLayout>
#include <QKeyEvent>
#include <QSplitter>
#include <QVBoxLayout>
#include <algorithm>

#include "app/jobs/render_frame_job.h"
#include "ui/error_text.h"

namespace tessera::ui {
namespace {

// The recording's frame interval in milliseconds: the median step of its timestamps, 33 (30
// frames a second) when they do not tell.
int FrameIntervalMs(const std::vector<FrameRow>& frames) {
  std::vector<double> steps;
  for (size_t i = 1; i < frames.size(); ++i)
    steps.push_back(frames[i].entry.timestamp - frames[i - 1].entry.timestamp);
  if (steps.empty()) return 33;
  std::nth_element(steps.begin(), steps.begin() + static_cast<std::ptrdiff_t>(steps.size() / 2),
                   steps.end());
  const double step = steps[steps.size() / 2];
  return step > 0.001 && step < 10.0 ? static_cast<int>(1000.0 * step + 0.5) : 33;
}

}  // namespace

RecordingBrowser::RecordingBrowser(const ProjectSession& session, QWidget* parent)
    : QWidget(parent),
      session_(session),
      list_(new QListWidget(this)),
      sources_(new QComboBox(this)),
      rgb_(new ImageView("no colour image", this)),
      depth_(new ImageView("no depth image", this)),
      cloud_(new CloudPanel(this)),
      models_(new QPushButton("Classify with models…", this)),
      scores_(new QListWidget(this)),
      timeline_(new QSlider(Qt::Horizontal, this)),
      where_(new QLabel(this)) {
  where_->setTextFormat(Qt::PlainText);  // the error line may name a user's file
  sources_->addItem("All detections");
  sources_->addItem("Ground truth only", static_cast<int>(DetectionSource::kGroundTruth));
  sources_->addItem("Detector only", static_cast<int>(DetectionSource::kDetector));
  sources_->addItem("Manual only", static_cast<int>(DetectionSource::kManual));
  sources_->setFocusPolicy(Qt::NoFocus);  // the arrow keys stay the timeline's
  timeline_->setPageStep(10);
  timeline_->installEventFilter(this);
  list_->installEventFilter(this);
  if (cloud_->view() != nullptr) cloud_->view()->installEventFilter(this);
  // RGB over depth, the 3D view beside them, as wide as the two pictures.
  auto* pictures = new QSplitter(Qt::Vertical, this);
  pictures->addWidget(rgb_);
  pictures->addWidget(depth_);
  auto* views = new QSplitter(this);
  views->addWidget(pictures);
  views->addWidget(cloud_);
  views->setStretchFactor(0, 1);
  views->setStretchFactor(1, 1);
  auto* right = new QWidget(this);
  auto* right_layout = new QVBoxLayout(right);
  right_layout->setContentsMargins(0, 0, 0, 0);
  right_layout->addWidget(views, 1);
  right_layout->addWidget(timeline_);
  right_layout->addWidget(where_);
  auto* left = new QWidget(this);
  auto* left_layout = new QVBoxLayout(left);
  left_layout->setContentsMargins(0, 0, 0, 0);
  left_layout->addWidget(sources_);
  left_layout->addWidget(list_);
  left_layout->addWidget(models_);
  left_layout->addWidget(scores_);
  scores_->setFocusPolicy(Qt::NoFocus);
  scores_->setMaximumHeight(180);
  scores_->hide();
  models_->setFocusPolicy(Qt::NoFocus);
  connect(models_, &QPushButton::clicked, this, [this] {
    LoadModels(QFileDialog::getOpenFileNames(this, "Model files (tessera train)", {},
                                             "Tessera models (*.json);;All files (*)"));
  });
  auto* split = new QSplitter(this);
  split->addWidget(left);
  split->addWidget(right);
  split->setStretchFactor(1, 4);
  auto* layout = new QHBoxLayout(this);
  layout->addWidget(split);
  connect(list_, &QListWidget::currentRowChanged, this, [this](int row) {
    if (row >= 0) ShowRecording(list_->item(row)->data(Qt::UserRole).toLongLong());
  });
  connect(timeline_, &QSlider::valueChanged, this, &RecordingBrowser::ShowFrame);
  connect(sources_, &QComboBox::currentIndexChanged, this, [this] { ShowFrame(position()); });
  connect(&timer_, &QTimer::timeout, this, [this] {
    if (position() + 1 >= frameCount()) {
      timer_.stop();
      return;
    }
    Step(1);
  });
}

void RecordingBrowser::Refresh() {
  if (!session_.IsOpen()) return;
  const int64_t chosen = recording_.id;
  const int at = position();
  {
    const QSignalBlocker quiet(list_);
    list_->clear();
    for (const RecordingRow& r : session_.database().Recordings()) {
      auto* item = new QListWidgetItem(QString("%1 · %2  (%3 frames)")
                                           .arg(r.id)
                                           .arg(QString::fromStdString(r.name))
                                           .arg(static_cast<qlonglong>(r.frame_count)),
                                       list_);
      item->setData(Qt::UserRole, QVariant::fromValue<qlonglong>(r.id));
      if (r.id == chosen) list_->setCurrentItem(item);
    }
  }
  if (list_->count() == 0) return;
  if (list_->currentRow() < 0) {
    list_->setCurrentRow(0);  // shows it
    return;
  }
  ShowRecording(chosen);
  ShowFrame(std::min(at, frameCount() - 1));
}

void RecordingBrowser::ShowRecording(int64_t recording_id) {
  timer_.stop();
  try {
    recording_ = session_.database().Recording(recording_id);
    FrameFilter filter;
    filter.recording_id = recording_id;
    frames_ = session_.database().Frames(filter);
  } catch (const std::exception& e) {
    error_ = QString::fromUtf8(e.what());
    emit message(error_);
    return;
  }
  timer_.setInterval(FrameIntervalMs(frames_));
  fit_camera_ = true;
  const QSignalBlocker quiet(timeline_);
  timeline_->setRange(0, std::max(0, frameCount() - 1));
  timeline_->setValue(0);
  ShowFrame(0);
}

void RecordingBrowser::ShowFrame(int position) {
  if (frames_.empty() || position < 0 || position >= frameCount()) return;
  if (timeline_->value() != position) {
    const QSignalBlocker quiet(timeline_);
    timeline_->setValue(position);
  }
  const FrameRow& frame = frames_[static_cast<size_t>(position)];
  try {
    DrawFrameOptions options;
    options.with_cloud = true;
    options.with_crops = classifier_ != nullptr;
    if (sources_->currentData().isValid())
      options.source = static_cast<DetectionSource>(sources_->currentData().toInt());
    const FramePictures pictures = DrawFrame(session_.database(), recording_, frame, options);
    rgb_->SetImage(ToQImage(pictures.rgb));
    depth_->SetImage(ToQImage(pictures.depth));
    cloud_->SetFrame(pictures.cloud, pictures.detections, fit_camera_,
                     QString("recording %1 has no sensor pose: no 3D view").arg(recording_.id));
    ShowScores(pictures);
    fit_camera_ = false;
    error_.clear();
    where_->setText(QString("frame %1 · %2 of %3 · t = %4 s · %5 detections")
                        .arg(frame.entry.index)
                        .arg(position + 1)
                        .arg(frameCount())
                        .arg(frame.entry.timestamp, 0, 'f', 3)
                        .arg(pictures.detections.size()));
  } catch (const std::exception& e) {
    // A frame whose files moved away: the CLI's line, and the browser stays usable.
    error_ = ErrorLineOf(e);
    rgb_->SetImage({});
    depth_->SetImage({});
    cloud_->SetFrame(std::nullopt, {}, false, error_);
    where_->setText(error_);
    emit message(error_);
  }
}

bool RecordingBrowser::LoadModels(const QStringList& files) {
  if (files.isEmpty()) {
    classifier_.reset();
  } else {
    try {
      std::vector<std::filesystem::path> paths;
      for (const QString& f : files) paths.emplace_back(f.toStdString());
      classifier_ = std::make_unique<LiveClassifier>(paths);
    } catch (const std::exception& e) {
      error_ = ErrorLineOf(e);
      emit message(error_);
      return false;
    }
  }
  ShowFrame(position());
  return true;
}

void RecordingBrowser::ShowScores(const FramePictures& pictures) {
  live_scores_.clear();
  scores_->clear();
  scores_->setVisible(classifier_ != nullptr);
  if (classifier_ == nullptr) return;
  if (!pictures.cloud) {
    scores_->addItem("no cloud to classify (no sensor pose)");
    return;
  }
  const std::vector<std::string>& attributes = classifier_->attributes();
  for (size_t k = 0; k < pictures.detections.size() && k < pictures.cloud->crops.size(); ++k) {
    const DetectionRow& d = pictures.detections[k];
    live_scores_.push_back(classifier_->Classify(pictures.cloud->crops[k]));
    QStringList parts;
    for (size_t m = 0; m < attributes.size(); ++m) {
      const Classification& c = live_scores_.back()[m];
      parts << QString("%1 %2 (%3)")
                   .arg(QString::fromStdString(attributes[m]), c.label == 1 ? "yes" : "no")
                   .arg(c.score, 0, 'f', 2);
    }
    const std::string who = d.person_code.empty() ? d.track : d.person_code;
    auto* item = new QListWidgetItem(QString::fromStdString(who) + ": " + parts.join(" · "));
    const cv::Scalar colour = pictures.cloud->colours[k];
    item->setForeground(QColor(static_cast<int>(colour[0]), static_cast<int>(colour[1]),
                               static_cast<int>(colour[2]))
                            .darker(160));
    scores_->addItem(item);
  }
}

void RecordingBrowser::Step(int frames) {
  ShowFrame(std::clamp(position() + frames, 0, std::max(0, frameCount() - 1)));
}

void RecordingBrowser::TogglePlay() {
  if (timer_.isActive()) {
    timer_.stop();
  } else if (frameCount() > 1) {
    if (position() + 1 >= frameCount()) ShowFrame(0);  // from the start again
    timer_.start();
  }
}

bool RecordingBrowser::eventFilter(QObject* watched, QEvent* event) {
  if (event->type() != QEvent::KeyPress) return QWidget::eventFilter(watched, event);
  const auto* key = static_cast<QKeyEvent*>(event);
  if (key->modifiers() != Qt::NoModifier && key->modifiers() != Qt::KeypadModifier)
    return QWidget::eventFilter(watched, event);
  switch (key->key()) {
    case Qt::Key_Space:
      TogglePlay();
      return true;
    case Qt::Key_Left:
      Step(-1);
      return true;
    case Qt::Key_Right:
      Step(1);
      return true;
    default:
      return QWidget::eventFilter(watched, event);
  }
}

}  // namespace tessera::ui
