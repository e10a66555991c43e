#pragma once

#include <QCheckBox>
#include <QComboBox>
#include <QLabel>
#include <QSpinBox>
#include <QStackedWidget>
#include <QWidget>
#include <optional>
#include <string>
#include <vector>

#include "app/jobs/render_frame_job.h"
#include "ui/cloud_view.h"

namespace tessera::ui {

// The 3D view with its controls (docs/studio.md, The 3D view): colour by RGB, height or person,
// the point size, the floor grid, and the person around whom the parent volume B is drawn. The
// chosen person is kept by track from frame to frame, so B follows them as the recording plays.
class CloudPanel : public QWidget {
  Q_OBJECT

 public:
  explicit CloudPanel(QWidget* parent = nullptr);

  // Shows a frame's cloud (DrawFrame's, with_cloud) and its detections; the camera is fitted
  // again when `fit` (a new recording), else kept. Without a cloud, `reason` is shown instead.
  void SetFrame(const std::optional<FrameCloud>& cloud, const std::vector<DetectionRow>& detections,
                bool fit, const QString& reason = {});
  // Shows one person's cloud in the crop frame with lines over it (a model's voxels), or `reason`
  // when the cloud is empty.
  void ShowCrop(const PointCloud& person, LineSet overlay, const QString& reason);
  void SetColouring(CloudColouring colouring);
  // The detection (an index into the last SetFrame's) to draw B around, or -1 for none.
  void SelectPerson(int detection);

  // The 3D view; null where the platform has no OpenGL (CloudView::Available).
  CloudView* view() const { return view_; }
  // The cloud last given, shown or not.
  const std::optional<FrameCloud>& cloud() const { return cloud_; }
  int selectedPerson() const { return person_->currentIndex() - 1; }
  const LineSet& overlay() const { return overlay_; }
  QComboBox* colourings() const { return colouring_; }
  QComboBox* persons() const { return person_; }
  QSpinBox* pointSize() const { return point_size_; }
  QCheckBox* grid() const { return grid_; }
  CloudColouring colouring() const;
  bool showsCloud() const;  // the view, not a reason, is shown

 private:
  void Recolour();
  void DrawSelection();

  CloudView* view_;
  QLabel* reason_;
  QStackedWidget* stack_;
  QComboBox* colouring_;
  QComboBox* person_;
  QSpinBox* point_size_;
  QCheckBox* grid_;
  std::optional<FrameCloud> cloud_;
  std::vector<DetectionRow> detections_;
  std::string selected_track_;  // kept across frames
  LineSet overlay_;             // ShowCrop's lines, drawn in place of B
};

}  // namespace tessera::ui
