#include "core/tracking/track_linker.h"

#include <Eigen/Dense>
#include <opencv2/video/tracking.hpp>
#include <utility>

#include "core/tracking/hungarian.h"

namespace tessera::tracking {
namespace {

constexpr double kForbidden = 1e9;

class Track {
 public:
  Track(const Eigen::Vector2d& p, double t, const TrackerOptions& o) : filter_(4, 2, 0, CV_64F) {
    cv::setIdentity(filter_.measurementMatrix);
    filter_.statePost = (cv::Mat_<double>(4, 1) << p.x(), p.y(), 0.0, 0.0);
    const double m2 = o.measurement_sigma * o.measurement_sigma;
    const double v2 = o.initial_speed_sigma * o.initial_speed_sigma;
    filter_.errorCovPost =
        (cv::Mat_<double>(4, 4) << m2, 0, 0, 0, 0, m2, 0, 0, 0, 0, v2, 0, 0, 0, 0, v2);
    cv::setIdentity(filter_.measurementNoiseCov, cv::Scalar(m2));
    time_ = last_time_ = t;
  }

  // The prediction to time t: F and Q of constant velocity with white acceleration.
  void Predict(double t, const TrackerOptions& o) {
    const double dt = std::max(0.0, t - time_);
    time_ = t;
    filter_.transitionMatrix =
        (cv::Mat_<double>(4, 4) << 1, 0, dt, 0, 0, 1, 0, dt, 0, 0, 1, 0, 0, 0, 0, 1);
    const double q = o.acceleration_sigma * o.acceleration_sigma;
    const double a = q * dt * dt * dt * dt / 4.0, b = q * dt * dt * dt / 2.0, c = q * dt * dt;
    filter_.processNoiseCov =
        (cv::Mat_<double>(4, 4) << a, 0, b, 0, 0, a, 0, b, b, 0, c, 0, 0, b, 0, c);
    filter_.predict();
  }

  // Mahalanobis d^2 of a detection against the prediction, and the plain distance.
  std::pair<double, double> Distance(const Eigen::Vector2d& p) const {
    const cv::Mat& x = filter_.statePre;
    const Eigen::Vector2d innovation(p.x() - x.at<double>(0), p.y() - x.at<double>(1));
    const cv::Mat& pc = filter_.errorCovPre;
    const double r = filter_.measurementNoiseCov.at<double>(0, 0);
    Eigen::Matrix2d s;
    s << pc.at<double>(0, 0) + r, pc.at<double>(0, 1), pc.at<double>(1, 0), pc.at<double>(1, 1) + r;
    return {innovation.dot(s.inverse() * innovation), innovation.norm()};
  }

  void Correct(const Eigen::Vector2d& p, double t) {
    filter_.correct((cv::Mat_<double>(2, 1) << p.x(), p.y()));
    last_time_ = t;
    missed_ = 0;
    ++hits_;
  }
  // Without a detection the prediction stands.
  void Miss() {
    filter_.statePre.copyTo(filter_.statePost);
    filter_.errorCovPre.copyTo(filter_.errorCovPost);
    ++missed_;
  }

  int hits_ = 1;
  int age_ = 1;  // frames since birth, including the birth frame
  int missed_ = 0;
  int index_ = -1;  // confirmed track number, -1 while tentative
  double time_ = 0.0;
  double last_time_ = 0.0;
  std::vector<std::pair<size_t, size_t>> members_;  // (frame, detection) while tentative

 private:
  cv::KalmanFilter filter_;
};

}  // namespace

TrackingResult LinkTracks(const std::vector<FrameDetections>& frames, const TrackerOptions& o) {
  TrackingResult result;
  result.track_of.resize(frames.size());
  std::vector<Track> live;
  for (size_t f = 0; f < frames.size(); ++f) {
    const FrameDetections& frame = frames[f];
    result.track_of[f].assign(frame.positions.size(), -1);
    for (Track& t : live) t.Predict(frame.timestamp, o);
    const int rows = static_cast<int>(live.size());
    const int cols = static_cast<int>(frame.positions.size());
    std::vector<double> cost(static_cast<size_t>(rows) * static_cast<size_t>(cols), kForbidden);
    for (int i = 0; i < rows; ++i) {
      for (int j = 0; j < cols; ++j) {
        const auto [d2, d] =
            live[static_cast<size_t>(i)].Distance(frame.positions[static_cast<size_t>(j)]);
        if (d2 <= o.gate && d <= o.max_jump)
          cost[static_cast<size_t>(i) * static_cast<size_t>(cols) + static_cast<size_t>(j)] = d2;
      }
    }
    const std::vector<int> match = SolveAssignment(cost, rows, cols);
    std::vector<bool> taken(frame.positions.size(), false);
    for (int i = 0; i < rows; ++i) {
      Track& t = live[static_cast<size_t>(i)];
      ++t.age_;
      const int j = match[static_cast<size_t>(i)];
      if (j < 0 ||
          cost[static_cast<size_t>(i) * static_cast<size_t>(cols) + static_cast<size_t>(j)] >=
              kForbidden) {
        t.Miss();
        continue;
      }
      taken[static_cast<size_t>(j)] = true;
      t.Correct(frame.positions[static_cast<size_t>(j)], frame.timestamp);
      if (t.index_ >= 0) {
        result.track_of[f][static_cast<size_t>(j)] = t.index_;
      } else {
        t.members_.emplace_back(f, static_cast<size_t>(j));
        if (t.hits_ >= o.confirm_hits) {
          t.index_ = result.tracks++;
          for (const auto& [mf, md] : t.members_) result.track_of[mf][md] = t.index_;
          t.members_.clear();
        }
      }
    }
    // Tentative tracks past their window and confirmed ones lost for too long end here.
    std::erase_if(live, [&](const Track& t) {
      if (t.index_ < 0) return t.age_ >= o.confirm_frames;
      return t.missed_ > o.max_missed || frame.timestamp - t.last_time_ > o.max_missed_s;
    });
    for (size_t j = 0; j < frame.positions.size(); ++j) {
      if (taken[j]) continue;
      Track t(frame.positions[j], frame.timestamp, o);
      t.members_.emplace_back(f, j);
      if (o.confirm_hits <= 1) {
        t.index_ = result.tracks++;
        result.track_of[f][j] = t.index_;
        t.members_.clear();
      }
      live.push_back(std::move(t));
    }
  }
  return result;
}

}  // namespace tessera::tracking
