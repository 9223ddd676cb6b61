#include "params.hpp"

#include <fstream>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include <hammer/errors.hpp>
#include "util/format.hpp"

namespace HAMMER {
namespace ros2 {

const std::vector<ParameterSpec>& parameterSpecs() {
  using T = ParameterType;
  static const std::vector<ParameterSpec> specs = {
      {"domain", T::Integer, "--domain"},
      {"input", T::String, "--input"},
      {"markers_topic", T::String, "--markers-topic"},
      {"skeleton_topic", T::String, "--skeleton-topic"},
      {"tf_topic", T::String, "--tf-topic"},
      {"tf_static_topic", T::String, "--tf-static-topic"},
      {"bodies_topic", T::String, "--bodies-topic"},
      {"events_topic", T::String, "--events-topic"},
      {"confidences_topic", T::String, "--confidences-topic"},
      {"trajectory_topic", T::String, "--trajectory-topic"},
      {"execute", T::String, "--execute"},
      {"joint_states_topic", T::String, "--joint-states-topic"},
      {"per_body_prefix", T::String, "--per-body-prefix"},
      {"input_qos", T::String, "--input-qos"},
      {"depth", T::Integer, "--depth"},
      {"input_depth", T::Integer, "--input-depth"},
      {"loopback", T::Bool, "--loopback"},
      {"ros_distro", T::String, "--ros-distro"},
      {"group", T::String, "--group"},
      {"lease", T::Double, "--lease"},
      {"interval", T::Double, "--interval"},
      {"absence", T::Double, "--absence"},
      {"max_bodies", T::Integer, "--max-bodies"},
      {"models", T::String, "--models"},
      {"gesture_mode", T::String, "--gesture-mode"},
      {"no_macarena", T::Bool, "--no-macarena"},
      {"quiet", T::Bool, "--quiet"},
      {"use_sim_time", T::Bool, ""},
  };
  return specs;
}

std::string toString(ParameterType type) {
  switch (type) {
    case ParameterType::Bool:
      return "bool";
    case ParameterType::Integer:
      return "integer";
    case ParameterType::Double:
      return "double";
    case ParameterType::String:
      return "string";
  }
  return "?";
}

namespace {

std::string withArticle(ParameterType type) {
  return (type == ParameterType::Integer ? "an " : "a ") + toString(type);
}

std::vector<std::string> tokens(const std::string& name) {
  std::vector<std::string> out;
  std::string token;
  std::istringstream in(name);
  while (std::getline(in, token, '/')) {
    if (!token.empty()) out.push_back(token);
  }
  return out;
}

bool matchTokens(const std::vector<std::string>& pattern, std::size_t p, const std::vector<std::string>& name,
                 std::size_t n) {
  if (p == pattern.size()) return n == name.size();
  if (pattern[p] == "**") {
    for (std::size_t skip = n; skip <= name.size(); ++skip) {
      if (matchTokens(pattern, p + 1, name, skip)) return true;
    }
    return false;
  }
  if (n == name.size()) return false;
  return (pattern[p] == "*" || pattern[p] == name[n]) && matchTokens(pattern, p + 1, name, n + 1);
}

/** A parameter's value as YAML typed it, with where it was written. */
struct Value {
  ParameterType type;
  std::string text;      // as written (a string's own text)
  std::string location;  // "file:line" or "-p name:=value"
};

// The type YAML gives a plain scalar, as rcl_yaml_param_parser infers it.
ParameterType inferType(const YAML::Node& node) {
  if (node.Tag() == "!") return ParameterType::String;  // quoted
  bool b = false;
  if (YAML::convert<bool>::decode(node, b)) return ParameterType::Bool;
  const std::string& text = node.Scalar();
  if (text.find_first_not_of("+-0123456789") == std::string::npos) {
    long long i = 0;
    if (YAML::convert<long long>::decode(node, i)) return ParameterType::Integer;
  }
  double d = 0;
  if (YAML::convert<double>::decode(node, d)) return ParameterType::Double;
  return ParameterType::String;
}

const ParameterSpec& specOf(const std::string& name, const std::string& location) {
  for (const ParameterSpec& s : parameterSpecs()) {
    if (s.name == name) return s;
  }
  throw UsageError(location + ": unknown parameter '" + name + "' (hammer-ros2 --help lists the options; " +
                   "each is a parameter in snake_case)");
}

// Appends the option that @p value sets for @p name to @p out.
void apply(const std::string& name, const YAML::Node& node, const std::string& location,
           std::vector<std::string>& out) {
  const ParameterSpec& spec = specOf(name, location);
  if (!node.IsScalar()) {
    throw UsageError(location + ": parameter '" + name + "' expects " + withArticle(spec.type) + ", not a " +
                     (node.IsSequence() ? "list"
                      : node.IsMap()    ? "map"
                                        : "null"));
  }
  const ParameterType type = inferType(node);
  const bool ok = type == spec.type || (spec.type == ParameterType::Double && type == ParameterType::Integer);
  if (!ok) {
    throw UsageError(location + ": parameter '" + name + "' expects " + withArticle(spec.type) +
                     ", not the " + toString(type) + " \"" + node.Scalar() + "\"");
  }
  if (spec.option.empty()) return;
  if (spec.type == ParameterType::Bool) {
    // A flag is an option without a value: false leaves it out.
    if (node.as<bool>()) out.push_back(spec.option);
    return;
  }
  // An empty string is the parameter left at its default (models: "").
  if (spec.type == ParameterType::String && node.Scalar().empty()) return;
  out.push_back(spec.option);
  if (spec.type == ParameterType::Double) {
    // The value as the option parser reads it back, in any locale.
    out.push_back(format::shortest(node.as<double>()));
  } else {
    out.push_back(node.Scalar());
  }
}

std::string at(const std::string& file, const YAML::Node& node) {
  return file + ":" + std::to_string(node.Mark().line + 1);
}

void readParameters(const std::string& file, const YAML::Node& parameters, const std::string& prefix,
                    std::vector<std::string>& out) {
  if (!parameters.IsMap()) {
    throw UsageError(at(file, parameters) + ": ros__parameters must be a map of parameter names to values");
  }
  for (const auto& entry : parameters) {
    const std::string name = prefix + entry.first.Scalar();
    // A nested map is a parameter name with dots, as rcl reads it.
    if (entry.second.IsMap()) {
      readParameters(file, entry.second, name + ".", out);
    } else {
      apply(name, entry.second, at(file, entry.first), out);
    }
  }
}

void readNodes(const std::string& file, const YAML::Node& map, const std::string& path,
               const std::string& fullName, std::vector<std::string>& out) {
  if (!map.IsMap()) {
    throw UsageError(at(file, map) +
                     ": expected a map of node names to 'ros__parameters:' (ROS 2 parameter file)");
  }
  for (const auto& entry : map) {
    const std::string key = entry.first.Scalar();
    if (key == "ros__parameters") {
      if (path.empty()) throw UsageError(at(file, entry.first) + ": ros__parameters outside a node name");
      if (nodeMatches(path, fullName)) readParameters(file, entry.second, "", out);
    } else {
      std::string sub = path;  // appended to, not concatenated: this runs once per map entry
      if (!sub.empty()) sub += '/';
      sub += key;
      if (!entry.second.IsMap()) {
        throw UsageError(at(file, entry.first) + ": '" + key +
                         "' is not a node name followed by ros__parameters (ROS 2 parameter file)");
      }
      readNodes(file, entry.second, sub, fullName, out);
    }
  }
}

void readFile(const std::string& file, const std::string& fullName, std::vector<std::string>& out) {
  std::ifstream in(file);
  if (!in) throw UsageError(file + ": cannot read the parameter file");
  YAML::Node root;
  try {
    root = YAML::Load(in);
  } catch (const YAML::Exception& e) {
    throw UsageError(file + ":" + std::to_string(e.mark.line + 1) + ":" + std::to_string(e.mark.column + 1) +
                     ": not YAML: " + e.msg);
  }
  if (root.IsNull()) return;
  readNodes(file, root, "", fullName, out);
}

}  // namespace

bool nodeMatches(const std::string& key, const std::string& fullName) {
  return matchTokens(tokens(key), 0, tokens(fullName), 0);
}

std::vector<std::string> parameterOptions(const RosArguments& args, const std::string& fullName) {
  std::vector<std::string> out;
  for (const std::string& file : args.parameterFiles) readFile(file, fullName, out);
  for (const RosParameterArgument& p : args.parameters) {
    const std::string location = "-p " + p.name + ":=" + p.value;
    YAML::Node value;
    try {
      value = YAML::Load(p.value);
    } catch (const YAML::Exception& e) {
      throw UsageError(location + ": not a YAML value: " + e.msg);
    }
    apply(p.name, value, location, out);
  }
  return out;
}

}  // namespace ros2
}  // namespace HAMMER
