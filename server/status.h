#pragma once
// The one place where errors become gRPC status codes (docs/api.md, "Errors"). core/ throws
// InvalidArgument, NotFound and FailedPrecondition (core/common/error.h); the transport adds the
// codes that only it knows (queue full, deadline, cancellation, shutdown, authentication) as
// CallError. Everything else is INTERNAL with the request id, so a log line can be found.

#include <grpcpp/support/status.h>

#include <exception>
#include <stdexcept>
#include <string>

namespace synergos::server {

/// An error of the transport itself, with its gRPC code.
class CallError : public std::runtime_error {
 public:
  CallError(grpc::StatusCode code, const std::string& message)
      : std::runtime_error(message), code_(code) {}
  grpc::StatusCode code() const { return code_; }

 private:
  grpc::StatusCode code_;
};

/// Converts the exception `error` (from a catch block: std::current_exception()) to a status:
/// InvalidArgument -> INVALID_ARGUMENT (the message starts with the field), NotFound -> NOT_FOUND,
/// FailedPrecondition -> FAILED_PRECONDITION, CallError -> its code, anything else -> INTERNAL
/// naming `request_id`.
grpc::Status ToGrpcStatus(std::exception_ptr error, const std::string& request_id);

/// "OK", "INVALID_ARGUMENT", ... for logs.
std::string StatusCodeName(grpc::StatusCode code);

}  // namespace synergos::server
