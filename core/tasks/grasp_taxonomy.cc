#include "core/tasks/grasp_taxonomy.h"

namespace synergos::tasks {

const std::vector<GraspTypeInfo>& GraspTypes() {
  // Family 1: two- and three-digit precision grasps of small objects.
  // Family 2: multi-finger precision grasps (prismatic and circular).
  // Family 3: power wraps (prismatic and circular).
  // Family 4: thumb-adducted power and lateral grasps.
  static const std::vector<GraspTypeInfo> kTypes = {
      {"large_diameter", "Large Diameter", 1, 3},
      {"small_diameter", "Small Diameter", 2, 3},
      {"medium_wrap", "Medium Wrap", 3, 3},
      {"adducted_thumb", "Adducted Thumb", 4, 4},
      {"light_tool", "Light Tool", 5, 4},
      {"thumb_4_finger", "Thumb-4 Finger", 6, 2},
      {"thumb_3_finger", "Thumb-3 Finger", 7, 2},
      {"thumb_2_finger", "Thumb-2 Finger", 8, 1},
      {"thumb_index_finger", "Thumb-Index Finger", 9, 1},
      {"power_disk", "Power Disk", 10, 3},
      {"power_sphere", "Power Sphere", 11, 3},
      {"precision_disk", "Precision Disk", 12, 2},
      {"precision_sphere", "Precision Sphere", 13, 2},
      {"tripod", "Tripod", 14, 1},
      {"lateral_pinch", "Lateral Pinch", 16, 4},
  };
  return kTypes;
}

const GraspTypeInfo* FindGraspType(const std::string& name) {
  for (const GraspTypeInfo& t : GraspTypes()) {
    if (name == t.name) return &t;
  }
  return nullptr;
}

}  // namespace synergos::tasks
