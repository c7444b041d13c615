#pragma once
// A synergy model: what is learned for one task and one planning group (bases, box, trees, phase
// splits) and where it comes from (DESIGN.md, "Models are data"). Files: storage.h and
// docs/model-format.md. No wall-clock time is kept: the same inputs give the same model and bytes.

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "core/synergy/basis.h"
#include "core/synergy/box.h"
#include "core/synergy/phase.h"
#include "core/synergy/sector_tree.h"
#include "core/synergy/synergy_tree.h"

namespace synergos::synergy {

/// Version of the model file format and of the model's contents, written in the file header.
inline constexpr std::uint32_t kModelFormatVersion = 1;

/// A source recording: its name and the SHA-256 of its bytes (64 lower-case hex digits).
struct RecordingRef {
  std::string name;
  std::string sha256;
  bool operator==(const RecordingRef& o) const { return name == o.name && sha256 == o.sha256; }
};

/// Where a model comes from.
struct ModelProvenance {
  std::string robot_name;                ///< robot description name
  std::string group_name;                ///< planning group
  std::vector<std::string> joint_names;  ///< the group's coordinates, in model order (n)
  std::string robot_description_sha256;  ///< SHA-256 of the robot description (64 hex digits)
  std::vector<RecordingRef> recordings;  ///< demonstrations used, in learning order
  double alpha = 0.05;                   ///< box mass parameter (Eq 3.2), in (0, 1)
  double beta = 0.05;                    ///< variance parameter for k (Section 3.1.3), in [0, 1)
  int finite_difference_order = 2;       ///< m of Eq 3.1: even >= 2, or 0 when no velocity was used
  std::map<std::string, std::string> mapping_parameters;  ///< mapping (Eq 3.11) settings, as text
};

/// Zero-order synergies and the box parameters; B_k is Box() (λ and k follow from basis + params).
struct ZeroOrderSynergies {
  SynergyBasis basis;
  SynergyBoxParams box_params;
  SynergyBox Box() const { return SynergyBox(basis, box_params); }
};

/// One model per task and planning group; each learned part is optional.
struct SynergyModel {
  std::uint32_t format_version = kModelFormatVersion;
  std::string task;
  ModelProvenance provenance;
  std::optional<ZeroOrderSynergies> zero_order;  ///< Section 3.1.1 / 3.1.3, over joint_names
  std::optional<SynergyBasis> first_order;       ///< Section 3.1.2, over joint_names
  std::optional<SynergyTree> synergy_tree;       ///< Section 4.4.1, over joint_names
  std::optional<SectorTree> sector_tree;         ///< Section 5.1.2, over the upper-body coordinates
  std::vector<PhaseSplit> phase_splits;          ///< Section 5.2.2, one per demonstration
};

/// Checks the model's internal consistency: format version, non-empty unique joint names, hashes of
/// 64 lower-case hex digits (the robot's may be empty), α and β in range and equal to the zero-order
/// box parameters, a valid finite-difference order, bases of dimension joint_names.size() (the
/// sector tree's of at most that), finite values, phase splits inside their demonstrations.
/// @throws InvalidArgument naming `field` + the offending part.
void ValidateModel(const SynergyModel& model, const std::string& field = "model");

}  // namespace synergos::synergy
