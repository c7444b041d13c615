#pragma once
// The 15 force-closure grasp types of thesis Fig 5.5 (Section 5.2.1): Cutkosky's (1989) taxonomy
// without the non-prehensile Platform grasp, grouped into the four grasp families of Dai et al.
// (2013). The thesis text names the types of one family each only for Fig 5.10 (Thumb-2 Finger,
// Thumb-3 Finger, Medium Wrap, Lateral Pinch, "each one from a different grasp family"); the rest
// of the family assignment is an assumption, documented in docs/tasks.md.

#include <string>
#include <vector>

namespace synergos::tasks {

struct GraspTypeInfo {
  const char* name;          ///< snake_case identifier used in task files ("medium_wrap")
  const char* display_name;  ///< Cutkosky's name ("Medium Wrap")
  int cutkosky_number;       ///< the grasp's number in Cutkosky (1989), 1..16 (15 = Platform, absent)
  int family;                ///< grasp family 1..4 (thesis Fig 5.5, after Dai et al. 2013)
};

/// The 15 grasp types, in Cutkosky's order.
const std::vector<GraspTypeInfo>& GraspTypes();

/// nullptr when `name` is not one of the 15.
const GraspTypeInfo* FindGraspType(const std::string& name);

/// The number of grasp families (4).
inline constexpr int kGraspFamilyCount = 4;

}  // namespace synergos::tasks
