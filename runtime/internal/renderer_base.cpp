// Renderer machinery shared by the offscreen and window targets (see renderer_base.h).
// Vulkan 1.3 core only: dynamic rendering, synchronization2, 2 frames in flight.
#include "runtime/internal/renderer_base.h"

#include <chrono>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <thread>

#include "runtime/face_culling.h"
#include "runtime/internal/overlay_text.h"
#include "shaders/ground_frag.h"
#include "shaders/ground_vert.h"
#include "shaders/marker_frag.h"
#include "shaders/marker_vert.h"
#include "shaders/mesh_frag.h"
#include "shaders/mesh_vert.h"
#include "shaders/normals_comp.h"
#include "shaders/overlay_frag.h"
#include "shaders/overlay_vert.h"
#include "shaders/shadow_frag.h"
#include "shaders/shadow_vert.h"

namespace boneless::runtime {
namespace {

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }

VkShaderModule make_module(VkDevice device, const std::uint32_t* code, std::size_t bytes) {
  VkShaderModuleCreateInfo info{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO};
  info.codeSize = bytes;
  info.pCode = code;
  VkShaderModule m;
  vk_check(vkCreateShaderModule(device, &info, nullptr, &m), "vkCreateShaderModule");
  return m;
}

struct GraphicsDesc {
  const std::uint32_t* vert;
  std::size_t vert_bytes;
  const std::uint32_t* frag;
  std::size_t frag_bytes;
  std::vector<VkVertexInputBindingDescription> bindings;
  std::vector<VkVertexInputAttributeDescription> attributes;
  VkPolygonMode polygon = VK_POLYGON_MODE_FILL;
  bool depth = true;        // depth test
  bool depth_write = true;  // with the test
  enum class Blend { kNone, kAlpha, kMultiply } blend = Blend::kNone;  // kMultiply: dst *= src
  bool depth_bias = false;
  VkCullModeFlags cull = VK_CULL_MODE_NONE;
  VkFrontFace front_face = VK_FRONT_FACE_COUNTER_CLOCKWISE;
};

// Ground tessellation (shaders/ground.vert) and contact-shadow patch (shaders/shadow.vert).
constexpr std::uint32_t kGroundVertices = 6 * 32 * 32;
constexpr std::uint32_t kShadowVertices = 6 * (kShadowGrid + 1) * (kShadowGrid + 1);

VkPipeline make_graphics(VkDevice device, VkPipelineLayout layout, VkFormat color, VkFormat depth_format,
                         const GraphicsDesc& d) {
  VkShaderModule vs = make_module(device, d.vert, d.vert_bytes);
  VkShaderModule fs = make_module(device, d.frag, d.frag_bytes);
  VkPipelineShaderStageCreateInfo stages[2]{};
  stages[0] = {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO, nullptr, 0, VK_SHADER_STAGE_VERTEX_BIT, vs, "main"};
  stages[1] = {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO, nullptr, 0, VK_SHADER_STAGE_FRAGMENT_BIT, fs, "main"};

  VkPipelineVertexInputStateCreateInfo vin{VK_STRUCTURE_TYPE_PIPELINE_VERTEX_INPUT_STATE_CREATE_INFO};
  vin.vertexBindingDescriptionCount = static_cast<std::uint32_t>(d.bindings.size());
  vin.pVertexBindingDescriptions = d.bindings.data();
  vin.vertexAttributeDescriptionCount = static_cast<std::uint32_t>(d.attributes.size());
  vin.pVertexAttributeDescriptions = d.attributes.data();
  VkPipelineInputAssemblyStateCreateInfo ia{VK_STRUCTURE_TYPE_PIPELINE_INPUT_ASSEMBLY_STATE_CREATE_INFO};
  ia.topology = VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST;
  VkPipelineViewportStateCreateInfo vp{VK_STRUCTURE_TYPE_PIPELINE_VIEWPORT_STATE_CREATE_INFO};
  vp.viewportCount = 1;
  vp.scissorCount = 1;
  VkPipelineRasterizationStateCreateInfo rs{VK_STRUCTURE_TYPE_PIPELINE_RASTERIZATION_STATE_CREATE_INFO};
  rs.polygonMode = d.polygon;
  rs.cullMode = d.cull;
  rs.frontFace = d.front_face;
  rs.lineWidth = 1.0f;
  rs.depthBiasEnable = d.depth_bias ? VK_TRUE : VK_FALSE;
  rs.depthBiasConstantFactor = -2.0f;
  rs.depthBiasSlopeFactor = -1.0f;
  VkPipelineMultisampleStateCreateInfo ms{VK_STRUCTURE_TYPE_PIPELINE_MULTISAMPLE_STATE_CREATE_INFO};
  ms.rasterizationSamples = VK_SAMPLE_COUNT_1_BIT;
  VkPipelineDepthStencilStateCreateInfo ds{VK_STRUCTURE_TYPE_PIPELINE_DEPTH_STENCIL_STATE_CREATE_INFO};
  ds.depthTestEnable = d.depth ? VK_TRUE : VK_FALSE;
  ds.depthWriteEnable = d.depth && d.depth_write ? VK_TRUE : VK_FALSE;
  ds.depthCompareOp = VK_COMPARE_OP_LESS_OR_EQUAL;
  VkPipelineColorBlendAttachmentState att{};
  att.colorWriteMask = 0xf;
  if (d.blend == GraphicsDesc::Blend::kMultiply) {
    att.blendEnable = VK_TRUE;
    att.srcColorBlendFactor = VK_BLEND_FACTOR_ZERO;
    att.dstColorBlendFactor = VK_BLEND_FACTOR_SRC_COLOR;
    att.colorBlendOp = VK_BLEND_OP_ADD;
    att.srcAlphaBlendFactor = VK_BLEND_FACTOR_ZERO;
    att.dstAlphaBlendFactor = VK_BLEND_FACTOR_ONE;
    att.alphaBlendOp = VK_BLEND_OP_ADD;
  } else if (d.blend == GraphicsDesc::Blend::kAlpha) {
    att.blendEnable = VK_TRUE;
    att.srcColorBlendFactor = VK_BLEND_FACTOR_SRC_ALPHA;
    att.dstColorBlendFactor = VK_BLEND_FACTOR_ONE_MINUS_SRC_ALPHA;
    att.colorBlendOp = VK_BLEND_OP_ADD;
    att.srcAlphaBlendFactor = VK_BLEND_FACTOR_ONE;
    att.dstAlphaBlendFactor = VK_BLEND_FACTOR_ONE_MINUS_SRC_ALPHA;
    att.alphaBlendOp = VK_BLEND_OP_ADD;
  }
  VkPipelineColorBlendStateCreateInfo cb{VK_STRUCTURE_TYPE_PIPELINE_COLOR_BLEND_STATE_CREATE_INFO};
  cb.attachmentCount = 1;
  cb.pAttachments = &att;
  const VkDynamicState dyn_states[2] = {VK_DYNAMIC_STATE_VIEWPORT, VK_DYNAMIC_STATE_SCISSOR};
  VkPipelineDynamicStateCreateInfo dyn{VK_STRUCTURE_TYPE_PIPELINE_DYNAMIC_STATE_CREATE_INFO};
  dyn.dynamicStateCount = 2;
  dyn.pDynamicStates = dyn_states;
  VkPipelineRenderingCreateInfo rendering{VK_STRUCTURE_TYPE_PIPELINE_RENDERING_CREATE_INFO};
  rendering.colorAttachmentCount = 1;
  rendering.pColorAttachmentFormats = &color;
  rendering.depthAttachmentFormat = depth_format;

  VkGraphicsPipelineCreateInfo info{VK_STRUCTURE_TYPE_GRAPHICS_PIPELINE_CREATE_INFO, &rendering};
  info.stageCount = 2;
  info.pStages = stages;
  info.pVertexInputState = &vin;
  info.pInputAssemblyState = &ia;
  info.pViewportState = &vp;
  info.pRasterizationState = &rs;
  info.pMultisampleState = &ms;
  info.pDepthStencilState = &ds;
  info.pColorBlendState = &cb;
  info.pDynamicState = &dyn;
  info.layout = layout;
  VkPipeline pipeline;
  VkResult r = vkCreateGraphicsPipelines(device, VK_NULL_HANDLE, 1, &info, nullptr, &pipeline);
  vkDestroyShaderModule(device, vs, nullptr);
  vkDestroyShaderModule(device, fs, nullptr);
  vk_check(r, "vkCreateGraphicsPipelines");
  return pipeline;
}

constexpr VkFormat kDepthFormat = VK_FORMAT_D32_SFLOAT;

void copy4(float* dst, const Vec3f& v, float w) {
  dst[0] = v.x(), dst[1] = v.y(), dst[2] = v.z(), dst[3] = w;
}

float gamma_encode(float c) { return std::pow(std::clamp(c, 0.0f, 1.0f), 1.0f / 2.2f); }

}  // namespace

