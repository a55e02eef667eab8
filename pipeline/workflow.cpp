// Parsing, preset application, validation and sweep expansion of workflow files. The checks run
// on the whole file and collect every problem, so that one run of the validator reports them all.
#include "workflow.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
#include <set>
#include <sstream>

namespace rodbead::pipeline {
namespace {

using json = nlohmann::json;
using ordered_json = nlohmann::ordered_json;
namespace fs = std::filesystem;

const std::set<std::string> kTopLevelFields = {"name", "description", "default_preset", "presets",
                                               "stages"};
const std::set<std::string> kStageFields = {
    "executable", "description", "scene", "params", "sweep", "seed", "seeds", "inputs", "cores"};

std::string describe_type(const ordered_json& value) {
  if (value.is_number_integer())
    return "an integer";
  if (value.is_number())
    return "a number";
  return std::string("a ") + value.type_name();
}

} // namespace

json canonical(const ordered_json& value) {
  if (value.is_object()) {
    json out = json::object();
    for (const auto& [key, item] : value.items())
      out[key] = canonical(item);
    return out;
  }
  if (value.is_array()) {
    json out = json::array();
    for (const auto& item : value)
      out.push_back(canonical(item));
    return out;
  }
  if (value.is_number_float()) {
    const double number = value.get<double>();
    if (number == static_cast<double>(static_cast<std::int64_t>(number)) && number > -9.0e15 &&
        number < 9.0e15)
      return static_cast<std::int64_t>(number);
  }
  return json(value);
}

namespace {

struct Problems {
  std::vector<WorkflowProblem> list;
  void add(std::string path, std::string message) {
    list.push_back({std::move(path), std::move(message)});
  }
};

// One sweep point of a stage's own sweep: its coordinates and the parameters it sets.
struct SweepPoint {
  ordered_json coordinates = ordered_json::object();
  std::map<std::string, ordered_json> params;
  std::map<std::string, std::string> param_paths;
  std::optional<std::int64_t> seed;
};

// One way to feed a stage: its coordinates and, per input, the upstream instances.
struct Binding {
  ordered_json coordinates = ordered_json::object();
  std::vector<InstanceInput> inputs;
};

struct InputSpec {
  std::string name;
  std::string stage;
  bool gather_all = false;
  std::vector<std::string> gather; // coordinate names gathered into one instance
};

struct StageSpec {
  std::string name;
  std::string path; // "/stages/<name>"
  std::string executable;
  std::string scene_path;
  std::shared_ptr<const json> scene;
  std::vector<SweepPoint> points;
  std::vector<InputSpec> inputs;
  int cores = 1;
};

class Loader {
public:
  Loader(std::string file, std::string preset)
      : file_(std::move(file)), preset_(std::move(preset)) {}

  Workflow load() {
    const ordered_json document = parse_file();
    check_top_level(document);
    ordered_json stages = document.contains("stages") ? document["stages"] : ordered_json();
    if (!stages.is_object()) {
      problems_.add("/stages", "must be an object of named stages");
      fail();
    }
    apply_preset(document, stages);
    for (const auto& [name, stage] : stages.items())
      specs_.push_back(read_stage(name, stage));
    check_inputs_exist();
    if (!problems_.list.empty())
      fail();
    check_acyclic();
    if (!problems_.list.empty())
      fail();
    Workflow workflow;
    workflow.file = file_;
    workflow.preset = preset_;
    workflow.name = document.value("name", fs::path(file_).stem().string());
    for (const auto& spec : specs_)
      workflow.stage_names.push_back(spec.name);
    expand(workflow);
    if (!problems_.list.empty())
      fail();
    return workflow;
  }

private:
  [[noreturn]] void fail() { throw InvalidWorkflow(file_, problems_.list); }

