// The command line: `rodbead simulate` rejects bad scenes with exit status 2, a message naming the
// file, the JSON path and the allowed range, and leaves no file behind; usage errors exit 2,
// --help exits 0; a valid tiny scene runs to a complete OUT.h5.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

const std::string kRodbead = RODBEAD_BIN "/rodbead";

struct Result {
  int code = -1;
  std::string out, err;
};

std::string slurp(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string quote(const std::string& s) {
  std::string q = "'";
  for (char c : s)
    q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

class Cli : public ::testing::Test {
protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("rodbead_test_cli_" + std::to_string(::getpid()) + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // Runs `rodbead ARGS` (already shell-quoted) in dir_, capturing stdout and stderr.
  Result run(const std::string& args) {
    const fs::path out = dir_ / "stdout.txt", err = dir_ / "stderr.txt";
    const std::string command = "cd " + quote(dir_.string()) + " && " + quote(kRodbead) + " " +
                                args + " </dev/null >" + quote(out.string()) + " 2>" +
                                quote(err.string());
    const int status = std::system(command.c_str());
    Result r;
    r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.out = slurp(out);
    r.err = slurp(err);
    fs::remove(out);
    fs::remove(err);
    return r;
  }

  fs::path write_scene(const std::string& name, const std::string& text) {
    const fs::path path = dir_ / name;
    std::ofstream(path) << text;
    return path;
  }

  static json tiny() {
    return json::parse(R"({
      "box": {"L": 4},
      "rods": {"count": 3},
      "beads": {"count": 20},
      "time": {"duration": 0.002, "output_interval": 0.001}
    })");
  }

  // Everything in dir_ except the scene files and the captured output.
  std::vector<std::string> leftovers() const {
    std::vector<std::string> names;
    for (const auto& entry : fs::directory_iterator(dir_)) {
      const std::string name = entry.path().filename().string();
      if (entry.path().extension() != ".json")
        names.push_back(name);
    }
    return names;
  }

  // A bad scene: exit 2, stderr naming the file, the path and the allowed range, no output.
  void expect_rejected(const std::string& file, const json& scene, const std::string& path,
                       const std::string& allowed) {
    SCOPED_TRACE(file + ": " + scene.dump());
    write_scene(file, scene.dump(2));
    const Result r = run("simulate " + quote(file) + " -o out.h5 --quiet");
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_NE(r.err.find(file), std::string::npos) << "no file name in: " << r.err;
    EXPECT_NE(r.err.find(path), std::string::npos) << "no path " << path << " in: " << r.err;
    EXPECT_NE(r.err.find(allowed), std::string::npos) << "no '" << allowed << "' in: " << r.err;
    for (const char* name : {"out.h5", "out.h5.partial", "out.h5.ckpt"})
      EXPECT_FALSE(fs::exists(dir_ / name)) << name << " left behind";
    EXPECT_TRUE(leftovers().empty()) << "left behind: " << leftovers().front();
  }

  fs::path dir_;
};

} // namespace

TEST_F(Cli, BadScenesExitTwoNameTheProblemAndWriteNothing) {
  json s;
  s = tiny(), s["plates"]["gap"] = -1.0;
  expect_rejected("negative_gap.json", s, "/plates/gap", "(0, 1000] mm");
  s = tiny(), s["materials"]["rod_plate"]["e"] = 1.2;
  expect_rejected("restitution.json", s, "/materials/rod_plate/e", "[0, 1]");
  s = tiny(), s["plates"]["gap"] = 1.05;
  expect_rejected("thin_gap.json", s, "/plates/gap", "1.1");
  s = tiny(), s["bead"]["diameter"] = "0.8";
  expect_rejected("string_diameter.json", s, "/bead/diameter", "(0, 100] mm");
  s = tiny(), s["rods"]["count"] = 2.5;
  expect_rejected("float_count.json", s, "/rods/count", "[0, 1e+07]");
  s = tiny(), s["noise"]["mode"] = "sometimes";
  expect_rejected("noise_mode.json", s, "/noise/mode", "\"set\" \"add\"");
  s = tiny(), s["rods"]["count"] = 500;
  expect_rejected("crowded.json", s, "/rods/count", "0.85");
  s = tiny(), s["box"]["L"] = 3;
  expect_rejected("small_box.json", s, "/box/L", "allowed >=");
  s = tiny(), s["time"]["duration"] = 0.0015;
  expect_rejected("duration.json", s, "/time/duration", "multiple");
  s = tiny(), s["plates"]["wobble"] = true;
  expect_rejected("unknown_key.json", s, "/plates/wobble", "unknown key");
}

TEST_F(Cli, BadOverrideExitsTwoAndWritesNothing) {
  write_scene("good.json", tiny().dump());
  const Result r = run("simulate good.json -o out.h5 --set plates.gap=0.5 --quiet");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("good.json"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("/plates/gap"), std::string::npos) << r.err;
  EXPECT_TRUE(leftovers().empty());
}

TEST_F(Cli, InvalidJsonAndMissingFileExitTwo) {
  write_scene("broken.json", "{\"box\": {\"L\": 4,}");
  Result r = run("simulate broken.json -o out.h5");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("broken.json"), std::string::npos) << r.err;
  r = run("simulate nowhere.json -o out.h5");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("nowhere.json"), std::string::npos) << r.err;
  EXPECT_TRUE(leftovers().empty());
}