RendererBase::RendererBase(const RendererOptions& options) : options_(options) {
  pool_ = std::make_unique<ThreadPool>(options.normal_threads);
}

RendererBase::~RendererBase() { destroy_base(); }

void RendererBase::init(std::unique_ptr<VkContext> ctx, VkFormat color_format, VkExtent2D extent) {
  ctx_ = std::move(ctx);
  color_format_ = color_format;
  extent_ = extent;
  if (!ctx_->wireframe_supported()) options_.wireframe = false;
  create_static_resources();
  create_pipelines();
  create_depth_images();
}

void RendererBase::create_static_resources() {
  VkDevice dev = device();
  for (auto& f : frames_) {
    VkCommandPoolCreateInfo pool{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
    pool.flags = VK_COMMAND_POOL_CREATE_TRANSIENT_BIT;
    pool.queueFamilyIndex = ctx_->queue_family();
    vk_check(vkCreateCommandPool(dev, &pool, nullptr, &f.pool), "vkCreateCommandPool");
    VkCommandBufferAllocateInfo alloc{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
    alloc.commandPool = f.pool;
    alloc.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
    alloc.commandBufferCount = 1;
    vk_check(vkAllocateCommandBuffers(dev, &alloc, &f.cmd), "vkAllocateCommandBuffers");
    f.uniforms = ctx_->create_buffer(sizeof(FrameUniforms), VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT, true);
  }
  for (auto& fence : fences_) {
    VkFenceCreateInfo info{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
    info.flags = VK_FENCE_CREATE_SIGNALED_BIT;
    vk_check(vkCreateFence(dev, &info, nullptr, &fence), "vkCreateFence");
  }

  // Descriptor layouts: graphics = frame uniforms + base-colour texture; compute = normals.
  VkDescriptorSetLayoutBinding g[2]{};
  g[0] = {0, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, 1, VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, nullptr};
  g[1] = {1, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 1, VK_SHADER_STAGE_FRAGMENT_BIT, nullptr};
  VkDescriptorSetLayoutCreateInfo gl{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
  gl.bindingCount = 2;
  gl.pBindings = g;
  vk_check(vkCreateDescriptorSetLayout(dev, &gl, nullptr, &graphics_layout_), "vkCreateDescriptorSetLayout");
  VkDescriptorSetLayoutBinding c[3]{};
  for (std::uint32_t i = 0; i < 3; ++i)
    c[i] = {i, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, VK_SHADER_STAGE_COMPUTE_BIT, nullptr};
  VkDescriptorSetLayoutCreateInfo cl{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
  cl.bindingCount = 3;
  cl.pBindings = c;
  vk_check(vkCreateDescriptorSetLayout(dev, &cl, nullptr, &compute_layout_), "vkCreateDescriptorSetLayout");

  VkDescriptorPoolSize sizes[3] = {{VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, kFramesInFlight},
                                   {VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, kFramesInFlight},
                                   {VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 3 * kFramesInFlight}};
  VkDescriptorPoolCreateInfo dp{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
  dp.maxSets = 2 * kFramesInFlight;
  dp.poolSizeCount = 3;
  dp.pPoolSizes = sizes;
  vk_check(vkCreateDescriptorPool(dev, &dp, nullptr, &descriptor_pool_), "vkCreateDescriptorPool");
  for (auto& f : frames_) {
    VkDescriptorSetAllocateInfo a{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
    a.descriptorPool = descriptor_pool_;
    a.descriptorSetCount = 1;
    a.pSetLayouts = &graphics_layout_;
    vk_check(vkAllocateDescriptorSets(dev, &a, &f.graphics_set), "vkAllocateDescriptorSets");
    a.pSetLayouts = &compute_layout_;
    vk_check(vkAllocateDescriptorSets(dev, &a, &f.compute_set), "vkAllocateDescriptorSets");
  }

  VkSamplerCreateInfo s{VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO};
  s.magFilter = VK_FILTER_LINEAR;
  s.minFilter = VK_FILTER_LINEAR;
  s.mipmapMode = VK_SAMPLER_MIPMAP_MODE_NEAREST;
  s.addressModeU = s.addressModeV = s.addressModeW = VK_SAMPLER_ADDRESS_MODE_REPEAT;
  s.maxLod = 0.0f;
  vk_check(vkCreateSampler(dev, &s, nullptr, &sampler_), "vkCreateSampler");

  RgbaImage white;
  white.width = white.height = 1;
  white.pixels = {255, 255, 255, 255};
  upload_texture(white);
  has_texture_ = false;
  write_descriptor_sets();
}

void RendererBase::create_pipelines() {
  VkDevice dev = device();
  VkPushConstantRange push{VK_SHADER_STAGE_FRAGMENT_BIT, 0, 16};
  VkPipelineLayoutCreateInfo pl{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
  pl.setLayoutCount = 1;
  pl.pSetLayouts = &graphics_layout_;
  pl.pushConstantRangeCount = 1;
  pl.pPushConstantRanges = &push;
  vk_check(vkCreatePipelineLayout(dev, &pl, nullptr, &graphics_pipeline_layout_), "vkCreatePipelineLayout");
  VkPushConstantRange cpush{VK_SHADER_STAGE_COMPUTE_BIT, 0, 4};
  VkPipelineLayoutCreateInfo cpl{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
  cpl.setLayoutCount = 1;
  cpl.pSetLayouts = &compute_layout_;
  cpl.pushConstantRangeCount = 1;
  cpl.pPushConstantRanges = &cpush;
  vk_check(vkCreatePipelineLayout(dev, &cpl, nullptr, &compute_pipeline_layout_), "vkCreatePipelineLayout");

  GraphicsDesc mesh{k_mesh_vert_spv, sizeof(k_mesh_vert_spv), k_mesh_frag_spv, sizeof(k_mesh_frag_spv)};
  mesh.bindings = {{0, 24, VK_VERTEX_INPUT_RATE_VERTEX}, {1, 8, VK_VERTEX_INPUT_RATE_VERTEX}};
  mesh.attributes = {{0, 0, VK_FORMAT_R32G32B32_SFLOAT, 0},
                     {1, 0, VK_FORMAT_R32G32B32_SFLOAT, 12},
                     {2, 1, VK_FORMAT_R32G32_SFLOAT, 0}};
  mesh_pipeline_ = make_graphics(dev, graphics_pipeline_layout_, color_format_, kDepthFormat, mesh);
  // Back faces culled, for closed meshes (see face_culling.h): front faces counter-clockwise
  // (outward triangles) or clockwise (a mesh whose triangles wind inside out).
  GraphicsDesc culled = mesh;
  culled.cull = VK_CULL_MODE_BACK_BIT;
  mesh_cull_pipeline_ = make_graphics(dev, graphics_pipeline_layout_, color_format_, kDepthFormat, culled);
  culled.front_face = VK_FRONT_FACE_CLOCKWISE;
  mesh_cull_cw_pipeline_ = make_graphics(dev, graphics_pipeline_layout_, color_format_, kDepthFormat, culled);
  if (ctx_->wireframe_supported()) {
    GraphicsDesc wire = mesh;
    wire.polygon = VK_POLYGON_MODE_LINE;
    wire.depth_bias = true;
    wire_pipeline_ = make_graphics(dev, graphics_pipeline_layout_, color_format_, kDepthFormat, wire);
  }
  GraphicsDesc ground{k_ground_vert_spv, sizeof(k_ground_vert_spv), k_ground_frag_spv, sizeof(k_ground_frag_spv)};
  ground_pipeline_ = make_graphics(dev, graphics_pipeline_layout_, color_format_, kDepthFormat, ground);
  // Coplanar with the ground: pulled towards the camera by a depth bias, tested, not written.
  GraphicsDesc shadow{k_shadow_vert_spv, sizeof(k_shadow_vert_spv), k_shadow_frag_spv, sizeof(k_shadow_frag_spv)};
  shadow.depth_write = false;
  shadow.depth_bias = true;
  shadow.blend = GraphicsDesc::Blend::kMultiply;
  shadow_pipeline_ = make_graphics(dev, graphics_pipeline_layout_, color_format_, kDepthFormat, shadow);
  GraphicsDesc marker{k_marker_vert_spv, sizeof(k_marker_vert_spv), k_marker_frag_spv, sizeof(k_marker_frag_spv)};
  marker.bindings = {{0, 12, VK_VERTEX_INPUT_RATE_INSTANCE}};
  marker.attributes = {{0, 0, VK_FORMAT_R32G32B32_SFLOAT, 0}};
  marker_pipeline_ = make_graphics(dev, graphics_pipeline_layout_, color_format_, kDepthFormat, marker);
  GraphicsDesc overlay{k_overlay_vert_spv, sizeof(k_overlay_vert_spv), k_overlay_frag_spv, sizeof(k_overlay_frag_spv)};
  overlay.bindings = {{0, sizeof(OverlayVertex), VK_VERTEX_INPUT_RATE_VERTEX}};
  overlay.attributes = {{0, 0, VK_FORMAT_R32G32_SFLOAT, 0}, {1, 0, VK_FORMAT_R8G8B8A8_UNORM, 8}};
  overlay.depth = false;
  overlay.blend = GraphicsDesc::Blend::kAlpha;
  overlay_pipeline_ = make_graphics(dev, graphics_pipeline_layout_, color_format_, kDepthFormat, overlay);

  VkShaderModule cs = make_module(dev, k_normals_comp_spv, sizeof(k_normals_comp_spv));
  VkComputePipelineCreateInfo ci{VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO};
  ci.stage = {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO, nullptr, 0, VK_SHADER_STAGE_COMPUTE_BIT, cs, "main"};
  ci.layout = compute_pipeline_layout_;
  VkResult r = vkCreateComputePipelines(dev, VK_NULL_HANDLE, 1, &ci, nullptr, &normals_pipeline_);
  vkDestroyShaderModule(dev, cs, nullptr);
  vk_check(r, "vkCreateComputePipelines");
}

void RendererBase::create_depth_images() {
  for (auto& f : frames_) {
    ctx_->destroy(f.depth);
    f.depth = ctx_->create_image(extent_, kDepthFormat, VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT);
  }
}

void RendererBase::destroy_base() {
  if (!ctx_) return;
  VkDevice dev = device();
  vkDeviceWaitIdle(dev);
  for (auto& f : frames_) {
    ctx_->destroy(f.vertices);
    ctx_->destroy(f.uniforms);
    ctx_->destroy(f.markers);
    ctx_->destroy(f.overlay);
    ctx_->destroy(f.depth);
    if (f.pool) vkDestroyCommandPool(dev, f.pool, nullptr);
    f = FrameResources{};
  }
  for (auto& fence : fences_)
    if (fence) vkDestroyFence(dev, fence, nullptr), fence = VK_NULL_HANDLE;
  for (VkPipeline p : {mesh_pipeline_, mesh_cull_pipeline_, mesh_cull_cw_pipeline_, wire_pipeline_, ground_pipeline_,
                       shadow_pipeline_, marker_pipeline_, overlay_pipeline_, normals_pipeline_})
    if (p) vkDestroyPipeline(dev, p, nullptr);
  vkDestroyPipelineLayout(dev, graphics_pipeline_layout_, nullptr);
  vkDestroyPipelineLayout(dev, compute_pipeline_layout_, nullptr);
  vkDestroyDescriptorPool(dev, descriptor_pool_, nullptr);
  vkDestroyDescriptorSetLayout(dev, graphics_layout_, nullptr);
  vkDestroyDescriptorSetLayout(dev, compute_layout_, nullptr);
  vkDestroySampler(dev, sampler_, nullptr);
  ctx_->destroy(texture_);
  ctx_->destroy(indices_);
  ctx_->destroy(uvs_);
  ctx_->destroy(adjacency_);
  ctx_.reset();
}

Buffer RendererBase::upload_device_buffer(const void* data, VkDeviceSize size, VkBufferUsageFlags usage) {
  size = std::max<VkDeviceSize>(size, 16);
  Buffer staging = ctx_->create_buffer(size, VK_BUFFER_USAGE_TRANSFER_SRC_BIT, true);
  std::memset(staging.mapped, 0, size);
  if (data) std::memcpy(staging.mapped, data, size);
  Buffer b = ctx_->create_buffer(size, usage | VK_BUFFER_USAGE_TRANSFER_DST_BIT, false);
  ctx_->submit_now([&](VkCommandBuffer cmd) {
    VkBufferCopy region{0, 0, size};
    vkCmdCopyBuffer(cmd, staging.buffer, b.buffer, 1, &region);
  });
  ctx_->destroy(staging);
  return b;
}

void RendererBase::upload_texture(const RgbaImage& tex) {
  ctx_->destroy(texture_);
  texture_ = ctx_->create_image({tex.width, tex.height}, VK_FORMAT_R8G8B8A8_SRGB,
                                VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT);
  const VkDeviceSize bytes = tex.pixels.size();
  Buffer staging = ctx_->create_buffer(bytes, VK_BUFFER_USAGE_TRANSFER_SRC_BIT, true);
  std::memcpy(staging.mapped, tex.pixels.data(), bytes);
  ctx_->submit_now([&](VkCommandBuffer cmd) {
    transition(cmd, texture_.image, VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_UNDEFINED,
               VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, VK_PIPELINE_STAGE_2_NONE, 0, VK_PIPELINE_STAGE_2_COPY_BIT,
               VK_ACCESS_2_TRANSFER_WRITE_BIT);
    VkBufferImageCopy region{};
    region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
    region.imageExtent = {tex.width, tex.height, 1};
    vkCmdCopyBufferToImage(cmd, staging.buffer, texture_.image, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &region);
    transition(cmd, texture_.image, VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
               VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT,
               VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT, VK_ACCESS_2_SHADER_SAMPLED_READ_BIT);
  });
  ctx_->destroy(staging);
}

void RendererBase::write_descriptor_sets() {
  for (auto& f : frames_) {
    VkDescriptorBufferInfo ubo{f.uniforms.buffer, 0, sizeof(FrameUniforms)};
    VkDescriptorImageInfo img{sampler_, texture_.view, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};
    VkWriteDescriptorSet w[5]{};
    w[0] = {VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET, nullptr, f.graphics_set, 0, 0, 1, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER,
            nullptr, &ubo, nullptr};
    w[1] = {VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET, nullptr, f.graphics_set, 1, 0, 1,
            VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, &img, nullptr, nullptr};
    std::uint32_t n = 2;
    VkDescriptorBufferInfo sb[3];
    if (f.vertices.buffer && indices_.buffer && adjacency_.buffer) {
      sb[0] = {f.vertices.buffer, 0, VK_WHOLE_SIZE};
      sb[1] = {indices_.buffer, 0, VK_WHOLE_SIZE};
      sb[2] = {adjacency_.buffer, 0, VK_WHOLE_SIZE};
      for (std::uint32_t i = 0; i < 3; ++i)
        w[n++] = {VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET, nullptr, f.compute_set, i, 0, 1,
                  VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, nullptr, &sb[i], nullptr};
    }
    vkUpdateDescriptorSets(device(), n, w, 0, nullptr);
  }
}

void RendererBase::set_mesh(std::size_t vertex_count, std::span<const Tri> triangles, std::span<const Vec2f> uvs,
                            const RgbaImage& texture) {
  for (const Tri& t : triangles)
    for (std::uint32_t v : t)
      if (v >= vertex_count) throw std::invalid_argument("set_mesh: triangle index past the vertex count");
  if (!uvs.empty() && uvs.size() != vertex_count)
    throw std::invalid_argument("set_mesh: uvs must be empty or one per vertex");
  if (vertex_count == 0 || triangles.empty()) throw std::invalid_argument("set_mesh: empty mesh");
  finish();
  for (auto& f : frames_) {
    ctx_->destroy(f.vertices);
    f.vertices = ctx_->create_buffer(vertex_count * 24, VK_BUFFER_USAGE_VERTEX_BUFFER_BIT |
                                                            VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, true);
  }
  ctx_->destroy(indices_);
  ctx_->destroy(uvs_);
  ctx_->destroy(adjacency_);
  indices_ = upload_device_buffer(triangles.data(), triangles.size_bytes(),
                                  VK_BUFFER_USAGE_INDEX_BUFFER_BIT | VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
  std::vector<Vec2f> zero_uvs;
  if (uvs.empty()) zero_uvs.assign(vertex_count, Vec2f::Zero());
  const Vec2f* uv_data = uvs.empty() ? zero_uvs.data() : uvs.data();
  uvs_ = upload_device_buffer(uv_data, vertex_count * sizeof(Vec2f), VK_BUFFER_USAGE_VERTEX_BUFFER_BIT);
  normals_.set_topology(vertex_count, triangles);
  const auto& adj = normals_.packed_adjacency();
  adjacency_ = upload_device_buffer(adj.data(), adj.size() * 4, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
  has_texture_ = !uvs.empty() && !texture.empty();
  RgbaImage white;
  white.width = white.height = 1;
  white.pixels = {255, 255, 255, 255};
  upload_texture(has_texture_ ? texture : white);
  write_descriptor_sets();
  vertex_count_ = vertex_count;
  index_count_ = triangles.size() * 3;
  ground_half_extent_ = 0;
  closed_ = closed_and_oriented(triangles);  // split at seams: tested again welded at the first draw
  winding_ = 0;
}

void RendererBase::ensure_host_buffer(Buffer& b, VkDeviceSize size, VkBufferUsageFlags usage) {
  if (b.buffer && b.size >= size) return;
  ctx_->destroy(b);  // the slot's fence was waited: the GPU no longer reads it
  b = ctx_->create_buffer(std::max<VkDeviceSize>(size + size / 2, 256), usage, true);
}

void RendererBase::fill_uniforms(FrameUniforms& u, std::span<const Vec3f> positions, const BoundingBox& box,
                                 const Camera& camera) {
  const Shading& s = options_.shading;
  if (!ground_y_) ground_y_ = box.min.y();
  if (ground_half_extent_ <= 0) {
    ground_half_extent_ = std::max(1.5f * box.diagonal(), 1e-3f);
    shadow_falloff_ = std::max(0.12f * box.diagonal(), 1e-4f);
  }
  const float aspect = static_cast<float>(extent_.width) / static_cast<float>(std::max(extent_.height, 1u));
  const Mat4f vp = camera.view_projection(aspect);
  std::memcpy(u.view_proj, vp.data(), sizeof(u.view_proj));
  copy4(u.camera_pos, camera.eye(), 1.0f);
  copy4(u.light_dir, s.light_dir.normalized(), 0.0f);
  copy4(u.base_color, s.base_color, has_texture_ ? 1.0f : 0.0f);
  u.material[0] = s.ambient, u.material[1] = s.diffuse, u.material[2] = s.specular, u.material[3] = s.shininess;
  const Vec3f c = box.center();
  u.ground[0] = *ground_y_, u.ground[1] = ground_half_extent_, u.ground[2] = c.x(), u.ground[3] = c.z();
  ShadowGrid grid;
  if (options_.ground && s.shadow_strength > 0) grid = compute_shadow_grid(positions, *ground_y_, shadow_falloff_);
  u.shadow_grid[0] = grid.origin_x, u.shadow_grid[1] = grid.origin_z, u.shadow_grid[2] = grid.cell;
  u.shadow_grid[3] = options_.ground ? s.shadow_strength : 0.0f;
  std::memcpy(u.occlusion, grid.occlusion.data(), sizeof(u.occlusion));
  u.viewport[0] = static_cast<float>(extent_.width), u.viewport[1] = static_cast<float>(extent_.height);
  u.viewport[2] = options_.marker_size_px, u.viewport[3] = options_.ground ? 1.0f : 0.0f;
  copy4(u.ground_color, s.ground_color, 1.0f);
  copy4(u.background, s.background, 1.0f);
}

FrameTimings RendererBase::draw(std::span<const Vec3f> positions, std::span<const Vec3f> markers, const Camera& camera) {
  if (vertex_count_ == 0) throw std::logic_error("Renderer::draw before set_mesh");
  if (positions.size() != vertex_count_) throw std::invalid_argument("Renderer::draw: wrong number of positions");
  FrameTimings t;
  const auto t0 = Clock::now();
  const int slot = slot_;
  vk_check(vkWaitForFences(device(), 1, &fences_[slot], VK_TRUE, UINT64_MAX), "vkWaitForFences");
  std::optional<TargetImage> target = acquire(slot);
  t.wait_ms = ms_since(t0);
  if (!target) {
    present_time_.reset();
    t.presented = false;
    t.total_ms = ms_since(t0);
    return t;
  }
  vk_check(vkResetFences(device(), 1, &fences_[slot]), "vkResetFences");
  FrameResources& f = frames_[slot];

  const auto t1 = Clock::now();
  float* vertex_data = static_cast<float*>(f.vertices.mapped);
  if (options_.normals == NormalsMode::kCompute)
    normals_.copy_positions(positions, vertex_data, *pool_);
  else
    normals_.compute_interleaved(positions, vertex_data, *pool_);
  t.normals_ms = ms_since(t1);

  const auto t2 = Clock::now();
  const BoundingBox box = [&] {  // sampled: the ground and shadow need only its rough extent
    BoundingBox b;
    const std::size_t stride = std::max<std::size_t>(1, positions.size() / 65536);
    for (std::size_t i = 0; i < positions.size(); i += stride) b.extend(positions[i]);
    return b;
  }();
  fill_uniforms(*static_cast<FrameUniforms*>(f.uniforms.mapped), positions, box, camera);
  const VkPipeline mesh_pipeline = choose_mesh_pipeline(positions, box, camera);
  t.culled = mesh_pipeline != mesh_pipeline_;
  const std::size_t marker_count = options_.markers ? markers.size() : 0;
  if (marker_count) {
    ensure_host_buffer(f.markers, marker_count * 12, VK_BUFFER_USAGE_VERTEX_BUFFER_BIT);
    float* m = static_cast<float*>(f.markers.mapped);
    for (std::size_t i = 0; i < marker_count; ++i)
      m[3 * i] = markers[i].x(), m[3 * i + 1] = markers[i].y(), m[3 * i + 2] = markers[i].z();
  }
  const std::vector<OverlayVertex> overlay =
      build_overlay(overlay_text_, 12.0f, 12.0f, extent_.height >= 600 ? 2.0f : 1.0f);
  if (!overlay.empty()) {
    ensure_host_buffer(f.overlay, overlay.size() * sizeof(OverlayVertex), VK_BUFFER_USAGE_VERTEX_BUFFER_BIT);
    std::memcpy(f.overlay.mapped, overlay.data(), overlay.size() * sizeof(OverlayVertex));
  }

  vk_check(vkResetCommandPool(device(), f.pool, 0), "vkResetCommandPool");
  record(f.cmd, slot, *target, mesh_pipeline, marker_count, overlay.size());

  VkCommandBufferSubmitInfo cmd_info{VK_STRUCTURE_TYPE_COMMAND_BUFFER_SUBMIT_INFO};
  cmd_info.commandBuffer = f.cmd;
  VkSemaphoreSubmitInfo wait{VK_STRUCTURE_TYPE_SEMAPHORE_SUBMIT_INFO};
  wait.semaphore = wait_semaphore(slot);
  wait.stageMask = VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT;
  VkSemaphoreSubmitInfo signal{VK_STRUCTURE_TYPE_SEMAPHORE_SUBMIT_INFO};
  signal.semaphore = signal_semaphore(*target);
  signal.stageMask = VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT;
  VkSubmitInfo2 submit{VK_STRUCTURE_TYPE_SUBMIT_INFO_2};
  submit.commandBufferInfoCount = 1;
  submit.pCommandBufferInfos = &cmd_info;
  if (wait.semaphore) submit.waitSemaphoreInfoCount = 1, submit.pWaitSemaphoreInfos = &wait;
  if (signal.semaphore) submit.signalSemaphoreInfoCount = 1, submit.pSignalSemaphoreInfos = &signal;
  vk_check(vkQueueSubmit2(ctx_->queue(), 1, &submit, fences_[slot]), "vkQueueSubmit2");
  last_slot_ = slot;
  slot_ = (slot + 1) % kFramesInFlight;
  present_wait_ms_ = 0;
  after_submit(slot, *target);
  wait_for_present_time();  // offscreen, or a target that did not (no-op if it did)
  t.present_wait_ms = present_wait_ms_;
  t.record_ms = ms_since(t2);
  t.total_ms = ms_since(t0);
  return t;
}

VkPipeline RendererBase::choose_mesh_pipeline(std::span<const Vec3f> positions, const BoundingBox& box,
                                              const Camera& camera) {
  if (!options_.cull_closed) return mesh_pipeline_;
  if (winding_ == 0) {  // once per mesh: deformation keeps a closed surface closed and its orientation
    if (!closed_) closed_ = closed_and_oriented(normals_.triangles(), positions);
    const double v = closed_ ? signed_volume6(positions, normals_.triangles()) : 0.0;
    winding_ = v > 0 ? 1 : v < 0 ? -1 : 2;
  }
  if (winding_ == 2) return mesh_pipeline_;  // open, or flat: no outside to tell
  // From inside (a camera zoomed into the character), or with the near plane cutting into it,
  // back faces are what is visible. The box is sampled and may miss extreme vertices: within a
  // grown box (5 % of its diagonal plus the near distance) counts as inside.
  const Vec3f eye = camera.eye();
  const Vec3f margin = Vec3f::Constant(0.05f * box.diagonal() + camera.near_plane);
  if ((eye.array() >= (box.min - margin).array()).all() && (eye.array() <= (box.max + margin).array()).all())
    return mesh_pipeline_;
  return winding_ > 0 ? mesh_cull_pipeline_ : mesh_cull_cw_pipeline_;
}

void RendererBase::record(VkCommandBuffer cmd, int slot, const TargetImage& target, VkPipeline mesh_pipeline,
                          std::size_t marker_count, std::size_t overlay_vertices) {
  FrameResources& f = frames_[slot];
  VkCommandBufferBeginInfo begin{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
  begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
  vk_check(vkBeginCommandBuffer(cmd, &begin), "vkBeginCommandBuffer");

  if (options_.normals == NormalsMode::kCompute) {
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, normals_pipeline_);
    vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, compute_pipeline_layout_, 0, 1, &f.compute_set, 0,
                            nullptr);
    const std::uint32_t n = static_cast<std::uint32_t>(vertex_count_);
    vkCmdPushConstants(cmd, compute_pipeline_layout_, VK_SHADER_STAGE_COMPUTE_BIT, 0, 4, &n);
    vkCmdDispatch(cmd, (n + 63) / 64, 1, 1);
    VkBufferMemoryBarrier2 b{VK_STRUCTURE_TYPE_BUFFER_MEMORY_BARRIER_2};
    b.srcStageMask = VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT;
    b.srcAccessMask = VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT;
    b.dstStageMask = VK_PIPELINE_STAGE_2_VERTEX_ATTRIBUTE_INPUT_BIT;
    b.dstAccessMask = VK_ACCESS_2_VERTEX_ATTRIBUTE_READ_BIT;
    b.srcQueueFamilyIndex = b.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
    b.buffer = f.vertices.buffer;
    b.size = VK_WHOLE_SIZE;
    VkDependencyInfo dep{VK_STRUCTURE_TYPE_DEPENDENCY_INFO};
    dep.bufferMemoryBarrierCount = 1;
    dep.pBufferMemoryBarriers = &b;
    vkCmdPipelineBarrier2(cmd, &dep);
  }

  begin_target(cmd, slot, target);
  transition(cmd, f.depth.image, VK_IMAGE_ASPECT_DEPTH_BIT, VK_IMAGE_LAYOUT_UNDEFINED,
             VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL,
             VK_PIPELINE_STAGE_2_EARLY_FRAGMENT_TESTS_BIT | VK_PIPELINE_STAGE_2_LATE_FRAGMENT_TESTS_BIT,
             VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT,
             VK_PIPELINE_STAGE_2_EARLY_FRAGMENT_TESTS_BIT | VK_PIPELINE_STAGE_2_LATE_FRAGMENT_TESTS_BIT,
             VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_READ_BIT | VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT);

  const Vec3f& bg = options_.shading.background;
  VkRenderingAttachmentInfo color{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
  color.imageView = target.view;
  color.imageLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
  color.loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
  color.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
  color.clearValue.color = {{gamma_encode(bg.x()), gamma_encode(bg.y()), gamma_encode(bg.z()), 1.0f}};
  VkRenderingAttachmentInfo depth{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
  depth.imageView = f.depth.view;
  depth.imageLayout = VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL;
  depth.loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
  depth.storeOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
  depth.clearValue.depthStencil = {1.0f, 0};
  VkRenderingInfo ri{VK_STRUCTURE_TYPE_RENDERING_INFO};
  ri.renderArea = {{0, 0}, extent_};
  ri.layerCount = 1;
  ri.colorAttachmentCount = 1;
  ri.pColorAttachments = &color;
  ri.pDepthAttachment = &depth;
  vkCmdBeginRendering(cmd, &ri);

  VkViewport viewport{0, 0, static_cast<float>(extent_.width), static_cast<float>(extent_.height), 0, 1};
  VkRect2D scissor{{0, 0}, extent_};
  vkCmdSetViewport(cmd, 0, 1, &viewport);
  vkCmdSetScissor(cmd, 0, 1, &scissor);
  vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, graphics_pipeline_layout_, 0, 1, &f.graphics_set, 0,
                          nullptr);
  float push[4] = {0, 0, 0, 0};
  vkCmdPushConstants(cmd, graphics_pipeline_layout_, VK_SHADER_STAGE_FRAGMENT_BIT, 0, 16, push);
  if (options_.ground) {
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, ground_pipeline_);
    vkCmdDraw(cmd, kGroundVertices, 1, 0, 0);
    if (options_.shading.shadow_strength > 0) {
      vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, shadow_pipeline_);
      vkCmdDraw(cmd, kShadowVertices, 1, 0, 0);
    }
  }
  vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, mesh_pipeline);
  VkBuffer vbs[2] = {f.vertices.buffer, uvs_.buffer};
  VkDeviceSize offsets[2] = {0, 0};
  vkCmdBindVertexBuffers(cmd, 0, 2, vbs, offsets);
  vkCmdBindIndexBuffer(cmd, indices_.buffer, 0, VK_INDEX_TYPE_UINT32);
  vkCmdDrawIndexed(cmd, static_cast<std::uint32_t>(index_count_), 1, 0, 0, 0);
  if (options_.wireframe && wire_pipeline_) {
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, wire_pipeline_);
    const float wire[4] = {0.25f, 0.27f, 0.3f, 1.0f};
    vkCmdPushConstants(cmd, graphics_pipeline_layout_, VK_SHADER_STAGE_FRAGMENT_BIT, 0, 16, wire);
    vkCmdDrawIndexed(cmd, static_cast<std::uint32_t>(index_count_), 1, 0, 0, 0);
  }
  if (marker_count) {
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, marker_pipeline_);
    vkCmdBindVertexBuffers(cmd, 0, 1, &f.markers.buffer, offsets);
    vkCmdDraw(cmd, 6, static_cast<std::uint32_t>(marker_count), 0, 0);
  }
  if (overlay_vertices) {
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, overlay_pipeline_);
    vkCmdBindVertexBuffers(cmd, 0, 1, &f.overlay.buffer, offsets);
    vkCmdDraw(cmd, static_cast<std::uint32_t>(overlay_vertices), 1, 0, 0);
  }
  vkCmdEndRendering(cmd);
  end_target(cmd, slot, target);
  vk_check(vkEndCommandBuffer(cmd), "vkEndCommandBuffer");
}

void RendererBase::wait_for_present_time() {
  if (!present_time_) return;
  const auto t0 = Clock::now();
  std::this_thread::sleep_until(*present_time_);
  present_time_.reset();
  present_wait_ms_ = ms_since(t0);
}

void RendererBase::finish() {
  if (ctx_ && ctx_->device()) vk_check(vkDeviceWaitIdle(ctx_->device()), "vkDeviceWaitIdle");
}

}  // namespace boneless::runtime
