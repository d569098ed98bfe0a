// GLSL -> SPIR-V at run time with glslang, so that `--shaders DIR` can point fxtruth at an
// edited copy of shaders/ and the same run scores it. #include "..." resolves inside the shader
// folder only; every compile error comes back as "file:line: message".
#pragma once

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <mutex>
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
  // A shader compiled before with the same defines, from files that still read the same, is
  // not compiled again (a sweep builds the same passes for every row).
  [[nodiscard]] CompiledShader compile(const std::filesystem::path& relativePath,
                                       const std::vector<ShaderDefine>& defines = {}) const;

 private:
  // What this compiler made, with the text of every file each one read.
  class Memo {
   public:
    [[nodiscard]] std::optional<CompiledShader> find(const std::filesystem::path& path, const std::string& preamble,
                                                     const std::string& source) const;
    void add(std::string preamble, std::vector<std::string> texts, const CompiledShader& shader);

   private:
    struct Entry {
      std::string preamble;
      std::vector<std::string> texts;  // texts[i] was read from shader.sources[i]
      CompiledShader shader;
    };
    mutable std::mutex mutex_;
    std::vector<Entry> entries_;
  };

  std::filesystem::path root_;
  std::chrono::duration<double> timeout_;
  std::shared_ptr<Memo> memo_ = std::make_shared<Memo>();
};

}  // namespace fxt::vk
