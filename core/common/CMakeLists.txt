find_package(OpenSSL REQUIRED)
synergos_library(NAME common
  SOURCES log.cc hash.cc
  PUBLIC_DEPS Eigen3::Eigen
  PRIVATE_DEPS spdlog::spdlog OpenSSL::Crypto)
