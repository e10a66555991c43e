#pragma once

#include <QImage>
#include <QString>
#include <QWidget>
#include <opencv2/core/mat.hpp>

namespace tessera::ui {

// A copy of a CV_8UC3 R, G, B image (what the jobs draw); null for an empty one.
QImage ToQImage(const cv::Mat& rgb);

// An image drawn as large as the widget allows, keeping its aspect ratio, redrawn at every
// resize; `placeholder` is shown without an image.
class ImageView : public QWidget {
 public:
  explicit ImageView(QString placeholder, QWidget* parent = nullptr);
  void SetImage(QImage image);
  const QImage& image() const { return image_; }

 protected:
  void paintEvent(QPaintEvent* event) override;

 private:
  QImage image_;
  QString placeholder_;
};

}  // namespace tessera::ui
