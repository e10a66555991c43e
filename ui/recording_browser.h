#pragma once

#include <QComboBox>
#include <QLabel>
#include <QListWidget>
#include <QPushButton>
#include <QSlider>
#include <QTimer>
#include <QWidget>
#include <memory>
#include <vector>

#include "app/jobs/classify_job.h"
#include "ui/cloud_panel.h"
#include "ui/image_view.h"
#include "ui/project_session.h"

namespace tessera::ui {

// The recording browser (docs/studio.md): the project's recordings, a timeline over the chosen
// one's frames with play / pause (Space) and frame steps (Left / Right), and the frame's RGB and
// depth side by side with boxes labelled by person, a colour per track, and hands, and the 3D view
// of the frame's cloud. The pictures and the cloud are DrawFrame's (app/jobs/render_frame_job.h).
class RecordingBrowser : public QWidget {
  Q_OBJECT

 public:
  explicit RecordingBrowser(const ProjectSession& session, QWidget* parent = nullptr);

  // Re-reads the recordings, keeping the chosen one and its frame where they still exist.
  void Refresh();
  void ShowRecording(int64_t recording_id);
  void ShowFrame(int position);  // position on the timeline, 0-based
  void Step(int frames);
  void TogglePlay();

  bool playing() const { return timer_.isActive(); }
  int position() const { return timeline_->value(); }
  int frameCount() const { return static_cast<int>(frames_.size()); }
  int64_t recordingId() const { return recording_.id; }
  QListWidget* recordings() const { return list_; }
  QSlider* timeline() const { return timeline_; }
  // All detections, or those of one source: ground truth, the detector's, manual.
  QComboBox* sources() const { return sources_; }
  const QImage& rgbImage() const { return rgb_->image(); }
  const QImage& depthImage() const { return depth_->image(); }
  CloudPanel* cloud() const { return cloud_; }
  // Live classification (docs/studio.md): model files whose scores each person of the frames
  // shown gets; an empty list stops it. False, with the CLI's line, when a file is refused.
  bool LoadModels(const QStringList& files);
  QListWidget* scores() const { return scores_; }
  // The last frame's scores: per detection, one result per loaded model.
  const std::vector<std::vector<Classification>>& liveScores() const { return live_scores_; }
  const QString& lastError() const { return error_; }

 signals:
  void message(const QString& text);

 protected:
  bool eventFilter(QObject* watched, QEvent* event) override;

 private:
  const ProjectSession& session_;
  QListWidget* list_;
  QComboBox* sources_;
  ImageView* rgb_;
  ImageView* depth_;
  CloudPanel* cloud_;
  QPushButton* models_;
  QListWidget* scores_;
  std::unique_ptr<LiveClassifier> classifier_;
  std::vector<std::vector<Classification>> live_scores_;
  QSlider* timeline_;
  QLabel* where_;
  QTimer timer_;
  RecordingRow recording_;
  std::vector<FrameRow> frames_;
  QString error_;
  void ShowScores(const FramePictures& pictures);
  bool fit_camera_ = true;  // the next frame shown is a new recording's
};

}  // namespace tessera::ui
