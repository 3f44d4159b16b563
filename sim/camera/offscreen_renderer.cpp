#include "sim/camera/offscreen_renderer.h"

// Prototypes for the GL 3 framebuffer-object functions, used only inside decltype below.
#define GL_GLEXT_PROTOTYPES 1
#include <GL/osmesa.h>
#include <GL/glext.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "sim/camera/gl_projection.h"

namespace pbvs {
namespace {

constexpr int kMaxSupersampling = 8;

// Every GL entry point is looked up with OSMesaGetProcAddress rather than bound by the
// linker: the process may also load glvnd's libGL (OpenCV's highgui pulls it in through
// ViSP), whose gl* symbols would otherwise win and dispatch to a GLX context that does not
// exist, silently drawing nothing.
#define PBVS_GL_FUNCTIONS(X)                                                                  \
  X(glViewport) X(glClearColor) X(glClear) X(glMatrixMode) X(glLoadMatrixd) X(glEnable)      \
  X(glDisable) X(glDepthFunc) X(glShadeModel) X(glColor4d) X(glBegin) X(glEnd) X(glVertex3d)  \
  X(glTexCoord2d) X(glGenTextures) X(glDeleteTextures) X(glBindTexture) X(glTexImage2D)       \
  X(glTexParameteri) X(glTexEnvi) X(glPixelStorei) X(glReadPixels) X(glGetError)             \
  X(glGetIntegerv) X(glGetString) X(glGenLists) X(glDeleteLists) X(glNewList) X(glEndList)   \
  X(glCallList) X(glGenFramebuffers) X(glDeleteFramebuffers) X(glBindFramebuffer)            \
  X(glGenRenderbuffers) X(glDeleteRenderbuffers) X(glBindRenderbuffer)                        \
  X(glRenderbufferStorage) X(glFramebufferRenderbuffer) X(glCheckFramebufferStatus)

struct GlFunctions {
#define PBVS_GL_DECLARE(name) decltype(&::name) name = nullptr;
  PBVS_GL_FUNCTIONS(PBVS_GL_DECLARE)
#undef PBVS_GL_DECLARE

