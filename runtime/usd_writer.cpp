// USD text (.usda) writer for an animated mesh, hand-written from the USD file-format
// documentation (openusd.org, "USD file formats: usda"; schemas UsdGeomMesh, UsdGeomPointBased,
// UsdShadeMaterial, UsdPreviewSurface, UsdUVTexture, UsdPrimvarReader). The layer holds
//   #usda 1.0 + layer metadata (defaultPrim, start/endTimeCode, timeCodesPerSecond,
//   framesPerSecond, upAxis, metersPerUnit)
//   def Xform "Anim" { def Mesh "Mesh" {...}  def Scope "Looks" { def Material ... } }
// points (the rest pose) and points.timeSamples (one per frame, time code = frame index),
// normals.timeSamples (smooth normals of each frame), extent.timeSamples, faceVertexCounts / faceVertexIndices,
// primvars:st (vertex interpolation; v flipped to USD's bottom-left origin), and, with a
// texture, a UsdPreviewSurface whose diffuseColor reads a UsdUVTexture. The file streams:
// points go to the target's temporary file as frames arrive and normals to a second temporary
// file, appended at close().
#include <algorithm>
#include <fstream>
#include <stdexcept>

#include "core/atomic_file.h"
#include "core/error.h"
#include "runtime/internal/animation_writer_internal.h"
#include "runtime/internal/staged_file.h"

namespace boneless::runtime::detail {
namespace {

void append_vec(std::string& s, const Vec3f& v) {
  s += '(';
  append_number(s, v.x());
  s += ", ";
  append_number(s, v.y());
  s += ", ";
  append_number(s, v.z());
  s += ')';
}

void append_vec_array(std::string& s, std::span<const Vec3f> a) {
  s += '[';
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (i) s += ", ";
    append_vec(s, a[i]);
  }
  s += ']';
}

// The image's extension from its first bytes (PNG or JPEG), "bin" otherwise.
std::string image_extension(const std::vector<std::uint8_t>& bytes) {
  if (bytes.size() >= 4 && bytes[0] == 0x89 && bytes[1] == 'P' && bytes[2] == 'N' && bytes[3] == 'G') return "png";
  if (bytes.size() >= 3 && bytes[0] == 0xff && bytes[1] == 0xd8 && bytes[2] == 0xff) return "jpg";
  return "bin";
}

class UsdaWriter final : public AnimationWriter {
 public:
  UsdaWriter(const std::filesystem::path& path, const Mesh& rest, const AnimationOptions& o)
      : main_(path), normals_file_(path, "normals"), rest_(rest), frames_(o.frame_count), normals_(rest) {
    // The texture: an embedded image is written beside the layer; a file reference is kept.
    std::string texture;
    if (!rest.base_color_image.empty()) {
      std::filesystem::path image = path;
      image.replace_extension("");
      image += "_basecolor." + image_extension(rest.base_color_image);
      texture_image_ = image;
      texture = image.filename().string();
    } else if (!rest.base_color_texture.empty() && rest.base_color_texture.rfind("embedded:", 0) != 0) {
      texture = rest.base_color_texture;
    }
    std::string s;
    s += "#usda 1.0\n(\n    defaultPrim = \"Anim\"\n    doc = \"Written by boneless export\"\n";
    s += "    endTimeCode = " + std::to_string(frames_ - 1) + "\n    framesPerSecond = ";
    append_number(s, o.fps);
    s += "\n    metersPerUnit = ";
    append_number(s, o.meters_per_unit);
    s += "\n    startTimeCode = 0\n    timeCodesPerSecond = ";
    append_number(s, o.fps);
    s += std::string("\n    upAxis = \"") + o.up_axis + "\"\n)\n\n";
    s += "def Xform \"Anim\" (\n    kind = \"component\"\n)\n{\n";
    s += "    def Mesh \"Mesh\"";
    if (!texture.empty()) s += " (\n        prepend apiSchemas = [\"MaterialBindingAPI\"]\n    )";
    s += "\n    {\n";
    s += "        uniform bool doubleSided = 0\n";
    s += "        int[] faceVertexCounts = [";
    for (std::size_t t = 0; t < rest.triangle_count(); ++t) s += t ? ", 3" : "3";
    s += "]\n        int[] faceVertexIndices = [";
    for (std::size_t t = 0; t < rest.triangle_count(); ++t)
      for (int k = 0; k < 3; ++k) {
        if (t || k) s += ", ";
        s += std::to_string(rest.triangles[t][k]);
      }
    s += "]\n";
    if (!texture.empty()) s += "        rel material:binding = </Anim/Looks/Material>\n";
    s += "        uniform token orientation = \"rightHanded\"\n";
    s += "        point3f[] points = ";
    append_vec_array(s, rest.positions);
    s += "\n";
    if (rest.has_uvs()) {
      s += "        texCoord2f[] primvars:st = [";
      for (std::size_t i = 0; i < rest.uvs.size(); ++i) {
        if (i) s += ", ";
        s += '(';
        append_number(s, rest.uvs[i].x());
        s += ", ";
        append_number(s, 1.0f - rest.uvs[i].y());
        s += ')';
      }
      s += "] (\n            interpolation = \"vertex\"\n        )\n";
    }
    s += "        uniform token subdivisionScheme = \"none\"\n";
    s += "        point3f[] points.timeSamples = {\n";
    main_.write(s);
    normals_file_.write("        normal3f[] normals.timeSamples = {\n");
    texture_ = texture;
  }

