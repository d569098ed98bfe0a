// The compute pipelines a process has made, by everything that defines one: a sweep builds the
// same few passes for every row (the default run: 364 pipelines, 36 different ones), and
// lavapipe compiles each one afresh, pipeline cache or not (1.4 s of a 20 s cold run).
#pragma once

#include <cstddef>
#include <functional>
#include <list>
#include <memory>
#include <mutex>
#include <string>
#include <unordered_map>

#include "effects/vulkan/vk_handle.h"

namespace fxt::vk {

class PipelineMemo {
 public:
  struct Objects {
    UniqueDescriptorSetLayout setLayout;
    UniquePipelineLayout layout;
    UniquePipeline pipeline;
  };

  // Keeps the `capacity` pipelines used last (each holds its compiled code).
  explicit PipelineMemo(std::size_t capacity = 128);

  // The objects made for `key` (its exact bytes, not a hash: SPIR-V, specialization and
  // layout), made by `make` when there are none. Thread-safe; `make` runs under the lock,
  // so two threads asking for one pipeline compile it once. What `make` throws is not kept.
  [[nodiscard]] std::shared_ptr<const Objects> find(const std::string& key, const std::function<Objects()>& make);

  [[nodiscard]] std::size_t made() const;   // calls of `make`
  [[nodiscard]] std::size_t found() const;  // calls answered without it
  void clear();

 private:
  using Entry = std::pair<std::string, std::shared_ptr<const Objects>>;
  std::size_t capacity_;
  mutable std::mutex mutex_;
  std::list<Entry> recent_;  // the most recently used first
  std::unordered_map<std::string, std::list<Entry>::iterator> index_;
  std::size_t made_ = 0, found_ = 0;
};

}  // namespace fxt::vk
