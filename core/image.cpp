#include "core/image.h"

#include <algorithm>

#include "core/error.h"

namespace fxt {

namespace {
constexpr int kMaxSide = 65536;
}

Image::Image(int width, int height) : width_(width), height_(height) {
  if (width <= 0 || height <= 0 || width > kMaxSide || height > kMaxSide) {
    throw makeError("image size {}x{} is out of range (each side must be 1..{})", width, height,
                    kMaxSide);
  }
}

std::size_t Image::slot(const std::string& name) const {
  auto it = std::find(names_.begin(), names_.end(), name);
  return static_cast<std::size_t>(it - names_.begin());
}

std::span<float> Image::addChannel(const std::string& name, float value) {
  FXT_CHECK_MSG(width_ > 0 && height_ > 0, "channel '{}' added to an empty image", name);
  std::size_t i = slot(name);
  if (i == names_.size()) {
    names_.push_back(name);
    planes_.emplace_back(pixelCount(), value);
  } else {
    std::fill(planes_[i].begin(), planes_[i].end(), value);
  }
  return planes_[i];
}

bool Image::hasChannel(const std::string& name) const { return slot(name) < names_.size(); }

std::span<float> Image::channel(const std::string& name) {
  const auto& self = *this;
  auto view = self.channel(name);
  return {const_cast<float*>(view.data()), view.size()};
}

std::span<const float> Image::channel(const std::string& name) const {
  std::size_t i = slot(name);
  if (i == names_.size()) {
    std::string have;
    for (const auto& n : names_) have += (have.empty() ? "" : ", ") + n;
    throw makeError("image has no channel '{}' (it has: {})", name, have.empty() ? "none" : have);
  }
  return planes_[i];
}

}  // namespace fxt
