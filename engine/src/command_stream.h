#pragma once
#include <cstdint>
#include <initializer_list>
#include <string>
#include <vector>

#include "buffer.h"
#include "compute_pipeline.h"
#include "copvk/engine/context.h"

namespace copvk {

// Records dispatches into one command buffer of copvk's own pool, then submits it and waits on
// copvk's fence. Every dispatch is followed by a full compute/transfer memory barrier, which is
// what the renderer's chain of dependent passes needs. Optional GPU timestamps label each
// dispatch so benchmarks can show where the time goes.
class CommandStream {
 public:
  explicit CommandStream(const Context& context, bool timestamps = false);
  ~CommandStream();
  CommandStream(const CommandStream&) = delete;
  CommandStream& operator=(const CommandStream&) = delete;

  void begin();
  // Sets the first `bytes` of the buffer (a multiple of 4) to `value`, 32 bits at a time.
  void fill(const Buffer& buffer, std::uint32_t value, std::size_t bytes);
  void copy(const Buffer& from, const Buffer& to, std::size_t bytes);
  void dispatch(const ComputePipeline& pipeline, std::initializer_list<const Buffer*> buffers,
                const void* push_constants, std::uint32_t groups_x, std::uint32_t groups_y = 1,
                std::uint32_t groups_z = 1);
  // Like dispatch, with the workgroup counts read on the device from `args` (3 uints at 0).
  void dispatch_indirect(const ComputePipeline& pipeline,
                         std::initializer_list<const Buffer*> buffers, const void* push_constants,
                         const Buffer& args);
  void submit_and_wait();

  // GPU time per pipeline name of the last submission, in milliseconds (timestamps only).
  std::vector<std::pair<std::string, double>> timings() const;

 private:
  void barrier();
  VkDescriptorSet allocate_set(VkDescriptorSetLayout layout);
  void bind(const ComputePipeline& pipeline, std::initializer_list<const Buffer*> buffers,
            const void* push_constants);
  void after_dispatch(const ComputePipeline& pipeline);

  const Context& context_;
  VkCommandBuffer commands_ = VK_NULL_HANDLE;
  std::vector<VkDescriptorPool> pools_;
  std::size_t pools_used_ = 0;
  bool timestamps_;
  VkQueryPool queries_ = VK_NULL_HANDLE;
  std::uint32_t queries_used_ = 0;
  std::vector<std::string> query_labels_;
  std::vector<std::pair<std::string, double>> timings_;
};

}  // namespace copvk
