#include "effects/vulkan/glsl_compiler.h"

#include <fmt/format.h>
#include <glslang/Public/ResourceLimits.h>
#include <glslang/Public/ShaderLang.h>
#include <glslang/SPIRV/GlslangToSpv.h>

#include <fstream>
#include <memory>
#include <mutex>
#include <regex>
#include <sstream>

#include "core/error.h"
#include "effects/vulkan/shader_timeout.h"

namespace fxt::vk {

namespace {

// glslang keeps process-wide tables: initialize once, before the first compile, from any thread.
void initializeGlslang() {
  static std::once_flag once;
  std::call_once(once, [] {
    glslang::InitializeProcess();
    std::atexit([] { glslang::FinalizeProcess(); });
  });
}

std::string readText(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw makeError("{}: cannot read the shader", path.string());
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

bool inside(const std::filesystem::path& root, const std::filesystem::path& path) {
  const auto rel = path.lexically_relative(root);
  return !rel.empty() && *rel.begin() != "..";
}

// Resolves #include "name" against the including file's folder, then the shader root, and
// refuses anything that lands outside the root.
class RootedIncluder : public glslang::TShader::Includer {
 public:
  explicit RootedIncluder(std::filesystem::path root) : root_(std::move(root)) {}

  IncludeResult* includeLocal(const char* name, const char* includer, std::size_t) override {
    const std::filesystem::path from = std::filesystem::path(includer).parent_path();
    for (const auto& base : {from, root_}) {
      const auto candidate = std::filesystem::weakly_canonical(base / name);
      if (!inside(root_, candidate) || !std::filesystem::is_regular_file(candidate)) continue;
      sources.push_back(candidate);
      auto text = std::make_unique<std::string>(readText(candidate));
      texts.push_back(*text);
      auto* result = new IncludeResult(candidate.string(), text->data(), text->size(), text.get());
      text.release();  // owned by the result until releaseInclude
      return result;
    }
    // glslang goes on to includeSystem() for the same name: the reason is reported there.
    localFailure_ = fmt::format(
        "cannot include \"{}\": no such file beside {} or in {} (includes "
        "resolve inside the shader folder only)",
        name, includer, root_.string());
    return nullptr;
  }

  // Only reached after includeLocal() failed ("name"), or for <name>, which shaders never use.
  IncludeResult* includeSystem(const char* name, const char*, std::size_t) override {
    std::string message = localFailure_.empty()
                              ? fmt::format(
                                    "#include <{}>: use quotes; shaders include files "
                                    "of their own folder",
                                    name)
                              : localFailure_;
    localFailure_.clear();
    return fail(std::move(message));
  }

  void releaseInclude(IncludeResult* result) override {
    if (!result) return;
    delete static_cast<std::string*>(result->userData);
    delete result;
  }

  std::vector<std::filesystem::path> sources;
  std::vector<std::string> texts;  // what each of `sources` held when it was read

 private:
  IncludeResult* fail(std::string message) {
    auto text = std::make_unique<std::string>(std::move(message));
    auto* result = new IncludeResult("", text->data(), text->size(), text.get());
    text.release();
    return result;
  }

  std::filesystem::path root_;
  std::string localFailure_;
};

// glslang writes "ERROR: /path/file.comp:12: 'x' : undeclared identifier"; compilers and
// editors agree on "/path/file.comp:12: error: 'x' : undeclared identifier".
std::string reformatLog(const std::string& log) {
  static const std::regex located(R"(^(ERROR|WARNING): (.+?):(\d+): (.*)$)");
  static const std::regex summary(
      R"(^ERROR: \d+ compilation errors?\..*$|^ERROR: Linking.*failed\.?$)");
  std::istringstream in(log);
  std::string out;
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || std::regex_match(line, summary)) continue;
    std::smatch m;
    if (std::regex_match(line, m, located)) {
      const std::string severity = m[1] == "ERROR" ? "error" : "warning";
      line = fmt::format("{}:{}: {}: {}", m[2].str(), m[3].str(), severity, m[4].str());
    }
    out += (out.empty() ? "" : "\n") + line;
  }
  return out;
}

}  // namespace

std::filesystem::path builtinShaderDir() { return FXTRUTH_SHADER_DIR; }

