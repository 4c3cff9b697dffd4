// An off-screen OpenGL 4.5 core context (OSMesa; llvmpipe on machines without a GPU) and small
// RAII owners of GL objects. Internal to render/.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "gl.h"

namespace omnisim::render::gl {

// Owns one OSMesa context. Everything drawn goes to framebuffer objects; the context's own
// 1 x 1 buffer is never read. MakeCurrent() before any GL call (cheap when already current).
class Context {
 public:
  Context();  // throws std::runtime_error when OSMesa cannot give a 4.5 core context
  ~Context();
  Context(const Context&) = delete;
  Context& operator=(const Context&) = delete;

  void MakeCurrent();
  const std::string& renderer() const { return renderer_; }  // GL_RENDERER, e.g. "llvmpipe ..."
  const std::string& version() const { return version_; }    // GL_VERSION

 private:
  OSMesaContext context_ = nullptr;
  unsigned char buffer_[4] = {0, 0, 0, 0};
  std::string renderer_;
  std::string version_;
};

// Move-only owner of one GL name; Deleter is a function deleting one name.
template <void (*Deleter)(GLuint)>
class Name {
 public:
  Name() = default;
  explicit Name(GLuint id) : id_(id) {}
  ~Name() { Reset(); }
  Name(Name&& other) noexcept : id_(std::exchange(other.id_, 0)) {}
  Name& operator=(Name&& other) noexcept {
    if (this != &other) {
      Reset();
      id_ = std::exchange(other.id_, 0);
    }
    return *this;
  }
  Name(const Name&) = delete;
  Name& operator=(const Name&) = delete;

  GLuint get() const { return id_; }
  void Reset() {
    if (id_ != 0) Deleter(id_);
    id_ = 0;
  }

 private:
  GLuint id_ = 0;
};

void DeleteTexture(GLuint id);
void DeleteBuffer(GLuint id);
void DeleteFramebuffer(GLuint id);
void DeleteVertexArray(GLuint id);
void DeleteProgram(GLuint id);
void DeleteRenderbuffer(GLuint id);

using Texture = Name<DeleteTexture>;
using Buffer = Name<DeleteBuffer>;
using Framebuffer = Name<DeleteFramebuffer>;
using VertexArray = Name<DeleteVertexArray>;
using Program = Name<DeleteProgram>;
using Renderbuffer = Name<DeleteRenderbuffer>;

// Calls below bind what they edit (OSMesa exports GL up to 4.3 directly, not 4.5's DSA calls).
Texture MakeTexture2D(GLenum internal_format, int width, int height);  // nearest, clamped
void SetFilter(const Texture& texture, GLenum filter);
void Upload(const Texture& texture, int width, int height, GLenum format, GLenum type,
            const void* data);
void BindTexture(GLuint unit, const Texture& texture);
// A 2D array texture of `layers` layers (nearest, clamped), bound to a unit, and a framebuffer
// drawing into one of its layers with a depth renderbuffer.
Texture MakeTexture2DArray(GLenum internal_format, int width, int height, int layers);
void SetArrayFilter(const Texture& texture, GLenum filter);
void BindTextureArray(GLuint unit, const Texture& texture);
Framebuffer MakeLayerFramebuffer(const Texture& array, int layer, GLuint depth_renderbuffer);
// Colour attachments 0..n-1 (all drawn), and a depth renderbuffer when not 0.
Framebuffer MakeFramebuffer(const std::vector<GLuint>& colour_textures,
                            GLuint depth_renderbuffer = 0);
void ClipControl(GLenum origin, GLenum depth);  // glClipControl (GL 4.5), looked up
// Compiles and links; throws std::runtime_error with the compiler's log on failure.
Program MakeProgram(const std::string& vertex_source, const std::string& fragment_source);
// Throws std::runtime_error naming `what` when glGetError reports an error.
void CheckErrors(const char* what);

}  // namespace omnisim::render::gl
