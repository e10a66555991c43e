#pragma once

#include <QOpenGLBuffer>
#include <QOpenGLFunctions>
#include <QOpenGLShaderProgram>
#include <QOpenGLWidget>
#include <QPoint>
#include <memory>
#include <vector>

#include "core/render/cloud_scene.h"

namespace tessera::ui {

// The Studio's 3D view (docs/studio.md, The 3D view): a cloud's points and a set of lines (the
// floor grid, the parent volume B) drawn with OpenGL from an orbit camera. What is drawn, and
// from where, is worked out by core/render/cloud_scene.h; this widget uploads it and turns the
// mouse and keys into camera moves.
//
// Mouse: left drag orbits, right or middle drag (or Shift + left) pans, the wheel zooms.
// Keys: + / - zoom, [ / ] point size, C the next colouring, G the floor grid, Home the fitted view.
class CloudView : public QOpenGLWidget, protected QOpenGLFunctions {
  Q_OBJECT

 public:
  explicit CloudView(QWidget* parent = nullptr);
  ~CloudView() override;
  // Whether this platform can show the view; the owner shows something else where it cannot.
  static bool Available();

  // The points with their colours (3 bytes each); the camera is fitted to them when `fit`.
  void SetPoints(PointCloud points, bool fit);
  void SetPointColours(std::vector<uint8_t> rgb);
  // Lines drawn over the points: the floor grid and the selection's box, each may be empty.
  void SetGrid(LineSet grid);
  void SetSelection(LineSet box);

  void SetPointSize(int pixels);  // 1 to 8
  void SetGridVisible(bool visible);
  void SetCamera(const OrbitCamera& camera);
  void ResetCamera();

  const OrbitCamera& camera() const { return camera_; }
  int pointSize() const { return point_size_; }
  bool gridVisible() const { return grid_visible_; }
  size_t pointCount() const { return points_.size(); }
  size_t selectionSegments() const { return selection_.segments(); }
  // Whether OpenGL is working here (false on the offscreen platform, which has none).
  bool hasContext() const { return program_ != nullptr; }

 signals:
  void colouringStepRequested();  // the C key: the owner chooses the next colouring
  void pointSizeChanged(int pixels);
  void gridVisibleChanged(bool visible);

 protected:
  void initializeGL() override;
  void paintGL() override;
  void mousePressEvent(QMouseEvent* event) override;
  void mouseMoveEvent(QMouseEvent* event) override;
  void wheelEvent(QWheelEvent* event) override;
  void keyPressEvent(QKeyEvent* event) override;

 private:
  struct Buffers {
    QOpenGLBuffer xyz{QOpenGLBuffer::VertexBuffer};
    QOpenGLBuffer rgb{QOpenGLBuffer::VertexBuffer};
    int count = 0;
    bool dirty = true;
  };
  void Upload(Buffers& buffers, const std::vector<float>& xyz, const std::vector<uint8_t>& rgb,
              int count);
  void Draw(Buffers& buffers, GLenum mode);
  void ReleaseBuffers();

  PointCloud points_;
  std::vector<uint8_t> colours_;
  LineSet grid_, selection_;
  OrbitCamera camera_, fitted_;
  int point_size_ = 2;
  bool grid_visible_ = true;
  QPoint last_mouse_;

  std::unique_ptr<QOpenGLShaderProgram> program_;
  Buffers point_buffers_, grid_buffers_, selection_buffers_;
  int position_location_ = -1, colour_location_ = -1;
};

}  // namespace tessera::ui
