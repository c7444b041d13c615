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
