#pragma once
// Output: protobuf JSON for --json, compact text for people, and the report of a failed call.

#include <google/protobuf/message.h>

#include <string>
#include <vector>

#include "cli/session.h"

namespace synergos::cli {

/// The message in the protobuf JSON mapping: proto field names, enums by name, default values
/// included (so scripts find every field), indented.
std::string ToJson(const google::protobuf::Message& message);

/// Prints ToJson(message) and a newline to stdout.
void PrintJson(const google::protobuf::Message& message);

/// A number with `digits` significant digits ("%.*g").
std::string Num(double value, int digits = 6);
/// A fixed-point number with `decimals` decimals.
std::string Fixed(double value, int decimals);
std::string Join(const std::vector<std::string>& parts, const std::string& sep);
std::string FormatValues(const google::protobuf::RepeatedField<double>& values, int decimals = 4);
std::string FormatPose(const v1::Pose& pose);
std::string FormatJointState(const v1::JointState& state, int decimals = 4);

/// One `key: value` line, the key padded to `width`.
void Line(const std::string& key, const std::string& value, int width = 18);

/// The footer line with the request id and server times (printed with --verbose only).
void PrintHeader(const Session& session, const v1::ResponseHeader& header);

/// Reports a failed call: a message on stderr (with a hint for UNAVAILABLE and UNIMPLEMENTED), and
/// with --json also `{"error": {...}}` on stdout. Returns the exit code.
int ReportRpcError(const Session& session, const RpcError& error);

/// Reports a usage error (stderr; with --json also a JSON error on stdout). Returns kExitUsage.
int ReportUsageError(bool json, const std::string& message);

}  // namespace synergos::cli