  void Load() {
#define PBVS_GL_LOAD(name)                                                            \
  name = reinterpret_cast<decltype(name)>(OSMesaGetProcAddress(#name));              \
  if (name == nullptr) {                                                              \
    throw std::runtime_error("OffscreenRenderer: OSMesa does not provide " #name);   \
  }
    PBVS_GL_FUNCTIONS(PBVS_GL_LOAD)
#undef PBVS_GL_LOAD
  }
};

void CheckGray(double gray, const std::string& what) {
  if (!(gray >= 0.0 && gray <= 1.0)) {
    throw std::invalid_argument("OffscreenRenderer::SetScene: " + what +
                                ": expected a grey level in [0, 1], received " +
                                std::to_string(gray));
  }
}

void CheckFinite(const Vector3& p, const std::string& what) {
  if (!p.allFinite()) {
    throw std::invalid_argument("OffscreenRenderer::SetScene: " + what +
                                ": expected finite coordinates");
  }
}

}  // namespace

void OffscreenRendererOptions::Validate() const {
  if (supersampling < 1 || supersampling > kMaxSupersampling) {
    throw std::invalid_argument("OffscreenRendererOptions.supersampling: expected an integer in "
                                "[1, " + std::to_string(kMaxSupersampling) + "], received " +
                                std::to_string(supersampling));
  }
  if (!(near_clip > 0.0) || !(far_clip > near_clip) || !std::isfinite(far_clip)) {
    std::ostringstream received;
    received << "near_clip " << near_clip << ", far_clip " << far_clip;
    throw std::invalid_argument("OffscreenRendererOptions: expected 0 < near_clip < far_clip "
                                "(m), received " + received.str());
  }
}

struct OffscreenRenderer::Impl {
  OSMesaContext context = nullptr;
  // OSMesa wants a colour buffer for its default framebuffer; we draw into a framebuffer
  // object instead (a one-channel R8 target, a quarter of RGBA's memory traffic, and no copy
  // of the front buffer on every flush), so 1 x 1 suffices.
  std::array<uint8_t, 4> default_buffer{};
  GlFunctions gl;
  GLuint framebuffer = 0;
  GLuint color_buffer = 0;
  GLuint depth_buffer = 0;
  GLuint scene_list = 0;
  std::vector<GLuint> textures;
  double background_gray = 0.0;
  int target_width = 0;   // supersampled
  int target_height = 0;
  std::vector<uint8_t> readback;

  void MakeCurrent() {
    if (!OSMesaMakeCurrent(context, default_buffer.data(), GL_UNSIGNED_BYTE, 1, 1)) {
      throw std::runtime_error("OffscreenRenderer: OSMesaMakeCurrent failed");
    }
  }

  void CheckGlError(const char* where) {
    const GLenum error = gl.glGetError();
    if (error != GL_NO_ERROR) {
      std::ostringstream message;
      message << "OffscreenRenderer: OpenGL error 0x" << std::hex << error << " in " << where;
      throw std::runtime_error(message.str());
    }
  }

  void ReleaseScene() {
    if (scene_list != 0) gl.glDeleteLists(scene_list, 1);
    scene_list = 0;
    if (!textures.empty()) {
      gl.glDeleteTextures(static_cast<GLsizei>(textures.size()), textures.data());
    }
    textures.clear();
  }
};

OffscreenRenderer::OffscreenRenderer(const CameraIntrinsics& intrinsics,
                                     const OffscreenRendererOptions& options)
    : intrinsics_(intrinsics), options_(options), impl_(std::make_unique<Impl>()) {
  intrinsics_.Validate();
  options_.Validate();
  Impl& impl = *impl_;
  impl.target_width = intrinsics_.width * options_.supersampling;
  impl.target_height = intrinsics_.height * options_.supersampling;
  // Depth, stencil and accumulation buffers belong to the framebuffer object, not here.
  impl.context = OSMesaCreateContextExt(OSMESA_RGBA, 0, 0, 0, nullptr);
  if (impl.context == nullptr) {
    throw std::runtime_error("OffscreenRenderer: OSMesaCreateContextExt failed (is Mesa's "
                             "libOSMesa installed?)");
  }
  impl.MakeCurrent();
  impl.gl.Load();
  GlFunctions& gl = impl.gl;

  GLint max_size = 0;
  gl.glGetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &max_size);
  if (impl.target_width > max_size || impl.target_height > max_size) {
    std::ostringstream message;
    message << "OffscreenRenderer: the supersampled target " << impl.target_width << " x "
            << impl.target_height << " exceeds OSMesa's limit of " << max_size
            << " pixels; lower supersampling";
    throw std::runtime_error(message.str());
  }
  gl.glGenFramebuffers(1, &impl.framebuffer);
  gl.glBindFramebuffer(GL_FRAMEBUFFER, impl.framebuffer);
  gl.glGenRenderbuffers(1, &impl.color_buffer);
  gl.glBindRenderbuffer(GL_RENDERBUFFER, impl.color_buffer);
  gl.glRenderbufferStorage(GL_RENDERBUFFER, GL_R8, impl.target_width, impl.target_height);
  gl.glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER,
                               impl.color_buffer);
  gl.glGenRenderbuffers(1, &impl.depth_buffer);
  gl.glBindRenderbuffer(GL_RENDERBUFFER, impl.depth_buffer);
  // 24 bits: at 0.3 m with near_clip 0.01 m the depth step is ~0.5 um, far below the 0.1 mm
  // the scene keeps between coplanar faces.
  gl.glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, impl.target_width,
                           impl.target_height);
  gl.glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER,
                               impl.depth_buffer);
  const GLenum status = gl.glCheckFramebufferStatus(GL_FRAMEBUFFER);
  if (status != GL_FRAMEBUFFER_COMPLETE) {
    std::ostringstream message;
    message << "OffscreenRenderer: framebuffer incomplete (status 0x" << std::hex << status
            << ")";
    throw std::runtime_error(message.str());
  }
  impl.readback.resize(static_cast<size_t>(impl.target_width) * impl.target_height);
  impl.CheckGlError("set-up");
}

OffscreenRenderer::~OffscreenRenderer() {
  if (impl_ == nullptr || impl_->context == nullptr) return;
  try {
    impl_->MakeCurrent();
    impl_->ReleaseScene();
    if (impl_->framebuffer != 0) {
      impl_->gl.glBindFramebuffer(GL_FRAMEBUFFER, 0);
      impl_->gl.glDeleteFramebuffers(1, &impl_->framebuffer);
      const GLuint buffers[] = {impl_->color_buffer, impl_->depth_buffer};
      impl_->gl.glDeleteRenderbuffers(2, buffers);
    }
  } catch (...) {
    // Destroying the context below frees everything anyway.
  }
  OSMesaDestroyContext(impl_->context);
}

