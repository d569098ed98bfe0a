// GLSL -> SPIR-V at run time with glslang, so that `--shaders DIR` can point fxtruth at an
// edited copy of shaders/ and the same run scores it. #include "..." resolves inside the shader
// folder only; every compile error comes back as "file:line: message".
#pragma once

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace fxt::vk {

// The shaders/ folder of the source tree this build came from.
[[nodiscard]] std::filesystem::path builtinShaderDir();

struct ShaderDefine {
  std::string name;
  std::string value = "1";
};

struct CompiledShader {
  std::vector<std::uint32_t> spirv;
  std::vector<std::filesystem::path> sources;  // the shader and every file it included
};

class GlslCompiler {
 public:
  // Throws fxt::Error when `shaderRoot` is not a folder. A compile still running after
  // `timeoutSeconds` (unset: $FXTRUTH_SHADER_TIMEOUT_S, else 60 s) ends the process with exit
  // code 2 (shader_timeout.h): a preprocessor can be made to expand without end.
  explicit GlslCompiler(std::filesystem::path shaderRoot = builtinShaderDir(),
                        std::optional<double> timeoutSeconds = std::nullopt);

  [[nodiscard]] const std::filesystem::path& root() const { return root_; }

  // Compiles the compute shader at `relativePath` under the root (e.g.
  // "motionblur/tile_max.comp") for Vulkan 1.3, with `defines` before its first line. Throws
  // fxt::Error whose message has one "path:line: error: ..." line per glslang diagnostic.
  [[nodiscard]] CompiledShader compile(const std::filesystem::path& relativePath,
                                       const std::vector<ShaderDefine>& defines = {}) const;

 private:
  std::filesystem::path root_;
  std::chrono::duration<double> timeout_;
};

}  // namespace fxt::vk
