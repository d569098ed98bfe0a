// The gate's refusals, as a user meets them: `fxtruth --shaders COPY shade ...` on a copy of
// shaders/ with one edit from tests/shader_edits/ (format: its README.md). A shader that never
// writes its output, writes NaN or inf, does not compile, or runs or compiles past the shader
// timeout ends the run with exit code 2 and a message naming the shader and pass; a harmless
// edit runs through.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "support/run_binary.h"

namespace fxt::shader_edit_test {
namespace {

using ::testing::HasSubstr;

std::filesystem::path editDir() { return testing::sourceDir() / "tests" / "shader_edits"; }

struct ShaderEdit {
  std::string name;  // the file's stem
  std::string effect, args, shader, find, replace;
  std::vector<std::string> env, expect;
  int exitCode = -1;
};

std::string unescape(const std::string& text) {
  std::string out;
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] == '\\' && i + 1 < text.size() && text[i + 1] == 'n') {
      out += '\n';
      ++i;
    } else {
      out += text[i];
    }
  }
  return out;
}

ShaderEdit readEdit(const std::filesystem::path& path) {
  ShaderEdit e;
  e.name = path.stem().string();
  std::ifstream in(path);
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    const auto colon = line.find(':');
    if (colon == std::string::npos) {
      ADD_FAILURE() << path << ": no key in '" << line << "'";
      continue;
    }
    const std::string key = line.substr(0, colon);
    std::string value = line.substr(colon + 1);
    if (!value.empty() && value[0] == ' ') value.erase(0, 1);
    if (key == "effect") e.effect = value;
    else if (key == "args") e.args = value;
    else if (key == "shader") e.shader = value;
    else if (key == "find") e.find = unescape(value);
    else if (key == "replace") e.replace = unescape(value);
    else if (key == "env") e.env.push_back(value);
    else if (key == "exit") e.exitCode = std::stoi(value);
    else if (key == "expect") e.expect.push_back(value);
    else ADD_FAILURE() << path << ": unknown key '" << key << "'";
  }
  return e;
}

std::vector<std::string> editNames() {
  std::vector<std::string> names;
  for (const auto& entry : std::filesystem::directory_iterator(editDir())) {
    if (entry.path().extension() == ".edit") names.push_back(entry.path().stem().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

std::string replaceAll(std::string text, const std::string& from, const std::string& to) {
  for (auto at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size())) {
    text.replace(at, from.size(), to);
  }
  return text;
}

class ShaderEditTest : public ::testing::TestWithParam<std::string> {};

TEST_P(ShaderEditTest, EndsAsTheEditSays) {
  const ShaderEdit e = readEdit(editDir() / (GetParam() + ".edit"));
  ASSERT_TRUE(e.effect == "mb" || e.effect == "ao") << e.effect;
  ASSERT_FALSE(e.shader.empty());
  ASSERT_FALSE(e.find.empty());
  ASSERT_NE(e.exitCode, -1);
  ASSERT_FALSE(e.expect.empty());

  testing::TempDir dir;
  const auto copy = dir / "shaders";
  std::filesystem::copy(testing::sourceDir() / "shaders", copy,
                        std::filesystem::copy_options::recursive);
  const auto file = copy / e.shader;
  std::ifstream in(file);
  ASSERT_TRUE(in) << file;
  std::stringstream text;
  text << in.rdbuf();
  in.close();
  std::string source = text.str();
  const auto at = source.find(e.find);
  ASSERT_NE(at, std::string::npos) << "shaders/" << e.shader << " no longer holds '" << e.find
                                   << "': update " << GetParam() << ".edit";
  source.replace(at, e.find.size(), e.replace);
  std::ofstream(file, std::ios::trunc) << source;
  // The line the replacement ends on, 1-based.
  const auto lastLine = 1 +
                        std::count(source.begin(), source.begin() + static_cast<long>(at), '\n') +
                        std::count(e.replace.begin(), e.replace.end(), '\n');

  std::string env;
  for (const auto& v : e.env) env += v + " ";
  const auto out = dir / "out";
  const testing::CommandResult r =
      testing::runFxtruth(dir,
                          "--shaders " + copy.string() + " shade " + e.effect +
                              " cornell-box --resolution 32 18 --runs 1 " + e.args + " -o " +
                              out.string(),
                          env);
  EXPECT_EQ(r.exitCode, e.exitCode) << r.output;
  const std::string canonical = std::filesystem::canonical(file).string();
  for (const auto& expected : e.expect) {
    const std::string wanted =
        replaceAll(replaceAll(expected, "{file}", canonical), "{line}", std::to_string(lastLine));
    EXPECT_THAT(r.output, HasSubstr(wanted)) << GetParam();
  }
  // A refused shader leaves no result behind to be scored by mistake.
  const bool wrote = std::filesystem::exists(out) && !std::filesystem::is_empty(out);
  EXPECT_EQ(wrote, e.exitCode == 0) << GetParam();
}

INSTANTIATE_TEST_SUITE_P(Corpus, ShaderEditTest, ::testing::ValuesIn(editNames()),
                         [](const auto& edit) { return edit.param; });

}  // namespace
}  // namespace fxt::shader_edit_test
