find_package(nlohmann_json 3 REQUIRED)
synergos_test(NAME learning_test SOURCES learning_test.cc
  DEPS synergos::learning synergos::demo_generator synergos::synergy_storage synergos::tasks synergos::scene
       nlohmann_json::nlohmann_json)
