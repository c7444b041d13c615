#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "core/common/angles.h"
#include "core/common/check.h"
#include "core/common/error.h"
#include "core/common/hash.h"
#include "core/common/log.h"

namespace synergos {
namespace {

TEST(Hash, Sha256MatchesPublishedVectors) {
  // FIPS 180-2 test vectors.
  EXPECT_EQ(Sha256Hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(Sha256Hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
}

TEST(Hash, ReadFileOfAMissingFileIsNotFound) {
  try {
    ReadFile("no/such/file.txt");
    FAIL();
  } catch (const NotFound& e) {
    EXPECT_NE(std::string(e.what()).find("no/such/file.txt"), std::string::npos);
  }
}

TEST(Angles, WrapToPiIsHalfOpen) {
  EXPECT_DOUBLE_EQ(WrapToPi(0.0), 0.0);
  EXPECT_NEAR(WrapToPi(kPi), -kPi, 1e-15);
  EXPECT_NEAR(WrapToPi(-kPi), -kPi, 1e-15);
  EXPECT_NEAR(WrapToPi(3 * kPi + 0.5), -kPi + 0.5, 1e-12);
  EXPECT_NEAR(WrapToPi(-7.0), -7.0 + kTwoPi, 1e-12);
  for (double a = -20; a < 20; a += 0.37) {
    const double w = WrapToPi(a);
    EXPECT_GE(w, -kPi);
    EXPECT_LT(w, kPi);
    EXPECT_NEAR(std::remainder(w - a, kTwoPi), 0.0, 1e-12);
  }
}

TEST(Check, NonFiniteAndWrongSizeNameTheField) {
  Eigen::VectorXd v = Eigen::VectorXd::Zero(3);
  EXPECT_NO_THROW(RequireFinite(v, "goal"));
  v[1] = std::numeric_limits<double>::infinity();
  try {
    RequireFinite(v, "goal");
    FAIL();
  } catch (const InvalidArgument& e) {
    EXPECT_EQ(e.field(), "goal");
    EXPECT_NE(std::string(e.what()).find("element 1"), std::string::npos) << e.what();
  }
  EXPECT_THROW(RequireFinite(std::nan(""), "time"), InvalidArgument);
  try {
    RequireSize(5, 12, "start_state");
    FAIL();
  } catch (const InvalidArgument& e) {
    EXPECT_STREQ(e.what(), "start_state: expected 12 values, got 5");
  }
}

TEST(Log, ParseLevelRejectsUnknownNames) {
  EXPECT_EQ(log::ParseLevel("warn"), log::Level::kWarn);
  EXPECT_EQ(log::ParseLevel("off"), log::Level::kOff);
  try {
    log::ParseLevel("loud");
    FAIL();
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("'loud'"), std::string::npos);
  }
}

}  // namespace
}  // namespace synergos