void OffscreenRenderer::SetScene(const RenderScene& scene) {
  CheckGray(scene.background_gray, "background_gray");
  for (size_t i = 0; i < scene.meshes.size(); ++i) {
    const FlatMesh& mesh = scene.meshes[i];
    const std::string name = "meshes[" + std::to_string(i) + "]";
    CheckGray(mesh.gray, name + ".gray");
    if (mesh.vertices_W.size() % 3 != 0) {
      throw std::invalid_argument("OffscreenRenderer::SetScene: " + name +
                                  ".vertices_W: expected 3 vertices per triangle, received " +
                                  std::to_string(mesh.vertices_W.size()));
    }
    for (const Vector3& p : mesh.vertices_W) CheckFinite(p, name + ".vertices_W");
  }
  for (size_t i = 0; i < scene.textures.size(); ++i) {
    const GrayTexture& texture = scene.textures[i];
    if (texture.width <= 0 || texture.height <= 0 ||
        texture.pixels.size() != static_cast<size_t>(texture.width) * texture.height) {
      throw std::invalid_argument(
          "OffscreenRenderer::SetScene: textures[" + std::to_string(i) +
          "]: expected width, height > 0 and width * height pixels, received " +
          std::to_string(texture.width) + " x " + std::to_string(texture.height) + " with " +
          std::to_string(texture.pixels.size()) + " pixels");
    }
  }
  for (size_t i = 0; i < scene.quads.size(); ++i) {
    const TexturedQuad& quad = scene.quads[i];
    const std::string name = "quads[" + std::to_string(i) + "]";
    CheckGray(quad.gray_scale, name + ".gray_scale");
    if (quad.texture < 0 || quad.texture >= static_cast<int>(scene.textures.size())) {
      throw std::invalid_argument("OffscreenRenderer::SetScene: " + name +
                                  ".texture: expected an index in [0, " +
                                  std::to_string(scene.textures.size()) + "), received " +
                                  std::to_string(quad.texture));
    }
    for (const Vector3& p : quad.corners_W) CheckFinite(p, name + ".corners_W");
  }

  Impl& impl = *impl_;
  impl.MakeCurrent();
  GlFunctions& gl = impl.gl;
  impl.ReleaseScene();
  impl.background_gray = scene.background_gray;

  gl.glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  impl.textures.resize(scene.textures.size());
  if (!impl.textures.empty()) {
    gl.glGenTextures(static_cast<GLsizei>(impl.textures.size()), impl.textures.data());
  }
  for (size_t i = 0; i < scene.textures.size(); ++i) {
    const GrayTexture& texture = scene.textures[i];
    gl.glBindTexture(GL_TEXTURE_2D, impl.textures[i]);
    const GLint filter = texture.nearest ? GL_NEAREST : GL_LINEAR;
    const GLint wrap = texture.repeat ? GL_REPEAT : GL_CLAMP_TO_EDGE;
    gl.glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, filter);
    gl.glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, filter);
    gl.glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, wrap);
    gl.glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, wrap);
    // Row 0 of the pixels goes to t = 0: GL does not care which way is "up" in a texture.
    gl.glTexImage2D(GL_TEXTURE_2D, 0, GL_LUMINANCE8, texture.width, texture.height, 0,
                    GL_LUMINANCE, GL_UNSIGNED_BYTE, texture.pixels.data());
  }
  gl.glBindTexture(GL_TEXTURE_2D, 0);

  // A display list: the geometry crosses into Mesa once, not on every frame.
  impl.scene_list = gl.glGenLists(1);
  gl.glNewList(impl.scene_list, GL_COMPILE);
  for (const FlatMesh& mesh : scene.meshes) {
    gl.glColor4d(mesh.gray, mesh.gray, mesh.gray, 1.0);
    gl.glBegin(GL_TRIANGLES);
    for (const Vector3& p : mesh.vertices_W) gl.glVertex3d(p.x(), p.y(), p.z());
    gl.glEnd();
  }
  if (!scene.quads.empty()) {
    gl.glEnable(GL_TEXTURE_2D);
    gl.glTexEnvi(GL_TEXTURE_ENV, GL_TEXTURE_ENV_MODE, GL_MODULATE);
    for (const TexturedQuad& quad : scene.quads) {
      gl.glBindTexture(GL_TEXTURE_2D, impl.textures[quad.texture]);
      gl.glColor4d(quad.gray_scale, quad.gray_scale, quad.gray_scale, 1.0);
      gl.glBegin(GL_QUADS);
      for (int k = 0; k < 4; ++k) {
        gl.glTexCoord2d(quad.tex_coords[k].x(), quad.tex_coords[k].y());
        gl.glVertex3d(quad.corners_W[k].x(), quad.corners_W[k].y(), quad.corners_W[k].z());
      }
      gl.glEnd();
    }
    gl.glBindTexture(GL_TEXTURE_2D, 0);
    gl.glDisable(GL_TEXTURE_2D);
  }
  gl.glEndList();
  impl.CheckGlError("SetScene");
}

