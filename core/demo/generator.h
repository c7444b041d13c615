#pragma once
// The demonstration generator (docs/generated-demonstrations.md). There are no public recordings
// of the thesis's own tasks (Assembly, Pouring, Box, Free-movement, Bottle: Section 4.1), of the
// approach to a table (Section 5.1.1) or of glove-measured grasps (Section 5.2.1), so the project
// generates them: a parametric human upper body (core/demo/human_model.h) moves its wrists along
// minimum-jerk paths between task-defined poses (core/tasks), the elbows follow from 2-link IK
// with a human-like swivel angle, and the hands open and close through per-type posture
// templates. Every output is a canonical Recording (core/demo/recording.h), deterministic for a
// seed, and labelled: source "generated:<task>:<subject>:<rep>", notes containing "generated".

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "core/demo/generator_grasp.h"
#include "core/demo/human_model.h"
#include "core/demo/recording.h"
#include "core/tasks/task.h"

namespace synergos::demo {

struct GeneratorParams {
  /// Base seed; each recording's generator is seeded from (seed, task, subject, repetition), so a
  /// recording does not depend on which others are generated. Any value.
  std::uint64_t seed = 1;
  /// Repetitions per subject for the table tasks (thesis: 10 x 3 operators), >= 1. Default 10.
  int repetitions = 10;
  /// The demonstrators. Default StandardSubjects() (3).
  std::vector<Subject> subjects = StandardSubjects();
  /// Frame rate of the arm tasks and the approach (Hz), in [10, 1000]. Default 100.
  double rate_hz = 100.0;
  /// Frame rate of the hand-grasp demonstrations (Hz; the thesis's CyberGlove: 50), [10, 1000].
  double grasp_rate_hz = 50.0;
  /// Repetitions per grasp type and subject (thesis: 12), >= 1.
  int grasp_repetitions = 12;
  /// Subjects of the grasp demonstrations (thesis: one operator). Default {P50M}.
  std::vector<std::string> grasp_subjects = {"P50M"};
  /// Repetitions per approach start condition and subject, >= 1. Default 1 (216 recordings).
  int approach_repetitions = 1;
  /// Subjects of the approach demonstrations. Default {P50M}.
  std::vector<std::string> approach_subjects = {"P50M"};
  /// Still time before the first and after the last movement (s), >= 0. Default 0.3.
  double rest_s = 0.3;
  HandNoise hand_noise;
};

/// @throws InvalidArgument naming the field for a value outside its range.
void ValidateGeneratorParams(const GeneratorParams& params);

/// One demonstration of a task file whose demonstration style is "bimanual" or "free_movement"
/// (rep is a 0-based repetition number).
/// @throws InvalidArgument for an approach or "none" task, or bad params.
Recording GenerateTaskDemonstration(const tasks::Task& task, const Subject& subject, int rep,
                                    const GeneratorParams& params);

/// params.repetitions x params.subjects demonstrations of a bimanual or free_movement task; for an
/// approach task, GenerateApproachDemonstrations.
std::vector<Recording> GenerateTaskDemonstrations(const tasks::Task& task, const GeneratorParams& params);

/// The recording reflected in the sagittal plane (y -> -y, left and right swapped, hand frames
/// M R M with M = diag(1, -1, 1)), as the thesis doubles the Free-movement data (Section 4.2.1).
/// Labels: rep "<rep>-mirrored", a note says so.
Recording MirrorRecording(const Recording& recording);

/// The approach start conditions: every combination of the task's discrete parameters
/// (Section 5.1.1: 216), first parameter slowest.
std::vector<std::map<std::string, double>> ApproachStartConditions(const tasks::Task& approach);

/// One approach demonstration for start condition `condition` (index into
/// ApproachStartConditions) and repetition `rep`.
Recording GenerateApproachDemonstration(const tasks::Task& approach, const Subject& subject, int condition, int rep,
                                        const GeneratorParams& params);

/// All start conditions x params.approach_repetitions x params.approach_subjects.
std::vector<Recording> GenerateApproachDemonstrations(const tasks::Task& approach, const GeneratorParams& params);

/// One reach-to-grasp demonstration of the right hand and arm for grasp type `grasp_type`
/// (core/tasks/grasp_taxonomy.h): task "grasp_<type>", the hand track opens (pre-grasp phase)
/// and then closes to the type's posture (grasp phase).
Recording GenerateGraspDemonstration(const std::string& grasp_type, const Subject& subject, int rep,
                                     const GeneratorParams& params);

/// 15 types x params.grasp_repetitions x params.grasp_subjects (thesis: 180 demonstrations).
std::vector<Recording> GenerateGraspDemonstrations(const GeneratorParams& params);

}  // namespace synergos::demo