  ordered_json parse_file() {
    std::ifstream in(file_);
    if (!in) {
      problems_.add("", "cannot open the workflow file");
      fail();
    }
    try {
      return ordered_json::parse(in);
    } catch (const ordered_json::parse_error& error) {
      problems_.add("", std::string("not valid JSON: ") + error.what());
      fail();
    }
  }

  void check_top_level(const ordered_json& document) {
    if (!document.is_object()) {
      problems_.add("", "the workflow must be a JSON object");
      fail();
    }
    for (const auto& [key, value] : document.items())
      if (!kTopLevelFields.count(key))
        problems_.add(std::string("/").append(pointer_token(key)), "unknown field '" + key + "'");
    if (document.contains("name") && !document["name"].is_string())
      problems_.add("/name", "must be a string, not " + describe_type(document["name"]));
    if (!document.contains("stages"))
      problems_.add("/stages", "missing: a workflow needs stages");
  }

  void apply_preset(const ordered_json& document, ordered_json& stages) {
    const ordered_json presets = document.value("presets", ordered_json::object());
    if (!presets.is_object()) {
      problems_.add("/presets", "must be an object of named presets");
      return;
    }
    if (preset_.empty() && document.contains("default_preset")) {
      if (!document["default_preset"].is_string()) {
        problems_.add("/default_preset", "must be a string naming a preset");
        return;
      }
      preset_ = document["default_preset"].get<std::string>();
    }
    if (preset_.empty())
      return;
    if (!presets.contains(preset_)) {
      std::string known;
      for (const auto& [name, value] : presets.items())
        known += (known.empty() ? "" : ", ") + name;
      problems_.add("/presets", "no preset '" + preset_ +
                                    "' (known: " + (known.empty() ? "none" : known) + ")");
      return;
    }
    const ordered_json& patch = presets[preset_];
    const std::string path = "/presets/" + pointer_token(preset_);
    if (!patch.is_object()) {
      problems_.add(path, "must be an object of stage patches");
      return;
    }
    for (const auto& [stage, stage_patch] : patch.items()) {
      if (!stages.contains(stage)) {
        problems_.add(path + "/" + pointer_token(stage), "no stage '" + stage + "' to patch");
        continue;
      }
      stages[stage].merge_patch(stage_patch);
    }
    preset_patch_ = patch;
  }

  // Where a field of a stage was set: in the selected preset if it patched it, else the stage.
  std::string origin(const std::string& stage, const std::vector<std::string>& tokens) const {
    const ordered_json* node = preset_patch_.contains(stage) ? &preset_patch_[stage] : nullptr;
    std::string tail;
    for (const auto& token : tokens) {
      tail += '/';
      tail += pointer_token(token);
      if (node && node->is_object() && node->contains(token))
        node = &(*node)[token];
      else
        node = nullptr;
    }
    if (node)
      return "/presets/" + pointer_token(preset_) + "/" + pointer_token(stage) + tail;
    return "/stages/" + pointer_token(stage) + tail;
  }

  StageSpec read_stage(const std::string& name, const ordered_json& stage) {
    StageSpec spec;
    spec.name = name;
    spec.path = "/stages/" + pointer_token(name);
    if (!stage.is_object()) {
      problems_.add(spec.path, "a stage must be an object");
      return spec;
    }
    for (const auto& [key, value] : stage.items())
      if (!kStageFields.count(key))
        problems_.add(origin(name, {key}), "unknown field '" + key + "'");
    read_executable(spec, stage);
    read_scene(spec, stage);
    read_cores(spec, stage);
    read_inputs(spec, stage);
    spec.points = read_points(spec, stage);
    return spec;
  }

  void read_executable(StageSpec& spec, const ordered_json& stage) {
    if (!stage.contains("executable")) {
      problems_.add(spec.path + "/executable", "missing: every stage names its executable");
    } else if (!stage["executable"].is_string()) {
      problems_.add(origin(spec.name, {"executable"}),
                    "must be a string, not " + describe_type(stage["executable"]));
    } else {
      spec.executable = stage["executable"].get<std::string>();
    }
  }