FloatImage OffscreenRenderer::Render(const Pose& X_WC) {
  if (!X_WC.matrix().allFinite()) {
    throw std::invalid_argument("OffscreenRenderer::Render: X_WC: expected a finite pose");
  }
  Impl& impl = *impl_;
  impl.MakeCurrent();
  GlFunctions& gl = impl.gl;
  gl.glBindFramebuffer(GL_FRAMEBUFFER, impl.framebuffer);
  gl.glViewport(0, 0, impl.target_width, impl.target_height);
  // Unlit, flat, undithered: every face keeps exactly the grey the scene gave it.
  gl.glDisable(GL_LIGHTING);
  gl.glDisable(GL_CULL_FACE);
  gl.glDisable(GL_DITHER);
  gl.glShadeModel(GL_FLAT);
  gl.glEnable(GL_DEPTH_TEST);
  gl.glDepthFunc(GL_LESS);
  const double bg = impl.background_gray;
  gl.glClearColor(static_cast<GLfloat>(bg), static_cast<GLfloat>(bg), static_cast<GLfloat>(bg),
                  1.0f);
  gl.glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);

  const Eigen::Matrix4d projection =
      PinholeProjectionMatrix(intrinsics_, options_.near_clip, options_.far_clip);
  gl.glMatrixMode(GL_PROJECTION);
  gl.glLoadMatrixd(projection.data());
  // Eye coordinates are the camera frame C (gl_projection.h), so the modelview is X_CW.
  const Eigen::Matrix4d X_CW = X_WC.inverse().matrix();
  gl.glMatrixMode(GL_MODELVIEW);
  gl.glLoadMatrixd(X_CW.data());
  if (impl.scene_list != 0) gl.glCallList(impl.scene_list);

  gl.glPixelStorei(GL_PACK_ALIGNMENT, 1);
  gl.glReadPixels(0, 0, impl.target_width, impl.target_height, GL_RED, GL_UNSIGNED_BYTE,
                  impl.readback.data());
  impl.CheckGlError("Render");
  return BoxDownsample(impl.readback.data(), impl.target_width, impl.target_height,
                       options_.supersampling);
}

std::string OffscreenRenderer::gl_description() const {
  impl_->MakeCurrent();
  const GLubyte* renderer = impl_->gl.glGetString(GL_RENDERER);
  const GLubyte* version = impl_->gl.glGetString(GL_VERSION);
  std::string text = renderer != nullptr ? reinterpret_cast<const char*>(renderer) : "?";
  text += ", OpenGL ";
  text += version != nullptr ? reinterpret_cast<const char*>(version) : "?";
  return text;
}

FloatImage BoxDownsample(const uint8_t* input, int input_width, int input_height,
                         int factor) {
  if (factor < 1 || input_width <= 0 || input_height <= 0 || input_width % factor != 0 ||
      input_height % factor != 0) {
    throw std::invalid_argument("BoxDownsample: expected a size that is a positive multiple of "
                                "the factor, received " + std::to_string(input_width) + " x " +
                                std::to_string(input_height) + " and factor " +
                                std::to_string(factor));
  }
  FloatImage output;
  output.width = input_width / factor;
  output.height = input_height / factor;
  output.pixels.resize(static_cast<size_t>(output.width) * output.height);
  std::vector<uint32_t> sums(output.width);
  const float scale = 1.0f / static_cast<float>(factor * factor);
  for (int v = 0; v < output.height; ++v) {
    std::fill(sums.begin(), sums.end(), 0u);
    for (int j = 0; j < factor; ++j) {
      const uint8_t* row = input + static_cast<size_t>(v * factor + j) * input_width;
      for (int u = 0; u < output.width; ++u) {
        const uint8_t* block = row + static_cast<size_t>(u) * factor;
        uint32_t sum = 0;
        for (int i = 0; i < factor; ++i) sum += block[i];
        sums[u] += sum;
      }
    }
    float* out_row = output.pixels.data() + static_cast<size_t>(v) * output.width;
    for (int u = 0; u < output.width; ++u) out_row[u] = static_cast<float>(sums[u]) * scale;
  }
  return output;
}

}  // namespace pbvs
