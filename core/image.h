// Image: a width x height grid of named float planes ("color.R", "gbuffer.Z", "ao.V"), plus
// string metadata that travels into EXR headers. Row 0 is the top row.
#pragma once

#include <cstddef>
#include <map>
#include <span>
#include <string>
#include <vector>

namespace fxt {

class Image {
 public:
  Image() = default;
  // Throws fxt::Error for sizes that are zero, negative or absurd (over 65536 per side).
  Image(int width, int height);

  [[nodiscard]] int width() const { return width_; }
  [[nodiscard]] int height() const { return height_; }
  [[nodiscard]] std::size_t pixelCount() const {
    return static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_);
  }

  // Adds a channel filled with `value` (or returns the existing one, refilled).
  std::span<float> addChannel(const std::string& name, float value = 0.0f);
  [[nodiscard]] bool hasChannel(const std::string& name) const;
  // Throws fxt::Error naming the channel and the ones that exist when it is missing.
  [[nodiscard]] std::span<float> channel(const std::string& name);
  [[nodiscard]] std::span<const float> channel(const std::string& name) const;
  // Channel names in insertion order (the order they are written to files).
  [[nodiscard]] const std::vector<std::string>& channelNames() const { return names_; }

  [[nodiscard]] float at(const std::string& name, int x, int y) const {
    return channel(name)[index(x, y)];
  }
  [[nodiscard]] std::size_t index(int x, int y) const {
    return static_cast<std::size_t>(y) * static_cast<std::size_t>(width_) +
           static_cast<std::size_t>(x);
  }

  std::map<std::string, std::string>& metadata() { return metadata_; }
  [[nodiscard]] const std::map<std::string, std::string>& metadata() const { return metadata_; }

 private:
  [[nodiscard]] std::size_t slot(const std::string& name) const;

  int width_ = 0;
  int height_ = 0;
  std::vector<std::string> names_;
  std::vector<std::vector<float>> planes_;
  std::map<std::string, std::string> metadata_;
};

}  // namespace fxt
