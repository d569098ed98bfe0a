#include "effects/vulkan/pipeline_memo.h"

#include "core/error.h"

namespace fxt::vk {

PipelineMemo::PipelineMemo(std::size_t capacity) : capacity_(capacity) { FXT_CHECK(capacity_ >= 1); }

std::shared_ptr<const PipelineMemo::Objects> PipelineMemo::find(const std::string& key,
                                                                const std::function<Objects()>& make) {
  const std::lock_guard lock(mutex_);
  if (const auto it = index_.find(key); it != index_.end()) {
    recent_.splice(recent_.begin(), recent_, it->second);
    ++found_;
    return it->second->second;
  }
  auto objects = std::make_shared<const Objects>(make());
  ++made_;
  recent_.emplace_front(key, objects);
  index_.emplace(key, recent_.begin());
  if (recent_.size() > capacity_) {
    // Whoever still holds the evicted pipeline keeps it alive until it lets go.
    index_.erase(recent_.back().first);
    recent_.pop_back();
  }
  return objects;
}

std::size_t PipelineMemo::made() const {
  const std::lock_guard lock(mutex_);
  return made_;
}

std::size_t PipelineMemo::found() const {
  const std::lock_guard lock(mutex_);
  return found_;
}

void PipelineMemo::clear() {
  const std::lock_guard lock(mutex_);
  index_.clear();
  recent_.clear();
}

}  // namespace fxt::vk