  void read_scene(StageSpec& spec, const ordered_json& stage) {
    const bool engine = spec.executable == kEngineExecutable;
    const std::string path = origin(spec.name, {"scene"});
    if (!stage.contains("scene")) {
      if (engine)
        problems_.add(spec.path + "/scene", "missing: a simulate stage needs a scene file");
      return;
    }
    if (!engine) {
      problems_.add(path, "only simulate stages take a scene");
      return;
    }
    if (!stage["scene"].is_string()) {
      problems_.add(path, "must be a string (a path), not " + describe_type(stage["scene"]));
      return;
    }
    fs::path scene = stage["scene"].get<std::string>();
    if (scene.is_relative())
      scene = fs::absolute(file_).parent_path() / scene;
    spec.scene_path = scene.lexically_normal().string();
    std::ifstream in(spec.scene_path);
    if (!in) {
      problems_.add(path, "scene file '" + spec.scene_path + "' not found");
      return;
    }
    try {
      spec.scene = std::make_shared<const json>(canonical(ordered_json::parse(in)));
    } catch (const ordered_json::parse_error& error) {
      problems_.add(path,
                    "scene file '" + spec.scene_path + "' is not valid JSON: " + error.what());
      return;
    }
    if (!spec.scene->is_object())
      problems_.add(path, "scene file '" + spec.scene_path + "' must hold a JSON object");
  }

  void read_cores(StageSpec& spec, const ordered_json& stage) {
    if (!stage.contains("cores"))
      return;
    const auto& cores = stage["cores"];
    if (!cores.is_number_integer() || cores.get<std::int64_t>() < 1)
      problems_.add(origin(spec.name, {"cores"}),
                    "must be a positive integer, not " + cores.dump());
    else
      spec.cores = cores.get<int>();
  }

  void read_inputs(StageSpec& spec, const ordered_json& stage) {
    if (!stage.contains("inputs"))
      return;
    const auto& inputs = stage["inputs"];
    if (!inputs.is_object()) {
      problems_.add(origin(spec.name, {"inputs"}), "must be an object: input name -> stage");
      return;
    }
    for (const auto& [name, value] : inputs.items()) {
      const std::string path = origin(spec.name, {"inputs", name});
      InputSpec input;
      input.name = name;
      if (value.is_string()) {
        input.stage = value.get<std::string>();
      } else if (value.is_object() && value.contains("stage") && value["stage"].is_string()) {
        input.stage = value["stage"].get<std::string>();
        read_gather(input, value, path);
        for (const auto& [key, item] : value.items())
          if (key != "stage" && key != "gather")
            problems_.add(path + "/" + pointer_token(key), "unknown field '" + key + "'");
      } else {
        problems_.add(path, "must be a stage name or {\"stage\": NAME, \"gather\": ...}, not " +
                                value.dump());
        continue;
      }
      spec.inputs.push_back(input);
    }
  }

  void read_gather(InputSpec& input, const ordered_json& value, const std::string& path) {
    if (!value.contains("gather"))
      return;
    const auto& gather = value["gather"];
    if (gather == "all") {
      input.gather_all = true;
      return;
    }
    const bool names =
        gather.is_array() &&
        std::all_of(gather.begin(), gather.end(), [](const auto& g) { return g.is_string(); });
    if (!names) {
      problems_.add(path + "/gather",
                    "must be \"all\" or a list of coordinate names, not " + gather.dump());
      return;
    }
    for (const auto& g : gather)
      input.gather.push_back(g.get<std::string>());
  }

  std::vector<SweepPoint> read_points(StageSpec& spec, const ordered_json& stage) {
    SweepPoint base;
    if (stage.contains("params")) {
      if (!stage["params"].is_object()) {
        problems_.add(origin(spec.name, {"params"}),
                      "must be an object, not " + describe_type(stage["params"]));
      } else {
        for (const auto& [key, value] : stage["params"].items()) {
          base.params[key] = value;
          base.param_paths[key] = origin(spec.name, {"params", key});
        }
      }
    }
    std::vector<SweepPoint> points{base};
    if (stage.contains("sweep"))
      points = expand_sweep(spec, stage["sweep"], points);
    return expand_seeds(spec, stage, points);
  }

