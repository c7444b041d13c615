#include "core/trajectory/sampling.h"

#include <cmath>
#include <sstream>
#include <unordered_set>

#include "core/common/error.h"

namespace synergos::trajectory {

TrajectorySampler::TrajectorySampler(Trajectory trajectory, double rate_hz, const std::vector<std::string>& joints)
    : trajectory_(std::move(trajectory)), rate_(rate_hz) {
  if (!(std::isfinite(rate_hz) && rate_hz > 0.0)) {
    std::ostringstream os;
    os << "expected a finite rate > 0 Hz, got " << rate_hz;
    throw InvalidArgument("rate_hz", os.str());
  }
  const std::vector<std::string> all = trajectory_.joint_names();
  names_ = joints.empty() ? all : joints;
  std::unordered_set<std::string> seen;
  for (const std::string& name : names_) {
    if (!seen.insert(name).second) throw InvalidArgument("joints", "expected unique joint names, got '" + name + "' twice");
    Eigen::Index col = -1;
    for (std::size_t j = 0; j < all.size(); ++j) {
      if (all[j] == name) col = static_cast<Eigen::Index>(j);
    }
    if (col < 0) throw NotFound("joint '" + name + "' is not a joint of the trajectory");
    columns_.push_back(col);
  }
  // Grid points k / rate <= duration; the final point is added unless the last grid point is within
  // 1 ns of the end (then that grid point carries the final state).
  const double duration = trajectory_.duration();
  const double last_k = std::floor(duration * rate_ + 1e-9);
  grid_points_ = static_cast<std::size_t>(last_k) + 1;
  size_ = grid_points_;
  if (duration - last_k / rate_ > 1e-9) ++size_;
}

double TrajectorySampler::TimeAt(std::size_t index) const {
  if (size_ > grid_points_ && index + 1 == size_) return trajectory_.duration();
  return static_cast<double>(index) / rate_;
}

void TrajectorySampler::Fill(std::size_t index, TrajectoryPoint& point, std::size_t* hint) const {
  point.time = TimeAt(index);
  // The last point is the final state whether or not it lies on the grid.
  const double t = index + 1 == size_ ? trajectory_.duration() : point.time;
  trajectory_.Evaluate(t, q_, qd_, qdd_, hint);
  const Eigen::Index m = static_cast<Eigen::Index>(columns_.size());
  point.position.resize(m);
  point.velocity.resize(m);
  point.acceleration.resize(m);
  for (Eigen::Index i = 0; i < m; ++i) {
    point.position[i] = q_[columns_[static_cast<std::size_t>(i)]];
    point.velocity[i] = qd_[columns_[static_cast<std::size_t>(i)]];
    point.acceleration[i] = qdd_[columns_[static_cast<std::size_t>(i)]];
  }
}

TrajectoryPoint TrajectorySampler::PointAt(std::size_t index) const {
  if (index >= size_) {
    throw InvalidArgument("index", "expected a point index below " + std::to_string(size_) + ", got " +
                                       std::to_string(index));
  }
  TrajectoryPoint p;
  std::size_t hint = 0;
  Fill(index, p, &hint);
  return p;
}

std::size_t TrajectorySampler::NextBatch(std::size_t max_points, std::vector<TrajectoryPoint>& out) {
  std::size_t added = 0;
  while (added < max_points && next_ < size_) {
    out.emplace_back();
    Fill(next_, out.back(), &hint_);
    ++next_;
    ++added;
  }
  return added;
}

void TrajectorySampler::Seek(std::size_t index) {
  next_ = index < size_ ? index : size_;
  hint_ = 0;
}

SampledTrajectory Sample(const Trajectory& trajectory, double rate_hz, const std::vector<std::string>& joints) {
  TrajectorySampler sampler(trajectory, rate_hz, joints);
  SampledTrajectory out;
  out.joint_names = sampler.joint_names();
  out.points.reserve(sampler.size());
  sampler.NextBatch(sampler.size(), out.points);
  return out;
}

}  // namespace synergos::trajectory
