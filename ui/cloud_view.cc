#include "ui/cloud_view.h"

#include <QGuiApplication>
#include <QKeyEvent>
#include <QMatrix4x4>
#include <QMouseEvent>
#include <QOpenGLContext>
#include <QWheelEvent>
#include <algorithm>

namespace tessera::ui {
namespace {

// GLSL without a #version: Qt adapts it to desktop OpenGL 2 and to OpenGL ES 2 alike.
const char* const kVertexShader = R"(
attribute vec3 position;
attribute vec3 colour;
uniform mat4 view_projection;
uniform float point_size;
varying vec3 v_colour;
void main() {
  gl_Position = view_projection * vec4(position, 1.0);
  gl_PointSize = point_size;
  v_colour = colour;
}
)";
const char* const kFragmentShader = R"(
varying vec3 v_colour;
void main() { gl_FragColor = vec4(v_colour, 1.0); }
)";

// GL_PROGRAM_POINT_SIZE (GL_VERTEX_PROGRAM_POINT_SIZE in the compatibility profile): lets the
// vertex shader set the point size. Not in Qt's OpenGL ES 2 headers.
constexpr GLenum kProgramPointSize = 0x8642;

}  // namespace

bool CloudView::Available() {
  // Qt's offscreen platform has no OpenGL, and a QOpenGLWidget anywhere in a window makes that
  // window's flush crash there (docs/studio.md, The 3D view); elsewhere, a context must be made.
  static const bool available = [] {
    if (QGuiApplication::platformName() == "offscreen") return false;
    QOpenGLContext probe;
    return probe.create();
  }();
  return available;
}

CloudView::CloudView(QWidget* parent) : QOpenGLWidget(parent) {
  setFocusPolicy(Qt::StrongFocus);
  setMinimumSize(160, 120);
}

CloudView::~CloudView() {
  // The context outlives this class's members while QOpenGLWidget's destructor runs: its
  // aboutToBeDestroyed must not reach them.
  if (context() != nullptr) disconnect(context(), nullptr, this, nullptr);
  if (program_ == nullptr) return;
  makeCurrent();
  ReleaseBuffers();
  program_.reset();
  doneCurrent();
}

void CloudView::ReleaseBuffers() {
  for (Buffers* b : {&point_buffers_, &grid_buffers_, &selection_buffers_}) {
    b->xyz.destroy();
    b->rgb.destroy();
  }
}

void CloudView::SetPoints(PointCloud points, bool fit) {
  points_ = std::move(points);
  if (fit) {
    fitted_ = FitCamera(points_);
    camera_ = fitted_;
  }
  point_buffers_.dirty = true;
  update();
}

void CloudView::SetPointColours(std::vector<uint8_t> rgb) {
  colours_ = std::move(rgb);
  point_buffers_.dirty = true;
  update();
}

void CloudView::SetGrid(LineSet grid) {
  grid_ = std::move(grid);
  grid_buffers_.dirty = true;
  update();
}

void CloudView::SetSelection(LineSet box) {
  selection_ = std::move(box);
  selection_buffers_.dirty = true;
  update();
}

void CloudView::SetPointSize(int pixels) {
  const int size = std::clamp(pixels, 1, 8);
  if (size == point_size_) return;
  point_size_ = size;
  emit pointSizeChanged(size);
  update();
}

void CloudView::SetGridVisible(bool visible) {
  if (visible == grid_visible_) return;
  grid_visible_ = visible;
  emit gridVisibleChanged(visible);
  update();
}

void CloudView::SetCamera(const OrbitCamera& camera) {
  camera_ = camera;
  update();
}

void CloudView::ResetCamera() { SetCamera(fitted_); }

void CloudView::initializeGL() {
  initializeOpenGLFunctions();
  auto program = std::make_unique<QOpenGLShaderProgram>();
  if (!program->addShaderFromSourceCode(QOpenGLShader::Vertex, kVertexShader) ||
      !program->addShaderFromSourceCode(QOpenGLShader::Fragment, kFragmentShader) ||
      !program->link()) {
    qWarning("3D view: the shaders did not build: %s", qPrintable(program->log()));
    return;
  }
  position_location_ = program->attributeLocation("position");
  colour_location_ = program->attributeLocation("colour");
  program_ = std::move(program);
  for (Buffers* b : {&point_buffers_, &grid_buffers_, &selection_buffers_}) {
    b->xyz.create();
    b->rgb.create();
    b->dirty = true;
  }
  // The context is remade when the widget moves to another window: upload everything again.
  connect(context(), &QOpenGLContext::aboutToBeDestroyed, this, [this] {
    makeCurrent();
    ReleaseBuffers();
    program_.reset();
    doneCurrent();
  });
}

