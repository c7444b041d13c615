#pragma once
// The bad-input cases of the Plan tests: an edit of a valid request and the status it must get, with
// a text the message must contain (the field it names).

#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>

#include <functional>
#include <string>

#include "synergos/v1/planning.pb.h"

namespace synergos::test {

struct PlanCase {
  const char* what;                                       // for SCOPED_TRACE
  std::function<void(synergos::v1::PlanRequest&)> edit;  // applied to a copy of a valid request
  grpc::StatusCode code;
  std::string needle;  // the message names it (a field, a value)
};

inline void ExpectStatus(const grpc::Status& status, grpc::StatusCode code, const std::string& needle) {
  EXPECT_EQ(status.error_code(), code) << status.error_message();
  EXPECT_NE(status.error_message().find(needle), std::string::npos)
      << "message '" << status.error_message() << "' should name '" << needle << "'";
}

}  // namespace synergos::test
