synergos_test(NAME synergy_math_test
  SOURCES
    synergy_math_test.cc
  DEPS synergos::synergy)

synergos_test(NAME synergy_model_test
  SOURCES
    synergy_tree_test.cc
    synergy_storage_test.cc
  DEPS synergos::synergy synergos::synergy_storage)