void CloudView::Upload(Buffers& buffers, const std::vector<float>& xyz,
                       const std::vector<uint8_t>& rgb, int count) {
  // Colours that do not match the points (not yet given) are left out rather than read past.
  buffers.count = rgb.size() == xyz.size() ? count : 0;
  buffers.xyz.bind();
  buffers.xyz.allocate(xyz.data(), static_cast<int>(xyz.size() * sizeof(float)));
  buffers.rgb.bind();
  buffers.rgb.allocate(rgb.data(), static_cast<int>(rgb.size()));
  buffers.rgb.release();
  buffers.dirty = false;
}

void CloudView::Draw(Buffers& buffers, GLenum mode) {
  if (buffers.count == 0) return;
  buffers.xyz.bind();
  program_->enableAttributeArray(position_location_);
  glVertexAttribPointer(static_cast<GLuint>(position_location_), 3, GL_FLOAT, GL_FALSE, 0, nullptr);
  buffers.rgb.bind();
  program_->enableAttributeArray(colour_location_);
  glVertexAttribPointer(static_cast<GLuint>(colour_location_), 3, GL_UNSIGNED_BYTE, GL_TRUE, 0,
                        nullptr);
  glDrawArrays(mode, 0, buffers.count);
  buffers.rgb.release();
}

void CloudView::paintGL() {
  glClearColor(0.08f, 0.08f, 0.1f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  if (program_ == nullptr) return;
  glEnable(GL_DEPTH_TEST);
  glEnable(kProgramPointSize);
  if (point_buffers_.dirty)
    Upload(point_buffers_, points_.xyz, colours_, static_cast<int>(points_.size()));
  if (grid_buffers_.dirty)
    Upload(grid_buffers_, grid_.xyz, grid_.rgb, static_cast<int>(2 * grid_.segments()));
  if (selection_buffers_.dirty)
    Upload(selection_buffers_, selection_.xyz, selection_.rgb,
           static_cast<int>(2 * selection_.segments()));

  const float aspect = static_cast<float>(width()) / static_cast<float>(std::max(1, height()));
  const Eigen::Matrix4f view_projection = camera_.Projection(aspect) * camera_.View();
  program_->bind();
  // Eigen is column-major like OpenGL; QMatrix4x4's constructor takes rows, hence the transpose.
  const Eigen::Matrix4f rows = view_projection.transpose();
  program_->setUniformValue("view_projection", QMatrix4x4(rows.data()));
  program_->setUniformValue("point_size", static_cast<GLfloat>(point_size_ * devicePixelRatio()));
  Draw(point_buffers_, GL_POINTS);
  program_->setUniformValue("point_size", 1.0f);
  if (grid_visible_) Draw(grid_buffers_, GL_LINES);
  glDisable(GL_DEPTH_TEST);  // the selection's box shows through the points it surrounds
  Draw(selection_buffers_, GL_LINES);
  program_->disableAttributeArray(position_location_);
  program_->disableAttributeArray(colour_location_);
  program_->release();
}

void CloudView::mousePressEvent(QMouseEvent* event) {
  last_mouse_ = event->position().toPoint();
  setFocus(Qt::MouseFocusReason);
}

void CloudView::mouseMoveEvent(QMouseEvent* event) {
  const QPoint at = event->position().toPoint();
  const QPoint delta = at - last_mouse_;
  last_mouse_ = at;
  const bool pan =
      (event->buttons() & (Qt::RightButton | Qt::MiddleButton)) ||
      ((event->buttons() & Qt::LeftButton) && (event->modifiers() & Qt::ShiftModifier));
  if (pan) {
    camera_.Pan(static_cast<float>(delta.x()), static_cast<float>(delta.y()), height());
  } else if (event->buttons() & Qt::LeftButton) {
    camera_.Orbit(static_cast<float>(delta.x()), static_cast<float>(delta.y()));
  } else {
    return;
  }
  update();
}

void CloudView::wheelEvent(QWheelEvent* event) {
  camera_.Zoom(static_cast<float>(event->angleDelta().y()) / 120.0f);  // 120 = one notch
  update();
}

void CloudView::keyPressEvent(QKeyEvent* event) {
  switch (event->key()) {
    case Qt::Key_Plus:
    case Qt::Key_Equal:
      camera_.Zoom(1.0f);
      break;
    case Qt::Key_Minus:
      camera_.Zoom(-1.0f);
      break;
    case Qt::Key_BracketLeft:
      SetPointSize(point_size_ - 1);
      return;
    case Qt::Key_BracketRight:
      SetPointSize(point_size_ + 1);
      return;
    case Qt::Key_C:
      emit colouringStepRequested();
      return;
    case Qt::Key_G:
      SetGridVisible(!grid_visible_);
      return;
    case Qt::Key_Home:
      ResetCamera();
      return;
    default:
      QOpenGLWidget::keyPressEvent(event);  // Space, Left, Right: the browser's
      return;
  }
  update();
}

}  // namespace tessera::ui
