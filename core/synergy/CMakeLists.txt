synergos_library(NAME synergy
  SOURCES
    basis.cc
    finite_difference.cc
    box.cc
    angle_adjust.cc
    likeness.cc
    embedding.cc
    human_likeness.cc
    vector_field.cc
    synergy_tree.cc
    sector_tree.cc
    phase.cc
    model.cc
  PUBLIC_DEPS synergos::common Eigen3::Eigen)

# Model files: the only synergy code that sees generated protobuf types (kept out of the headers).
synergos_library(NAME synergy_storage
  SOURCES storage.cc
  PUBLIC_DEPS synergos::synergy
  PRIVATE_DEPS synergos::proto_model)