  std::vector<SweepPoint> expand_sweep(const StageSpec& spec, const ordered_json& sweep,
                                       std::vector<SweepPoint> points) {
    const std::string path = origin(spec.name, {"sweep"});
    if (!sweep.is_object()) {
      problems_.add(path, "must be an object with \"grid\" and/or \"list\"");
      return points;
    }
    for (const auto& [key, value] : sweep.items())
      if (key != "grid" && key != "list")
        problems_.add(origin(spec.name, {"sweep", key}), "unknown field '" + key + "'");
    if (sweep.contains("list"))
      points = expand_list(spec, sweep["list"], points);
    if (sweep.contains("grid"))
      points = expand_grid(spec, sweep["grid"], points);
    return points;
  }

  std::vector<SweepPoint> expand_list(const StageSpec& spec, const ordered_json& list,
                                      const std::vector<SweepPoint>& points) {
    const std::string path = origin(spec.name, {"sweep", "list"});
    if (!list.is_array() || list.empty()) {
      problems_.add(path, "must be a non-empty array of parameter objects");
      return points;
    }
    std::vector<SweepPoint> out;
    for (const auto& point : points)
      for (std::size_t i = 0; i < list.size(); ++i) {
        const std::string entry_path = path + "/" + std::to_string(i);
        if (!list[i].is_object()) {
          problems_.add(entry_path,
                        "must be an object of parameters, not " + describe_type(list[i]));
          return points;
        }
        SweepPoint next = point;
        for (const auto& [key, value] : list[i].items()) {
          next.params[key] = value;
          next.param_paths[key] = entry_path + "/" + pointer_token(key);
          next.coordinates[key] = canonical(value);
        }
        out.push_back(std::move(next));
      }
    return out;
  }

  std::vector<SweepPoint> expand_grid(const StageSpec& spec, const ordered_json& grid,
                                      std::vector<SweepPoint> points) {
    const std::string path = origin(spec.name, {"sweep", "grid"});
    if (!grid.is_object()) {
      problems_.add(path, "must be an object: parameter -> list of values");
      return points;
    }
    for (const auto& [key, values] : grid.items()) {
      const std::string value_path = origin(spec.name, {"sweep", "grid", key});
      if (!values.is_array() || values.empty()) {
        problems_.add(value_path, "a grid axis must be a non-empty array, not " + values.dump());
        continue;
      }
      std::vector<SweepPoint> out;
      for (const auto& point : points)
        for (const auto& value : values) {
          SweepPoint next = point;
          next.params[key] = value;
          next.param_paths[key] = value_path;
          next.coordinates[key] = canonical(value);
          out.push_back(std::move(next));
        }
      points = std::move(out);
    }
    return points;
  }

  std::vector<SweepPoint> expand_seeds(const StageSpec& spec, const ordered_json& stage,
                                       std::vector<SweepPoint> points) {
    if (stage.contains("seed") && stage.contains("seeds")) {
      problems_.add(origin(spec.name, {"seeds"}), "give either \"seed\" or \"seeds\", not both");
      return points;
    }
    auto valid_seed = [](const ordered_json& seed) {
      return seed.is_number_integer() && seed.get<std::int64_t>() >= 0;
    };
    if (stage.contains("seed")) {
      if (!valid_seed(stage["seed"])) {
        problems_.add(origin(spec.name, {"seed"}),
                      "must be a non-negative integer, not " + stage["seed"].dump());
        return points;
      }
      for (auto& point : points)
        point.seed = stage["seed"].get<std::int64_t>();
      return points;
    }
    if (!stage.contains("seeds"))
      return points;
    const auto& seeds = stage["seeds"];
    const std::string path = origin(spec.name, {"seeds"});
    if (!seeds.is_array() || seeds.empty()) {
      problems_.add(path, "must be a non-empty array of seeds, not " + seeds.dump());
      return points;
    }
    std::vector<SweepPoint> out;
    for (std::size_t i = 0; i < seeds.size(); ++i)
      if (!valid_seed(seeds[i])) {
        problems_.add(path + "/" + std::to_string(i),
                      "a seed must be a non-negative integer, not " + seeds[i].dump());
        return points;
      }
    for (const auto& point : points)
      for (const auto& seed : seeds) {
        SweepPoint next = point;
        next.seed = seed.get<std::int64_t>();
        next.coordinates["seed"] = seed;
        out.push_back(std::move(next));
      }
    return out;
  }

