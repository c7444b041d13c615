#include "core/demo/generator_grasp.h"

#include <algorithm>
#include <cmath>

#include "core/common/error.h"
#include "core/demo/human_model.h"

namespace synergos::demo {

namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

// A posture in degrees: thumb CMC abduction, CMC opposition, MCP, IP; per finger (index, middle,
// ring, little) MCP, PIP, DIP flexion; and the spread s: abductions index +s, middle 0,
// ring -0.8 s, little -1.5 s (positive = radial).
struct Posture {
  double thumb[4];
  double finger[4][3];
  double spread;
};

Eigen::VectorXd ToAngles(const Posture& p) {
  Eigen::VectorXd q(20);
  for (int i = 0; i < 4; ++i) q[i] = p.thumb[i] * kDeg;
  const double abd[4] = {1.0, 0.0, -0.8, -1.5};
  for (int f = 0; f < 4; ++f) {
    q[4 + 4 * f] = abd[f] * p.spread * kDeg;
    for (int j = 0; j < 3; ++j) q[5 + 4 * f + j] = p.finger[f][j] * kDeg;
  }
  return q;
}

Posture Uniform(const double thumb[4], const double f[3], double spread) {
  Posture p{};
  for (int i = 0; i < 4; ++i) p.thumb[i] = thumb[i];
  for (int k = 0; k < 4; ++k)
    for (int j = 0; j < 3; ++j) p.finger[k][j] = f[j];
  p.spread = spread;
  return p;
}

// Fingers [first, 4) take `rest` (flexed out of the way), the others `active`.
Posture Split(const double thumb[4], const double active[3], const double rest[3], int first_resting, double spread) {
  Posture p = Uniform(thumb, active, spread);
  for (int k = first_resting; k < 4; ++k)
    for (int j = 0; j < 3; ++j) p.finger[k][j] = rest[j];
  return p;
}

struct Template {
  const char* type;
  Posture posture;
};

const std::vector<Template>& Templates() {
  static const std::vector<Template> kTemplates = [] {
    std::vector<Template> t;
    auto add = [&](const char* name, Posture p) { t.push_back({name, p}); };
    const double curled[3] = {60, 70, 40};
    {  // Family 3: power wraps, all fingers around the object, thumb opposed.
      const double th[4] = {50, 40, 15, 15}, f[3] = {35, 40, 25};
      add("large_diameter", Uniform(th, f, 5));
    }
    {
      const double th[4] = {40, 60, 30, 30}, f[3] = {60, 75, 45};
      add("small_diameter", Uniform(th, f, 2));
    }
    {
      const double th[4] = {45, 50, 25, 20}, f[3] = {45, 60, 35};
      add("medium_wrap", Uniform(th, f, 3));
    }
    {
      const double th[4] = {65, 45, 15, 15}, f[3] = {40, 45, 30};
      add("power_disk", Uniform(th, f, 15));
    }
    {
      const double th[4] = {55, 50, 20, 20}, f[3] = {40, 50, 35};
      add("power_sphere", Uniform(th, f, 12));
    }
    {  // Family 4: thumb adducted against the side of the index.
      const double th[4] = {5, 10, 10, 10};
      add("adducted_thumb", Uniform(th, curled, 0));
    }
    {
      const double th[4] = {10, 20, 20, 25}, idx[3] = {40, 45, 30};
      add("light_tool", Split(th, idx, curled, 1, 2));
    }
    {
      const double th[4] = {10, 5, 25, 30}, idx[3] = {55, 70, 45}, rest[3] = {75, 85, 50};
      add("lateral_pinch", Split(th, idx, rest, 1, 2));
    }
    {  // Family 2: multi-finger precision, fingertips on the object.
      const double th[4] = {50, 55, 15, 10}, f[3] = {40, 25, 10};
      add("thumb_4_finger", Uniform(th, f, 5));
      add("thumb_3_finger", Split(th, f, curled, 3, 5));
    }
    {
      const double th[4] = {70, 45, 10, 10}, f[3] = {30, 25, 15};
      add("precision_disk", Uniform(th, f, 18));
    }
    {
      const double th[4] = {60, 50, 15, 15}, f[3] = {35, 35, 20};
      add("precision_sphere", Uniform(th, f, 12));
    }
    {  // Family 1: two- and three-digit precision.
      const double th[4] = {45, 60, 20, 15}, f[3] = {45, 35, 15}, rest[3] = {65, 75, 45};
      add("thumb_2_finger", Split(th, f, rest, 2, 4));
    }
    {
      const double th[4] = {40, 65, 20, 20}, f[3] = {45, 40, 20};
      add("thumb_index_finger", Split(th, f, curled, 1, 4));
    }
    {
      const double th[4] = {45, 65, 20, 20}, f[3] = {50, 45, 25}, rest[3] = {70, 80, 45};
      add("tripod", Split(th, f, rest, 2, 6));
    }
    return t;
  }();
  return kTemplates;
}

}  // namespace

Eigen::VectorXd GraspPostureTemplate(const std::string& grasp_type) {
  for (const Template& t : Templates()) {
    if (grasp_type == t.type) return ToAngles(t.posture);
  }
  throw NotFound("no hand posture template for grasp type '" + grasp_type + "'");
}

Eigen::VectorXd RelaxedHandPosture() {
  const double th[4] = {25, 15, 10, 10}, f[3] = {20, 30, 20};
  return ToAngles(Uniform(th, f, 5));
}

Eigen::VectorXd OpenHandPosture() {
  const double th[4] = {55, 20, 0, 0}, f[3] = {-5, 5, 5};
  return ToAngles(Uniform(th, f, 15));
}

Eigen::VectorXd ClampHandPosture(const Eigen::VectorXd& q) {
  Eigen::VectorXd out = q;
  const double thumb_lo[4] = {0, 0, -10, -15}, thumb_hi[4] = {90, 90, 80, 90};
  for (int i = 0; i < 4; ++i) out[i] = std::clamp(out[i], thumb_lo[i] * kDeg, thumb_hi[i] * kDeg);
  const double lo[4] = {-30, -30, -5, -10}, hi[4] = {30, 95, 110, 90};  // abduction, MCP, PIP, DIP
  for (int f = 0; f < 4; ++f) {
    for (int j = 0; j < 4; ++j) out[4 + 4 * f + j] = std::clamp(out[4 + 4 * f + j], lo[j] * kDeg, hi[j] * kDeg);
  }
  return out;
}

void AppendGraspKeys(std::vector<JointKey>& keys, const std::string& grasp_type, double t_start, double t_end,
                     double open_fraction, tasks::TaskRng& rng, const HandNoise& noise) {
  const Eigen::VectorXd closed_template = GraspPostureTemplate(grasp_type);
  const Eigen::VectorXd before = keys.empty() ? RelaxedHandPosture() : keys.back().q;
  if (keys.empty() || keys.back().t < t_start) keys.push_back({t_start, before});
  const double aperture = rng.Uniform(0.8, 1.1);
  Eigen::VectorXd open = RelaxedHandPosture() + aperture * (OpenHandPosture() - RelaxedHandPosture());
  for (Eigen::Index i = 0; i < open.size(); ++i) open[i] += noise.open_sigma_rad * rng.Normal();
  Eigen::VectorXd closed = closed_template;
  for (Eigen::Index i = 0; i < closed.size(); ++i) closed[i] += noise.template_sigma_rad * rng.Normal();
  keys.push_back({t_start + open_fraction * (t_end - t_start), ClampHandPosture(open)});
  keys.push_back({t_end, ClampHandPosture(closed)});
}

}  // namespace synergos::demo
