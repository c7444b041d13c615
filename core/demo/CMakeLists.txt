synergos_library(NAME demo
  SOURCES
    recording.cc
    text.cc
    rigid_fit.cc
    gap_repair.cc
    assembly_reader.cc
    vicon_reader.cc
    recording_csv.cc
    resample.cc
  PUBLIC_DEPS synergos::common Eigen3::Eigen)

# The demonstration generator (docs/generated-demonstrations.md) is its own target: it reads task
# files (synergos::tasks, which loads scenes), which the recording readers above do not need.
synergos_library(NAME demo_generator
  SOURCES generator_motion.cc generator_grasp.cc generator.cc human_model.cc
  PUBLIC_DEPS synergos::demo synergos::tasks synergos::common Eigen3::Eigen)
