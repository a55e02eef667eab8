// Key parts, the key itself, and the explanation of a changed key.
#include "cache_key.hpp"

#include "sha256.hpp"

namespace rodbead::pipeline {
namespace {

using json = nlohmann::json;

void flatten(const json& node, const std::string& prefix, json& out) {
  for (const auto& [key, value] : node.items()) {
    const std::string dotted = prefix.empty() ? key : prefix + "." + key;
    if (value.is_object() && !value.empty())
      flatten(value, dotted, out);
    else
      out[dotted] = value;
  }
}

void set_dotted(json& node, const std::string& dotted_key, const json& value) {
  json* target = &node;
  std::size_t start = 0;
  for (std::size_t dot; (dot = dotted_key.find('.', start)) != std::string::npos; start = dot + 1)
    target = &(*target)[dotted_key.substr(start, dot - start)];
  (*target)[dotted_key.substr(start)] = value;
}

std::string short_key(const json& key) {
  return key.is_string() ? key.get<std::string>().substr(0, 12) : key.dump();
}

std::string short_keys(const json& keys) {
  std::string out;
  for (const auto& key : keys)
    out.append(out.empty() ? "" : ",").append(short_key(key));
  return "[" + out + "]";
}

void diff_objects(const json& before, const json& after, const std::string& what,
                  std::vector<std::string>& changes) {
  for (const auto& [key, value] : after.items()) {
    if (!before.contains(key))
      changes.push_back(what + " " + key + ": (unset) -> " + value.dump());
    else if (before[key] != value)
      changes.push_back(what + " " + key + ": " + before[key].dump() + " -> " + value.dump());
  }
  for (const auto& [key, value] : before.items())
    if (!after.contains(key))
      changes.push_back(what + " " + key + ": " + value.dump() + " -> (unset)");
}

} // namespace

json engine_parameters(const StageInstance& instance) {
  json scene = *instance.scene;
  for (const auto& [key, value] : instance.params.items())
    set_dotted(scene, key, value);
  json flat = json::object();
  flatten(scene, "", flat);
  return flat;
}

json key_parts(const StageInstance& instance, const ExecutableInfo& executable,
               const std::vector<std::string>& upstream_keys) {
  json parts;
  parts["executable"] = {{"name", executable.name}, {"identity", executable.identity}};
  parts["params"] =
      instance.executable == kEngineExecutable ? engine_parameters(instance) : instance.params;
  parts["seed"] = instance.seed ? json(*instance.seed) : json(nullptr);
  json inputs = json::object();
  for (const auto& input : instance.inputs) {
    json keys = json::array();
    for (std::size_t upstream : input.upstream)
      keys.push_back(upstream_keys.at(upstream));
    inputs[input.name] = keys;
  }
  parts["inputs"] = inputs;
  return parts;
}

std::string cache_key(const json& parts) {
  return sha256_hex(parts.dump());
}

std::vector<std::string> key_changes(const json& before, const json& after) {
  std::vector<std::string> changes;
  const json& old_exe = before.at("executable");
  const json& new_exe = after.at("executable");
  if (old_exe != new_exe)
    changes.push_back("executable " + new_exe.value("name", "?") + ": identity " +
                      short_key(old_exe.value("identity", json())) + " -> " +
                      short_key(new_exe.value("identity", json())) +
                      (old_exe.value("name", "") != new_exe.value("name", "")
                           ? " (was " + old_exe.value("name", "?") + ")"
                           : ""));
  diff_objects(before.at("params"), after.at("params"), "param", changes);
  if (before.at("seed") != after.at("seed"))
    changes.push_back("seed: " + before.at("seed").dump() + " -> " + after.at("seed").dump());
  const json& old_inputs = before.at("inputs");
  for (const auto& [name, keys] : after.at("inputs").items()) {
    if (!old_inputs.contains(name))
      changes.push_back("input " + name + ": new input");
    else if (old_inputs[name] != keys)
      changes.push_back("input " + name + ": " + short_keys(old_inputs[name]) + " -> " +
                        short_keys(keys));
  }
  for (const auto& [name, keys] : old_inputs.items())
    if (!after.at("inputs").contains(name))
      changes.push_back("input " + name + ": removed");
  return changes;
}

} // namespace rodbead::pipeline
