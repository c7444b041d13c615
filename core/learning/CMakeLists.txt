# The learning pipeline (docs/models.md): demo::Recording -> mapping::HumanFrame adapter, mapping,
# synergy learning, provenance.
synergos_library(NAME learning
  SOURCES adapter.cc learner.cc
  PUBLIC_DEPS synergos::demo synergos::mapping synergos::synergy synergos::robot synergos::collision
              synergos::common Eigen3::Eigen)
