#include "ui/cloud_panel.h"

#include <QGuiApplication>
#include <QHBoxLayout>
#include <QVBoxLayout>

namespace tessera::ui {
namespace {

std::string TrackOf(const DetectionRow& d) { return d.track.empty() ? d.person_code : d.track; }

QString LabelOf(const DetectionRow& d) {
  return QString::fromStdString(d.person_code.empty() ? d.track : d.person_code);
}

}  // namespace

CloudPanel::CloudPanel(QWidget* parent)
    : QWidget(parent),
      view_(CloudView::Available() ? new CloudView(this) : nullptr),
      reason_(new QLabel(this)),
      stack_(new QStackedWidget(this)),
      colouring_(new QComboBox(this)),
      person_(new QComboBox(this)),
      point_size_(new QSpinBox(this)),
      grid_(new QCheckBox("Floor grid", this)) {
  reason_->setTextFormat(Qt::PlainText);
  colouring_->addItem("Colour: RGB", static_cast<int>(CloudColouring::kRgb));
  colouring_->addItem("Colour: height", static_cast<int>(CloudColouring::kHeight));
  colouring_->addItem("Colour: person", static_cast<int>(CloudColouring::kPerson));
  point_size_->setRange(1, 8);
  point_size_->setValue(2);
  point_size_->setPrefix("Points ");
  point_size_->setSuffix(" px");
  grid_->setChecked(true);
  person_->addItem("B around: nobody");
  // The keys stay with the browser's timeline and the view; the controls take the mouse.
  for (QWidget* w : std::initializer_list<QWidget*>{colouring_, person_, point_size_, grid_})
    w->setFocusPolicy(Qt::NoFocus);
  reason_->setAlignment(Qt::AlignCenter);
  reason_->setWordWrap(true);
  if (view_ != nullptr) stack_->addWidget(view_);
  stack_->addWidget(reason_);

  auto* controls = new QHBoxLayout;
  controls->addWidget(colouring_);
  controls->addWidget(point_size_);
  controls->addWidget(grid_);
  controls->addWidget(person_, 1);
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  layout->addLayout(controls);
  layout->addWidget(stack_, 1);

  connect(colouring_, &QComboBox::currentIndexChanged, this, [this] { Recolour(); });
  if (view_ != nullptr) {
    view_->SetPointSize(point_size_->value());
    connect(point_size_, &QSpinBox::valueChanged, view_, &CloudView::SetPointSize);
    connect(view_, &CloudView::pointSizeChanged, point_size_, &QSpinBox::setValue);
    connect(grid_, &QCheckBox::toggled, view_, &CloudView::SetGridVisible);
    connect(view_, &CloudView::gridVisibleChanged, grid_, &QCheckBox::setChecked);
    connect(view_, &CloudView::colouringStepRequested, this,
            [this] { colouring_->setCurrentIndex((colouring_->currentIndex() + 1) % 3); });
  }
  connect(person_, &QComboBox::activated, this, [this](int item) { SelectPerson(item - 1); });
}

CloudColouring CloudPanel::colouring() const {
  return static_cast<CloudColouring>(colouring_->currentData().toInt());
}

bool CloudPanel::showsCloud() const { return view_ != nullptr && stack_->currentWidget() == view_; }

void CloudPanel::SetColouring(CloudColouring colouring) {
  colouring_->setCurrentIndex(colouring_->findData(static_cast<int>(colouring)));
}

void CloudPanel::SetFrame(const std::optional<FrameCloud>& cloud,
                          const std::vector<DetectionRow>& detections, bool fit,
                          const QString& reason) {
  cloud_ = cloud;
  overlay_ = {};
  detections_ = detections;
  {
    const QSignalBlocker quiet(person_);
    person_->clear();
    person_->addItem("B around: nobody");
    int chosen = 0;
    for (size_t k = 0; k < detections_.size(); ++k) {
      person_->addItem("B around: " + LabelOf(detections_[k]));
      if (!selected_track_.empty() && TrackOf(detections_[k]) == selected_track_)
        chosen = static_cast<int>(k) + 1;
    }
    person_->setCurrentIndex(chosen);
  }
  if (!cloud_ || view_ == nullptr) {
    reason_->setText(view_ == nullptr
                         ? "The 3D view needs OpenGL, which the " +
                               QGuiApplication::platformName() + " platform does not have."
                     : reason.isEmpty() ? "no cloud for this frame"
                                        : reason);
    stack_->setCurrentWidget(reason_);
    return;
  }
  stack_->setCurrentWidget(view_);
  view_->SetGrid(cloud_->crop_frame ? FloorGrid(-1.0f, 1.0f, -1.0f, 1.0f, 0.5f)
                                    : FloorGridFor(cloud_->points));
  view_->SetPoints(cloud_->points, fit);
  Recolour();
  DrawSelection();
}

void CloudPanel::ShowCrop(const PointCloud& person, LineSet overlay, const QString& reason) {
  std::optional<FrameCloud> cloud;
  if (person.size() > 0) {
    cloud.emplace();
    cloud->points = FinitePoints(person);
    cloud->person.assign(cloud->points.size(), -1);
    cloud->crop_frame = true;
  }
  SetFrame(cloud, {}, true, reason);
  overlay_ = std::move(overlay);
  DrawSelection();
}

void CloudPanel::SelectPerson(int detection) {
  const bool valid = detection >= 0 && static_cast<size_t>(detection) < detections_.size();
  selected_track_ = valid ? TrackOf(detections_[static_cast<size_t>(detection)]) : std::string();
  const QSignalBlocker quiet(person_);
  person_->setCurrentIndex(valid ? detection + 1 : 0);
  DrawSelection();
}

void CloudPanel::Recolour() {
  if (!cloud_ || view_ == nullptr) return;
  view_->SetPointColours(
      PointColours(cloud_->points, colouring(), cloud_->person, cloud_->colours));
}

void CloudPanel::DrawSelection() {
  if (view_ == nullptr) return;
  if (overlay_.segments() > 0) {
    view_->SetSelection(overlay_);
    return;
  }
  const int item = person_->currentIndex() - 1;
  LineSet box;
  if (cloud_ && item >= 0 && static_cast<size_t>(item) < detections_.size()) {
    const auto k = static_cast<size_t>(item);
    const cv::Scalar colour =
        k < cloud_->colours.size() ? cloud_->colours[k] : cv::Scalar(255, 230, 0);
    box = ParentVolumeOf(detections_[k], *cloud_, colour).value_or(LineSet{});
  }
  view_->SetSelection(std::move(box));
}

}  // namespace tessera::ui
