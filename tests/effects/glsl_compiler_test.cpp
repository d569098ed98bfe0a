// The runtime GLSL compiler: the built-in shaders compile; includes resolve inside the shader
// folder and nowhere else; defines reach the shader; errors name file:line.
#include "effects/vulkan/glsl_compiler.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/error.h"
#include "support/temp_dir.h"

namespace fxt::vk::glsl_compiler_test {
namespace {

using ::testing::HasSubstr;

constexpr const char* kMain = R"(#version 460
#extension GL_GOOGLE_include_directive : require
#include "lib/value.glsl"
layout(local_size_x = 1) in;
layout(set = 0, binding = 0) buffer Out { float v[]; } o;
void main() { o.v[0] = VALUE; }
)";

// The error text of compiling `path` under `root`.
std::string compileError(const GlslCompiler& compiler, const std::string& path) {
  try {
    (void)compiler.compile(path);
  } catch (const Error& e) {
    return e.what();
  }
  ADD_FAILURE() << path << " compiled";
  return {};
}

TEST(GlslCompiler, EveryBuiltinShaderCompiles) {
  const GlslCompiler compiler;
  int count = 0;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(compiler.root())) {
    if (entry.path().extension() != ".comp") continue;
    const auto rel = entry.path().lexically_relative(compiler.root());
    const CompiledShader shader = compiler.compile(rel);
    EXPECT_GT(shader.spirv.size(), 5u) << rel;
    EXPECT_EQ(shader.spirv[0], 0x07230203u) << rel << ": not SPIR-V";  // the magic number
    ++count;
  }
  EXPECT_GE(count, 4);
}

TEST(GlslCompiler, IncludesResolveInsideTheShaderFolder) {
  testing::TempDir dir;
  dir.write("fx/main.comp", kMain);
  dir.write("fx/lib/value.glsl", "#define VALUE 2.0\n");
  const GlslCompiler compiler(dir.path());
  const CompiledShader shader = compiler.compile("fx/main.comp");
  ASSERT_EQ(shader.sources.size(), 2u);
  EXPECT_EQ(shader.sources[1].filename(), "value.glsl");

  // From the root, too: "lib/value.glsl" is found under the root when not beside the includer.
  dir.write("other/main.comp", kMain);
  std::filesystem::create_directories(dir / "lib");
  dir.write("lib/value.glsl", "#define VALUE 3.0\n");
  EXPECT_NO_THROW((void)compiler.compile("other/main.comp"));
}

// A compile it made before comes back without glslang, but only while every file it read still
// reads the same: an edited include or main file, or other defines, compile again.
TEST(GlslCompiler, RemembersACompileUntilAFileItReadChanges) {
  testing::TempDir dir;
  dir.write("fx/main.comp", kMain);
  dir.write("fx/lib/value.glsl", "#define VALUE 2.0\n");
  const GlslCompiler compiler(dir.path());
  const CompiledShader first = compiler.compile("fx/main.comp");
  const CompiledShader again = compiler.compile("fx/main.comp");
  EXPECT_EQ(again.spirv, first.spirv);
  EXPECT_EQ(again.sources, first.sources);

  dir.write("fx/lib/value.glsl", "#define VALUE 5.0\n");  // same length, other value
  const CompiledShader edited = compiler.compile("fx/main.comp");
  EXPECT_NE(edited.spirv, first.spirv) << "an edited include must compile again";

  dir.write("fx/lib/value.glsl", "#define VALUE 2.0\n");
  EXPECT_EQ(compiler.compile("fx/main.comp").spirv, first.spirv);

  dir.write("fx/main.comp", std::string(kMain).replace(std::string(kMain).find("VALUE;"), 6, "VALUE + 1.0;"));
  EXPECT_NE(compiler.compile("fx/main.comp").spirv, first.spirv) << "an edited main file must compile again";

  std::filesystem::remove(dir / "fx/lib/value.glsl");
  EXPECT_THAT(compileError(compiler, "fx/main.comp"), HasSubstr("value.glsl")) << "a removed include is an error again";
}

TEST(GlslCompiler, AnIncludeOutsideTheFolderIsRefused) {
  testing::TempDir dir;
  dir.write("outside.glsl", "#define VALUE 1.0\n");
  dir.write(
      "shaders/main.comp",
      std::string(kMain).replace(std::string(kMain).find("lib/value.glsl"), 14, "../outside.glsl"));
  const GlslCompiler compiler(dir / "shaders");
  EXPECT_THAT(compileError(compiler, "main.comp"), HasSubstr("inside the shader folder only"));
  EXPECT_THAT(compileError(compiler, "../outside.glsl"), HasSubstr("outside the shader folder"));
}

TEST(GlslCompiler, DefinesComeBeforeTheSource) {
  testing::TempDir dir;
  dir.write("main.comp", R"(#version 460
layout(local_size_x = 1) in;
layout(set = 0, binding = 0) buffer Out { float v[]; } o;
void main() { o.v[0] = VALUE; }
)");
  const GlslCompiler compiler(dir.path());
  EXPECT_THAT(compileError(compiler, "main.comp"), HasSubstr("VALUE"));
  EXPECT_NO_THROW((void)compiler.compile("main.comp", {{"VALUE", "4.0"}}));
}

TEST(GlslCompiler, ErrorsNameFileAndLine) {
  testing::TempDir dir;
  dir.write("fx/main.comp", kMain);
  dir.write("fx/lib/value.glsl", "#define VALUE 2.0\nfloat broken( {\n");
  const GlslCompiler compiler(dir.path());
  const std::string included = compileError(compiler, "fx/main.comp");
  EXPECT_THAT(included, HasSubstr((dir / "fx/lib/value.glsl").string() + ":2: error:")) << included;

  dir.write("fx/lib/value.glsl", "#define VALUE undeclaredThing\n");
  const std::string inMain = compileError(compiler, "fx/main.comp");
  EXPECT_THAT(inMain, HasSubstr((dir / "fx/main.comp").string() + ":6: error:")) << inMain;
  EXPECT_THAT(inMain, HasSubstr("undeclaredThing"));
}

TEST(GlslCompiler, MissingFolderOrFileIsAnError) {
  testing::TempDir dir;
  EXPECT_THROW(GlslCompiler(dir / "nope"), Error);
  const GlslCompiler compiler(dir.path());
  EXPECT_THAT(compileError(compiler, "missing.comp"), HasSubstr("no such shader"));
}

}  // namespace
}  // namespace fxt::vk::glsl_compiler_test
