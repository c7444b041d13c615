#include "server/status.h"

#include <absl/status/status.h>

#include "core/common/error.h"

namespace synergos::server {

grpc::Status ToGrpcStatus(std::exception_ptr error, const std::string& request_id) {
  try {
    std::rethrow_exception(error);
  } catch (const InvalidArgument& e) {
    return grpc::Status(grpc::StatusCode::INVALID_ARGUMENT, e.what());
  } catch (const NotFound& e) {
    return grpc::Status(grpc::StatusCode::NOT_FOUND, e.what());
  } catch (const FailedPrecondition& e) {
    return grpc::Status(grpc::StatusCode::FAILED_PRECONDITION, e.what());
  } catch (const CallError& e) {
    return grpc::Status(e.code(), e.what());
  } catch (const std::bad_alloc&) {
    return grpc::Status(grpc::StatusCode::RESOURCE_EXHAUSTED,
                        "out of memory serving request '" + request_id + "'");
  } catch (const std::exception& e) {
    return grpc::Status(grpc::StatusCode::INTERNAL,
                        "internal error serving request '" + request_id + "': " + e.what());
  } catch (...) {
    return grpc::Status(grpc::StatusCode::INTERNAL,
                        "internal error serving request '" + request_id + "'");
  }
}

std::string StatusCodeName(grpc::StatusCode code) {
  // gRPC's codes are absl's codes, value for value.
  std::string name = absl::StatusCodeToString(static_cast<absl::StatusCode>(code));
  return name.empty() ? "UNKNOWN" : name;
}

}  // namespace synergos::server