  const StageSpec* find_spec(const std::string& name) const {
    for (const auto& spec : specs_)
      if (spec.name == name)
        return &spec;
    return nullptr;
  }

  void check_inputs_exist() {
    for (const auto& spec : specs_)
      for (const auto& input : spec.inputs)
        if (!find_spec(input.stage))
          problems_.add(origin(spec.name, {"inputs", input.name}),
                        "input '" + input.name + "' names no stage '" + input.stage + "'");
  }

  // Depth-first search; a back edge is reported once, at the input that closes the cycle.
  void check_acyclic() {
    std::map<std::string, int> state; // 0 unvisited, 1 on the path, 2 done
    std::vector<std::string> path;
    std::function<void(const StageSpec&)> visit = [&](const StageSpec& spec) {
      state[spec.name] = 1;
      path.push_back(spec.name);
      for (const auto& input : spec.inputs) {
        const StageSpec* upstream = find_spec(input.stage);
        if (state[upstream->name] == 1) {
          std::string cycle;
          auto start = std::find(path.begin(), path.end(), upstream->name);
          for (auto it = start; it != path.end(); ++it)
            cycle += *it + " -> ";
          problems_.add(origin(spec.name, {"inputs", input.name}),
                        "cycle: " + cycle + upstream->name);
        } else if (state[upstream->name] == 0) {
          visit(*upstream);
        }
      }
      path.pop_back();
      state[spec.name] = 2;
    };
    for (const auto& spec : specs_)
      if (state[spec.name] == 0)
        visit(spec);
  }

  // Stage order such that every stage follows the stages it reads.
  std::vector<const StageSpec*> topological_order() const {
    std::vector<const StageSpec*> order;
    std::set<std::string> placed;
    std::function<void(const StageSpec&)> place = [&](const StageSpec& spec) {
      if (placed.count(spec.name))
        return;
      for (const auto& input : spec.inputs)
        place(*find_spec(input.stage));
      placed.insert(spec.name);
      order.push_back(&spec);
    };
    for (const auto& spec : specs_)
      place(spec);
    return order;
  }

  // The units one input contributes: a mapped input gives one per upstream instance, a gathered
  // input one per group of upstream instances that agree on every coordinate not gathered.
  std::vector<Binding> input_units(const InputSpec& input, const Workflow& workflow) const {
    std::vector<Binding> units;
    for (std::size_t i = 0; i < workflow.instances.size(); ++i) {
      const StageInstance& upstream = workflow.instances[i];
      if (upstream.stage != input.stage)
        continue;
      ordered_json kept = ordered_json::object();
      if (!input.gather_all)
        for (const auto& [key, value] : upstream.coordinates.items())
          if (std::find(input.gather.begin(), input.gather.end(), key) == input.gather.end())
            kept[key] = value;
      auto same = std::find_if(units.begin(), units.end(),
                               [&](const Binding& unit) { return unit.coordinates == kept; });
      if (same == units.end()) {
        units.push_back({kept, {{input.name, {i}}}});
      } else {
        same->inputs.front().upstream.push_back(i);
      }
    }
    return units;
  }

