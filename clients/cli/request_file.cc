#include "cli/request_file.h"

#include <google/protobuf/util/json_util.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <regex>
#include <sstream>
#include <vector>

#include "cli/session.h"

#ifdef SYNERGOS_CLI_HAVE_YAML
#include <yaml.h>
#endif

namespace synergos::cli {

std::string ReadFile(const std::string& path, const std::string& what) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw UsageError(what + ": cannot read '" + path + "': " + std::strerror(errno));
  std::ostringstream out;
  out << in.rdbuf();
  return out.str();
}

bool YamlSupported() {
#ifdef SYNERGOS_CLI_HAVE_YAML
  return true;
#else
  return false;
#endif
}

namespace {

bool EndsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

#ifdef SYNERGOS_CLI_HAVE_YAML
// A plain (unquoted) YAML scalar typed as YAML 1.2's core schema does; quoted scalars are strings.
nlohmann::json PlainScalar(const std::string& s) {
  static const std::regex kInt("[-+]?[0-9]+");
  static const std::regex kFloat("[-+]?(\\.[0-9]+|[0-9]+(\\.[0-9]*)?)([eE][-+]?[0-9]+)?");
  if (s.empty() || s == "~" || s == "null" || s == "Null" || s == "NULL") return nullptr;
  if (s == "true" || s == "True" || s == "TRUE") return true;
  if (s == "false" || s == "False" || s == "FALSE") return false;
  if (std::regex_match(s, kInt)) {
    try {
      if (s[0] == '-') return std::stoll(s);
      return std::stoull(s[0] == '+' ? s.substr(1) : s);
    } catch (const std::out_of_range&) {
      return s;  // the protobuf JSON parser reads 64-bit integers from strings as well
    }
  }
  if (std::regex_match(s, kFloat)) return std::stod(s);
  // Protobuf JSON spells the special doubles as these strings.
  if (s == ".inf" || s == ".Inf" || s == "+.inf") return "Infinity";
  if (s == "-.inf" || s == "-.Inf") return "-Infinity";
  if (s == ".nan" || s == ".NaN" || s == ".NAN") return "NaN";
  return s;
}

nlohmann::json ParseYaml(const std::string& text, const std::string& what) {
  yaml_parser_t parser;
  if (!yaml_parser_initialize(&parser)) throw UsageError(what + ": cannot start the YAML parser");
  yaml_parser_set_input_string(&parser, reinterpret_cast<const unsigned char*>(text.data()), text.size());
  // Containers being built; a mapping also remembers the key waiting for its value.
  struct Frame {
    nlohmann::json value;
    std::string key;
    bool has_key = false;
  };
  std::vector<Frame> stack;
  nlohmann::json root;
  bool have_root = false;
  bool done = false;
  std::string error;
  auto put = [&](nlohmann::json v) {
    if (stack.empty()) {
      root = std::move(v);
      have_root = true;
      return;
    }
    Frame& top = stack.back();
    if (top.value.is_array()) {
      top.value.push_back(std::move(v));
    } else if (!top.has_key) {
      if (!v.is_string()) {
        error = "mapping keys must be text";
        return;
      }
      top.key = v.get<std::string>();
      top.has_key = true;
    } else {
      top.value[top.key] = std::move(v);
      top.has_key = false;
    }
  };
  while (!done && error.empty()) {
    yaml_event_t event;
    if (!yaml_parser_parse(&parser, &event)) {
      error = std::string(parser.problem ? parser.problem : "syntax error") + " at line " +
              std::to_string(parser.problem_mark.line + 1) + ", column " + std::to_string(parser.problem_mark.column + 1);
      break;
    }
    switch (event.type) {
      case YAML_SCALAR_EVENT: {
        const std::string s(reinterpret_cast<const char*>(event.data.scalar.value), event.data.scalar.length);
        if (event.data.scalar.style == YAML_PLAIN_SCALAR_STYLE) {
          // A mapping key stays text even when it looks like a number.
          const bool is_key = !stack.empty() && stack.back().value.is_object() && !stack.back().has_key;
          put(is_key ? nlohmann::json(s) : PlainScalar(s));
        } else {
          put(s);
        }
        break;
      }
      case YAML_SEQUENCE_START_EVENT:
        stack.push_back({nlohmann::json::array(), "", false});
        break;
      case YAML_MAPPING_START_EVENT:
        stack.push_back({nlohmann::json::object(), "", false});
        break;
      case YAML_SEQUENCE_END_EVENT:
      case YAML_MAPPING_END_EVENT: {
        nlohmann::json v = std::move(stack.back().value);
        stack.pop_back();
        put(std::move(v));
        break;
      }
      case YAML_ALIAS_EVENT:
        error = "YAML aliases (*name) are not supported in request files";
        break;
      case YAML_DOCUMENT_END_EVENT:
      case YAML_STREAM_END_EVENT:
        done = true;  // only the first document is read
        break;
      default:
        break;
    }
    yaml_event_delete(&event);
  }
  yaml_parser_delete(&parser);
  if (!error.empty()) throw UsageError(what + ": YAML: " + error);
  if (!have_root) return nlohmann::json::object();
  return root;
}
#endif

}  // namespace

nlohmann::json LoadDocument(const std::string& path, const std::string& what) {
  const std::string text = ReadFile(path, what);
  const std::string label = what + " '" + path + "'";
  if (EndsWith(path, ".yaml") || EndsWith(path, ".yml")) {
#ifdef SYNERGOS_CLI_HAVE_YAML
    return ParseYaml(text, label);
#else
    throw UsageError(label + ": this build of synergos reads JSON request files only (YAML needs libyaml, "
                     "Debian package libyaml-dev, at build time); convert the file to JSON");
#endif
  }
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw UsageError(label + ": not valid JSON: " + e.what());
  }
}

void JsonToMessage(const nlohmann::json& doc, google::protobuf::Message* message, const std::string& what) {
  google::protobuf::util::JsonParseOptions options;
  options.ignore_unknown_fields = false;
  const auto status = google::protobuf::util::JsonStringToMessage(doc.dump(), message, options);
  if (!status.ok()) {
    throw UsageError(what + ": not a " + message->GetDescriptor()->full_name() +
                     " in the protobuf JSON mapping: " + std::string(status.message()));
  }
}

void LoadRequestFile(const std::string& path, google::protobuf::Message* message, const std::string& what) {
  JsonToMessage(LoadDocument(path, what), message, what + " '" + path + "'");
}

}  // namespace synergos::cli