TEST_F(Cli, UsageErrorsExitTwo) {
  write_scene("good.json", tiny().dump());
  Result r = run("simulate good.json -o out.h5 --frobnicate");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--frobnicate"), std::string::npos) << r.err;
  r = run("simulate good.json"); // no -o
  EXPECT_EQ(r.code, 2);
  r = run("simulate -o out.h5"); // no scene
  EXPECT_EQ(r.code, 2);
  r = run("simulate good.json -o"); // -o without its value
  EXPECT_EQ(r.code, 2);
  r = run("no-such-verb");
  EXPECT_EQ(r.code, 2);
  r = run("");
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(leftovers().empty());
}

// The scene file named by an absolute path from another directory: the message names it whole.
TEST_F(Cli, BadSceneByAbsolutePath) {
  json s = tiny();
  s["plates"]["gap"] = -1.0;
  const std::string path = write_scene("negative_gap.json", s.dump()).string();
  const Result r = run("simulate " + quote(path) + " -o out.h5 --quiet");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find(path), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("/plates/gap"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("(0, 1000] mm"), std::string::npos) << r.err;
  EXPECT_TRUE(leftovers().empty());
}

TEST_F(Cli, HelpExitsZeroWithUsage) {
  Result r = run("simulate --help");
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("usage: rodbead simulate"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("--set"), std::string::npos) << r.out;
  r = run("simulate -h");
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("usage:"), std::string::npos);
  r = run("--help");
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("usage: rodbead"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("simulate"), std::string::npos) << r.out;
  r = run("bench --help");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("usage"), std::string::npos) << r.out;
  EXPECT_TRUE(leftovers().empty());
}

TEST_F(Cli, BenchRunsEachSceneAtItsDefaultStep) {
  // The bench times every scene at the time step a run of it gets by default (docs/scene.md):
  // 5 us for beads alone, 4 us with rods; --steps and --warmup count steps.
  for (const auto& [scene, dt] :
       {std::pair{"beads_only_L14", 5e-6}, std::pair{"flock_L14", 4e-6}}) {
    const Result r = run(std::string("bench --scene ") + scene + " --warmup 0 --steps 3");
    ASSERT_EQ(r.code, 0) << r.err;
    const json line = json::parse(r.out, nullptr, false);
    ASSERT_FALSE(line.is_discarded()) << r.out;
    EXPECT_EQ(line["scene"], scene);
    EXPECT_DOUBLE_EQ(line["dt"].get<double>(), dt) << scene;
    EXPECT_EQ(line["steps"], 3) << scene;
    EXPECT_GT(line["sphere_steps_per_s_per_core"].get<double>(), 0) << scene;
  }
  EXPECT_NE(run("bench --scene flock_L14 --steps 0").code, 0);
  EXPECT_NE(run("bench --scene no_such_scene --steps 1").code, 0);
}

TEST_F(Cli, BuildInfoIsJsonWithIdentity) {
  const Result r = run("simulate --build-info");
  EXPECT_EQ(r.code, 0);
  const json info = json::parse(r.out, nullptr, false);
  ASSERT_FALSE(info.is_discarded()) << r.out;
  ASSERT_TRUE(info.contains("identity")) << r.out;
  EXPECT_TRUE(info["identity"].is_string());
  EXPECT_EQ(info["identity"].get<std::string>().size(), 64u) << r.out; // sha256 hex
}

TEST_F(Cli, CheckValidatesAndWritesNothing) {
  write_scene("good.json", tiny().dump());
  const Result r = run("simulate good.json --check");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("rods 3, beads 20"), std::string::npos) << r.out;
  EXPECT_TRUE(leftovers().empty());
}

TEST_F(Cli, TinySceneRunsToACompleteFile) {
  write_scene("tiny.json", tiny().dump());
  const Result r = run("simulate tiny.json -o out.h5 --quiet --set seed=3");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::exists(dir_ / "out.h5"));
  EXPECT_GT(fs::file_size(dir_ / "out.h5"), 0u);
  EXPECT_FALSE(fs::exists(dir_ / "out.h5.partial"));
  EXPECT_FALSE(fs::exists(dir_ / "out.h5.ckpt"));
  EXPECT_FALSE(fs::exists(dir_ / "out.h5.ckpt.tmp"));
}

TEST_F(Cli, StopAfterLeavesPartialAndCheckpointThenResumeCompletes) {
  write_scene("tiny.json", tiny().dump());
  Result r = run("simulate tiny.json -o out.h5 --quiet --stop-after 2 --checkpoint-every 1");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "out.h5"));
  EXPECT_TRUE(fs::exists(dir_ / "out.h5.partial"));
  EXPECT_TRUE(fs::exists(dir_ / "out.h5.ckpt"));
  r = run("simulate tiny.json -o out.h5 --quiet --resume");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::exists(dir_ / "out.h5"));
  EXPECT_FALSE(fs::exists(dir_ / "out.h5.partial"));
  EXPECT_FALSE(fs::exists(dir_ / "out.h5.ckpt"));
}

TEST_F(Cli, ResumeWithoutCheckpointFails) {
  write_scene("tiny.json", tiny().dump());
  const Result r = run("simulate tiny.json -o out.h5 --quiet --resume");
  EXPECT_NE(r.code, 0);
  EXPECT_FALSE(fs::exists(dir_ / "out.h5"));
}