GlslCompiler::GlslCompiler(std::filesystem::path shaderRoot, std::optional<double> timeoutSeconds)
    : timeout_(shaderTimeout(timeoutSeconds)) {
  std::error_code ec;
  if (!std::filesystem::is_directory(shaderRoot, ec)) {
    throw makeError("--shaders {}: not a folder", shaderRoot.string());
  }
  root_ = std::filesystem::canonical(shaderRoot);
}

CompiledShader GlslCompiler::compile(const std::filesystem::path& relativePath,
                                     const std::vector<ShaderDefine>& defines) const {
  initializeGlslang();
  const auto path = std::filesystem::weakly_canonical(root_ / relativePath);
  if (!inside(root_, path)) {
    throw makeError("shader {}: outside the shader folder {}", relativePath.string(),
                    root_.string());
  }
  if (!std::filesystem::is_regular_file(path)) {
    throw makeError("{}: no such shader (shader folder {})", path.string(), root_.string());
  }
  const std::string source = readText(path);
  const std::string name = path.string();

  std::string preamble;
  for (const auto& d : defines) preamble += fmt::format("#define {} {}\n", d.name, d.value);
  if (std::optional<CompiledShader> known = memo_->find(path, preamble, source)) return *std::move(known);

  const Watchdog watchdog(timeout_, fmt::format("glslang compiling shader {}", name));
  glslang::TShader shader(EShLangCompute);
  const char* text = source.c_str();
  const int length = static_cast<int>(source.size());
  const char* names = name.c_str();
  shader.setStringsWithLengthsAndNames(&text, &length, &names, 1);
  shader.setPreamble(preamble.c_str());
  shader.setEnvInput(glslang::EShSourceGlsl, EShLangCompute, glslang::EShClientVulkan, 100);
  shader.setEnvClient(glslang::EShClientVulkan, glslang::EShTargetVulkan_1_3);
  shader.setEnvTarget(glslang::EShTargetSpv, glslang::EShTargetSpv_1_6);
  RootedIncluder includer(root_);
  const auto messages = static_cast<EShMessages>(EShMsgSpvRules | EShMsgVulkanRules);
  if (!shader.parse(GetDefaultResources(), 460, false, messages, includer)) {
    throw makeError("shader compile failed:\n{}", reformatLog(shader.getInfoLog()));
  }
  glslang::TProgram program;
  program.addShader(&shader);
  if (!program.link(messages)) {
    throw makeError("shader link failed: {}:\n{}", name, reformatLog(program.getInfoLog()));
  }

  CompiledShader out;
  spv::SpvBuildLogger logger;
  glslang::SpvOptions options;
  options.validate = true;
  glslang::GlslangToSpv(*program.getIntermediate(EShLangCompute), out.spirv, &logger, &options);
  if (const std::string messagesText = logger.getAllMessages(); out.spirv.empty()) {
    throw makeError("shader {}: SPIR-V generation failed: {}", name, messagesText);
  }
  out.sources.push_back(path);
  out.sources.insert(out.sources.end(), includer.sources.begin(), includer.sources.end());
  std::vector<std::string> texts{source};
  texts.insert(texts.end(), includer.texts.begin(), includer.texts.end());
  memo_->add(preamble, std::move(texts), out);
  return out;
}

std::optional<CompiledShader> GlslCompiler::Memo::find(const std::filesystem::path& path, const std::string& preamble,
                                                       const std::string& source) const {
  const std::lock_guard lock(mutex_);
  for (const Entry& e : entries_) {
    if (e.shader.sources.front() != path || e.preamble != preamble || e.texts.front() != source) continue;
    // Every file it included must still read the same: a test (or an editor) may change one.
    bool same = true;
    for (std::size_t i = 1; i < e.texts.size() && same; ++i) {
      std::error_code ec;
      same = std::filesystem::is_regular_file(e.shader.sources[i], ec) && readText(e.shader.sources[i]) == e.texts[i];
    }
    if (same) return e.shader;
  }
  return std::nullopt;
}

void GlslCompiler::Memo::add(std::string preamble, std::vector<std::string> texts, const CompiledShader& shader) {
  const std::lock_guard lock(mutex_);
  entries_.push_back({std::move(preamble), std::move(texts), shader});
}

}  // namespace fxt::vk