  void write_frame(std::span<const Vec3f> p) override {
    if (p.size() != rest_.vertex_count()) throw std::invalid_argument("USD writer: wrong number of points");
    if (written_ == frames_) throw std::invalid_argument("USD writer: more frames than announced");
    line_.clear();
    line_ += "            " + std::to_string(written_) + ": ";
    append_vec_array(line_, p);
    line_ += ",\n";
    main_.write(line_);
    line_.clear();
    line_ += "            " + std::to_string(written_) + ": ";
    append_vec_array(line_, normals_.compute(p));
    line_ += ",\n";
    normals_file_.write(line_);
    const BoundingBox box = bounding_box(p);
    extent_ += "            " + std::to_string(written_) + ": [";
    append_vec(extent_, box.min);
    extent_ += ", ";
    append_vec(extent_, box.max);
    extent_ += "],\n";
    ++written_;
  }

  void close() override {
    if (written_ != frames_)
      throw InputError(main_.target().string(), "", "USD: " + std::to_string(written_) + " frames written of the " +
                                                        std::to_string(frames_) + " announced");
    main_.write("        }\n");
    normals_file_.write("        }\n");
    main_.append(normals_file_);
    std::string s = "        float3[] extent.timeSamples = {\n" + extent_ + "        }\n    }\n";
    if (!texture_.empty()) {
      s += "\n    def Scope \"Looks\"\n    {\n        def Material \"Material\"\n        {\n";
      s += "            token outputs:surface.connect = </Anim/Looks/Material/Surface.outputs:surface>\n\n";
      s += "            def Shader \"Surface\"\n            {\n";
      s += "                uniform token info:id = \"UsdPreviewSurface\"\n";
      s += "                color3f inputs:diffuseColor.connect = </Anim/Looks/Material/Texture.outputs:rgb>\n";
      s += "                float inputs:metallic = 0\n                float inputs:roughness = 0.8\n";
      s += "                token outputs:surface\n            }\n\n";
      s += "            def Shader \"Texture\"\n            {\n";
      s += "                uniform token info:id = \"UsdUVTexture\"\n";
      s += "                asset inputs:file = @" + texture_ + "@\n";
      s += "                float2 inputs:st.connect = </Anim/Looks/Material/Reader.outputs:result>\n";
      s += "                token inputs:wrapS = \"repeat\"\n                token inputs:wrapT = \"repeat\"\n";
      s += "                float3 outputs:rgb\n            }\n\n";
      s += "            def Shader \"Reader\"\n            {\n";
      s += "                uniform token info:id = \"UsdPrimvarReader_float2\"\n";
      s += "                string inputs:varname = \"st\"\n";
      s += "                float2 outputs:result\n            }\n        }\n    }\n";
    }
    s += "}\n";
    main_.write(s);
    if (!texture_image_.empty()) {
      write_file_atomically(texture_image_,
                            std::string_view(reinterpret_cast<const char*>(rest_.base_color_image.data()),
                                             rest_.base_color_image.size()));
    }
    main_.commit();
  }

  std::vector<std::filesystem::path> side_files() const override {
    if (texture_image_.empty()) return {};
    return {texture_image_};
  }

 private:
  StagedFile main_, normals_file_;
  const Mesh& rest_;
  std::size_t frames_, written_ = 0;
  FrameNormals normals_;
  std::string texture_, line_, extent_;
  std::filesystem::path texture_image_;
};

}  // namespace

std::unique_ptr<AnimationWriter> make_usda_writer(const std::filesystem::path& path, const Mesh& rest,
                                                  const AnimationOptions& options) {
  return std::make_unique<UsdaWriter>(path, rest, options);
}

}  // namespace boneless::runtime::detail