  // Natural join: two bindings combine when they agree on every coordinate they share.
  static std::vector<Binding> join(const std::vector<Binding>& left,
                                   const std::vector<Binding>& right) {
    std::vector<Binding> out;
    for (const auto& a : left)
      for (const auto& b : right) {
        bool agree = true;
        for (const auto& [key, value] : b.coordinates.items())
          if (a.coordinates.contains(key) && a.coordinates[key] != value)
            agree = false;
        if (!agree)
          continue;
        Binding merged = a;
        for (const auto& [key, value] : b.coordinates.items())
          merged.coordinates[key] = value;
        merged.inputs.insert(merged.inputs.end(), b.inputs.begin(), b.inputs.end());
        out.push_back(std::move(merged));
      }
    return out;
  }

  static std::string instance_id(const std::string& stage, const ordered_json& coordinates) {
    if (coordinates.empty())
      return stage;
    std::string id = stage + "[";
    bool first = true;
    for (const auto& [key, value] : coordinates.items()) {
      id += (first ? "" : ",") + key + "=" +
            (value.is_string() ? value.get<std::string>() : value.dump());
      first = false;
    }
    return id + "]";
  }

  void expand(Workflow& workflow) {
    for (const StageSpec* spec : topological_order()) {
      std::vector<Binding> bindings{Binding{}};
      for (const auto& input : spec->inputs)
        bindings = join(bindings, input_units(input, workflow));
      std::vector<Binding> own;
      for (const auto& point : spec->points)
        own.push_back({point.coordinates, {}});
      if (bindings.empty())
        problems_.add(spec->path + "/inputs", "the inputs share no sweep point: nothing to run");
      for (const auto& binding : bindings)
        for (std::size_t p = 0; p < spec->points.size(); ++p)
          for (const auto& combined : join({binding}, {own[p]}))
            workflow.instances.push_back(make_instance(*spec, spec->points[p], combined));
    }
    std::set<std::string> ids;
    for (const auto& instance : workflow.instances)
      if (!ids.insert(instance.id).second)
        problems_.add("/stages/" + pointer_token(instance.stage),
                      "two instances share the id '" + instance.id + "': a sweep repeats a point");
  }

  static StageInstance make_instance(const StageSpec& spec, const SweepPoint& point,
                                     const Binding& binding) {
    StageInstance instance;
    instance.stage = spec.name;
    instance.executable = spec.executable;
    instance.scene_path = spec.scene_path;
    instance.scene = spec.scene;
    for (const auto& [key, value] : point.params)
      instance.params[key] = canonical(value);
    instance.param_paths = point.param_paths;
    instance.seed = point.seed;
    instance.inputs = binding.inputs;
    instance.cores = spec.cores;
    instance.coordinates = binding.coordinates;
    instance.id = instance_id(spec.name, binding.coordinates);
    return instance;
  }

  std::string file_;
  std::string preset_;
  ordered_json preset_patch_ = ordered_json::object();
  std::vector<StageSpec> specs_;
  Problems problems_;
};

std::string format_problems(const std::string& file, const std::vector<WorkflowProblem>& problems) {
  std::ostringstream out;
  for (const auto& problem : problems)
    out << file << ": " << (problem.json_path.empty() ? "(file)" : problem.json_path) << ": "
        << problem.message << "\n";
  return out.str();
}

} // namespace

InvalidWorkflow::InvalidWorkflow(std::string file, std::vector<WorkflowProblem> problems)
    : std::runtime_error(format_problems(file, problems)), file_(std::move(file)),
      problems_(std::move(problems)) {}

std::string pointer_token(const std::string& token) {
  std::string out;
  for (char c : token) {
    if (c == '~')
      out += "~0";
    else if (c == '/')
      out += "~1";
    else
      out += c;
  }
  return out;
}

Workflow load_workflow(const std::string& file, const std::string& preset) {
  return Loader(file, preset).load();
}

} // namespace rodbead::pipeline
