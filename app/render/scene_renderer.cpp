#include "app/render/scene_renderer.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <initializer_list>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "app/render/gl_check.h"
#include "app/render/gl_object.h"
#include "app/render/look.h"
#include "app/render/scene_mesh.h"

namespace cot::render {
namespace {

const char* const kLitVertex = R"(#version 330 core
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
uniform mat4 u_model;
uniform mat3 u_normal_matrix;
uniform mat4 u_view_projection;
out vec3 v_world;
out vec3 v_normal;
void main() {
  vec4 world = u_model * vec4(a_position, 1.0);
  v_world = world.xyz;
  v_normal = u_normal_matrix * a_normal;
  gl_Position = u_view_projection * world;
}
)";

// Soft light: a sky/ground hemisphere for the ambient part, a key light
// above and to the left of the camera, a weak fill from the other side, and
// a faint highlight. Lit from both sides, so that meshes whose triangles
// face inwards still shade.
const char* const kLitFragment = R"(#version 330 core
in vec3 v_world;
in vec3 v_normal;
uniform vec3 u_color;
uniform vec3 u_eye;
uniform vec3 u_key;
uniform vec3 u_fill;
uniform float u_alpha;
out vec4 out_color;
void main() {
  vec3 n = normalize(v_normal);
  vec3 v = normalize(u_eye - v_world);
  if (dot(n, v) < 0.0) n = -n;
  vec3 ambient = mix(vec3(0.50, 0.50, 0.55), vec3(1.0), 0.5 + 0.5 * n.z) * 0.50;
  float key = max(dot(n, u_key), 0.0) * 0.55;
  float fill = max(dot(n, u_fill), 0.0) * 0.20;
  float highlight = pow(max(dot(n, normalize(u_key + v)), 0.0), 40.0) * 0.12;
  out_color = vec4(u_color * (ambient + key + fill) + vec3(highlight), u_alpha);
}
)";

// Lines of constant width in pixels: each segment is a quad widened in
// screen space, clipped to the near side of the camera first. A positive
// u_dash cuts the line into dashes of that length (in the units of a_arc).
const char* const kLineVertex = R"(#version 330 core
layout(location = 0) in vec3 a_start;
layout(location = 1) in vec3 a_end;
layout(location = 2) in vec2 a_corner;
layout(location = 3) in float a_arc;
uniform mat4 u_view_projection;
uniform vec2 u_viewport;
uniform float u_half_width;
out float v_arc;
void main() {
  vec4 c0 = u_view_projection * vec4(a_start, 1.0);
  vec4 c1 = u_view_projection * vec4(a_end, 1.0);
  const float near_w = 1e-5;
  if (c0.w < near_w && c1.w < near_w) {
    gl_Position = vec4(2.0, 2.0, 2.0, 1.0);
    v_arc = 0.0;
    return;
  }
  if (c0.w < near_w) c0 = mix(c0, c1, (near_w - c0.w) / (c1.w - c0.w));
  if (c1.w < near_w) c1 = mix(c1, c0, (near_w - c1.w) / (c0.w - c1.w));
  vec2 s0 = c0.xy / c0.w * u_viewport;
  vec2 s1 = c1.xy / c1.w * u_viewport;
  vec2 along = s1 - s0;
  along = length(along) > 1e-6 ? normalize(along) : vec2(1.0, 0.0);
  vec2 across = vec2(-along.y, along.x);
  // Widened across only: a path has many segments shorter than the line
  // is wide, and quads reaching past their ends would fill the dash gaps.
  vec4 c = a_corner.x < 0.5 ? c0 : c1;
  c.xy += across * a_corner.y * u_half_width * 2.0 / u_viewport * c.w;
  gl_Position = c;
  v_arc = a_arc;
}
)";

const char* const kLineFragment = R"(#version 330 core
in float v_arc;
uniform vec3 u_color;
uniform float u_dash;
out vec4 out_color;
void main() {
  if (u_dash > 0.0 && fract(v_arc / u_dash) > 0.55) discard;
  out_color = vec4(u_color, 1.0);
}
)";

// A largest "nice" step (1, 2 or 5 times a power of ten) of at most `raw`.
double nice_step(double raw) {
  const double decade = std::pow(10.0, std::floor(std::log10(raw)));
  for (const double f : {5.0, 2.0, 1.0})
    if (f * decade <= raw) return f * decade;
  return decade;
}

using PixelRect = SceneRenderer::PixelRect;

// The pixels that the convex hull of `points` can cover through `camera`,
// padded for lines, which reach a few pixels past their ends' projections;
// none when a point is behind the camera (the hull's projection is then not
// the points' bounding box).
std::optional<PixelRect> projected_rect(const std::vector<Vec3>& points, const Camera& camera, int width, int height) {
  double x0 = width, y0 = height, x1 = 0.0, y1 = 0.0;
  for (const Vec3& p : points) {
    const Eigen::Vector3d q = camera.project(p, width, height);
    if (q.z() <= camera.near_plane) return std::nullopt;
    x0 = std::min(x0, q.x());
    y0 = std::min(y0, q.y());
    x1 = std::max(x1, q.x());
    y1 = std::max(y1, q.y());
  }
  const double pad = 4.0 * std::max(1.0, height / 720.0);
  const int left = std::max(0, static_cast<int>(std::floor(x0 - pad)));
  const int top = std::max(0, static_cast<int>(std::floor(y0 - pad)));
  const int right = std::min(width, static_cast<int>(std::ceil(x1 + pad)));
  const int bottom = std::min(height, static_cast<int>(std::ceil(y1 + pad)));
  if (right <= left || bottom <= top) return PixelRect{};
  return PixelRect{left, top, right - left, bottom - top};
}

bool is_empty(const PixelRect& r) { return r.width <= 0 || r.height <= 0; }

// The smallest rect holding both.
PixelRect united(const PixelRect& a, const PixelRect& b) {
  if (is_empty(a)) return b;
  if (is_empty(b)) return a;
  const int left = std::min(a.x, b.x), top = std::min(a.y, b.y);
  const int right = std::max(a.x + a.width, b.x + b.width), bottom = std::max(a.y + a.height, b.y + b.height);
  return {left, top, right - left, bottom - top};
}

PixelRect intersected(const PixelRect& a, const PixelRect& b) {
  const int left = std::max(a.x, b.x), top = std::max(a.y, b.y);
  const int right = std::min(a.x + a.width, b.x + b.width), bottom = std::min(a.y + a.height, b.y + b.height);
  if (right <= left || bottom <= top) return {};
  return {left, top, right - left, bottom - top};
}

// The corners of the axis-aligned cube of half edge `half` about `centre`.
void add_cube_corners(std::vector<Vec3>& points, const Vec3& centre, double half) {
  for (int i = 0; i < 8; ++i)
    points.push_back(centre + half * Vec3(i & 1 ? 1.0 : -1.0, i & 2 ? 1.0 : -1.0, i & 4 ? 1.0 : -1.0));
}

// "0x8CD6": OpenGL's headers write its enum values in hex.
std::string hex(GLenum value) {
  char text[16];
  std::snprintf(text, sizeof text, "0x%04X", value);
  return text;
}

struct Buffer {
  GlVertexArray vao;
  GlBuffer vbo;
  GLsizei vertices = 0;
};

// Interleaved float vertices into a new vertex array: attribute i (at
// location i) takes the next attribute_sizes[i] floats of each vertex.
Buffer upload_vertices(const std::vector<float>& data, std::initializer_list<int> attribute_sizes, const char* what) {
  int floats_per_vertex = 0;
  for (const int size : attribute_sizes) floats_per_vertex += size;
  Buffer b{make_vertex_array(), make_buffer(), 0};
  glBindVertexArray(b.vao.get());
  glBindBuffer(GL_ARRAY_BUFFER, b.vbo.get());
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(data.size() * sizeof(float)), data.data(), GL_STATIC_DRAW);
  const GLsizei stride = floats_per_vertex * sizeof(float);
  GLuint location = 0;
  std::size_t offset = 0;
  for (const int size : attribute_sizes) {
    glEnableVertexAttribArray(location);
    glVertexAttribPointer(location, size, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<void*>(offset * sizeof(float)));
    ++location;
    offset += static_cast<std::size_t>(size);
  }
  b.vertices = static_cast<GLsizei>(data.size() / static_cast<std::size_t>(floats_per_vertex));
  check_gl(what);
  return b;
}

// Positions and normals, for kLitVertex.
Buffer upload_mesh(const Mesh& mesh) {
  std::vector<float> data;
  data.reserve(mesh.vertex_count() * 6);
  for (std::size_t i = 0; i < mesh.vertex_count(); ++i) {
    data.insert(data.end(), mesh.positions[i].data(), mesh.positions[i].data() + 3);
    data.insert(data.end(), mesh.normals[i].data(), mesh.normals[i].data() + 3);
  }
  return upload_vertices(data, {3, 3}, "uploading a mesh");
}

// Line segments as quads for kLineVertex: six vertices each.
class LineBuilder {
 public:
  void segment(const Vec3& a, const Vec3& b, double arc_a, double arc_b) {
    static const float corners[6][2] = {{0, -1}, {1, -1}, {1, 1}, {0, -1}, {1, 1}, {0, 1}};
    for (const auto& c : corners) {
      for (const Vec3* p : {&a, &b})
        for (int i = 0; i < 3; ++i) data_.push_back(static_cast<float>((*p)[i]));
      data_.push_back(c[0]);
      data_.push_back(c[1]);
      data_.push_back(static_cast<float>(c[0] < 0.5f ? arc_a : arc_b));
    }
  }
  // Consecutive points joined, with the arc length running along them.
  void polyline(const std::vector<Vec3>& points) {
    double arc = 0.0;
    for (std::size_t i = 1; i < points.size(); ++i) {
      const double length = (points[i] - points[i - 1]).norm();
      segment(points[i - 1], points[i], arc, arc + length);
      arc += length;
    }
  }
  // Start, end, corner, arc length: the attributes of kLineVertex.
  Buffer upload() const { return upload_vertices(data_, {3, 3, 2, 1}, "uploading lines"); }

 private:
  std::vector<float> data_;
};

}  // namespace

SceneLayout scene_layout(const Trajectory& trajectory) {
  const Eigen::AlignedBox3d bounds = scene_bounds(trajectory);
  SceneLayout layout;
  const Vec3 size = bounds.sizes();
  const double extent = std::max({size.x(), size.y(), 1e-3});
  layout.grid_spacing = nice_step(extent / look().grid_cells);
  const double s = layout.grid_spacing;
  layout.floor_height = bounds.min().z();  // the lowest the team's bounding sphere ever reaches
  layout.grid =
      Eigen::AlignedBox2d(Eigen::Vector2d(std::floor(bounds.min().x() / s) * s, std::floor(bounds.min().y() / s) * s),
                          Eigen::Vector2d(std::ceil(bounds.max().x() / s) * s, std::ceil(bounds.max().y() / s) * s));
  // Under the target, where the drop line meets the floor: in view whenever the target is.
  layout.axes_origin = Vec3(trajectory.target.x(), trajectory.target.y(), layout.floor_height);
  layout.axes_length = s;
  return layout;
}

struct SceneRenderer::Resources {
  GlProgram lit, line;
  struct {
    GLint model, normal_matrix, view_projection, color, eye, key, fill, alpha;
  } lit_uniforms{};
  struct {
    GLint view_projection, viewport, half_width, color, dash;
  } line_uniforms{};
  Buffer payload, cube, cylinder, path, grid, axes, target_line;
  Buffer obstacles, reference_path;  // only with obstacles, and with a moving target
  double dash_length = 0.1;
  GlFramebuffer draw_fbo;
  GlRenderbuffer color_rb, depth_rb;
  GlFramebuffer resolve_fbo;  // only when multisampling
  GlRenderbuffer resolve_rb;
};

SceneRenderer::SceneRenderer(const Trajectory& trajectory, int width, int height, int samples)
    : trajectory_(trajectory),
      width_(width),
      height_(height),
      layout_(scene_layout(trajectory)),
      gl_(std::make_unique<Resources>()) {
  Resources& r = *gl_;
  r.lit = link_program("lit", kLitVertex, kLitFragment);
  const GLuint lit = r.lit.get();
  r.lit_uniforms = {uniform_location(lit, "lit", "u_model"),
                    uniform_location(lit, "lit", "u_normal_matrix"),
                    uniform_location(lit, "lit", "u_view_projection"),
                    uniform_location(lit, "lit", "u_color"),
                    uniform_location(lit, "lit", "u_eye"),
                    uniform_location(lit, "lit", "u_key"),
                    uniform_location(lit, "lit", "u_fill"),
                    uniform_location(lit, "lit", "u_alpha")};
  r.line = link_program("line", kLineVertex, kLineFragment);
  const GLuint line = r.line.get();
  r.line_uniforms = {uniform_location(line, "line", "u_view_projection"), uniform_location(line, "line", "u_viewport"),
                     uniform_location(line, "line", "u_half_width"), uniform_location(line, "line", "u_color"),
                     uniform_location(line, "line", "u_dash")};

  const Mesh payload = payload_mesh(trajectory.geometry.payload_parts);
  for (const Eigen::Vector3f& p : payload.positions) payload_box_.extend(p.cast<double>());
  r.payload = upload_mesh(payload);
  r.cube = upload_mesh(box_mesh(Vec3::Ones()));
  r.cylinder = upload_mesh(cylinder_mesh(1.0, 1.0, 2, 16));
  // Obstacles are posed in the world: one mesh of them all, drawn unmoved.
  std::vector<PayloadPart> obstacle_shapes;
  for (const ObstacleGeometry& o : trajectory.geometry.obstacles) obstacle_shapes.push_back(o.shape);
  const Mesh obstacles = payload_mesh(obstacle_shapes);
  if (obstacles.vertex_count() > 0) r.obstacles = upload_mesh(obstacles);
  Eigen::AlignedBox3d obstacle_box;
  for (const Eigen::Vector3f& p : obstacles.positions) obstacle_box.extend(p.cast<double>());
  if (!obstacle_box.isEmpty())
    for (int i = 0; i < 8; ++i) extent_.push_back(obstacle_box.corner(static_cast<Eigen::AlignedBox3d::CornerType>(i)));

  LineBuilder path;
  path.polyline(trajectory.payload_position);
  r.path = path.upload();
  if (!trajectory.reference_position.empty()) {
    LineBuilder reference;
    reference.polyline(trajectory.reference_position);
    r.reference_path = reference.upload();  // inside scene_bounds, so inside extent_
  }
  r.dash_length = look().path_dash * std::max(scene_bounds(trajectory).diagonal().norm(), 1e-3);

  const SceneLayout& l = layout_;
  LineBuilder grid;
  const double s = l.grid_spacing;
  const long columns = std::lround(l.grid.sizes().x() / s), rows = std::lround(l.grid.sizes().y() / s);
  for (long i = 0; i <= columns; ++i) {
    const double x = l.grid.min().x() + static_cast<double>(i) * s;
    grid.segment(Vec3(x, l.grid.min().y(), l.floor_height), Vec3(x, l.grid.max().y(), l.floor_height), 0, 0);
  }
  for (long j = 0; j <= rows; ++j) {
    const double y = l.grid.min().y() + static_cast<double>(j) * s;
    grid.segment(Vec3(l.grid.min().x(), y, l.floor_height), Vec3(l.grid.max().x(), y, l.floor_height), 0, 0);
  }
  r.grid = grid.upload();

  LineBuilder axes;
  for (int i = 0; i < 3; ++i) axes.segment(l.axes_origin, l.axes_origin + l.axes_length * Vec3::Unit(i), 0, 0);
  r.axes = axes.upload();

  LineBuilder target_line;
  const Vec3 foot(trajectory.target.x(), trajectory.target.y(), l.floor_height);
  target_line.segment(foot, trajectory.target, 0.0, (trajectory.target - foot).norm());
  r.target_line = target_line.upload();

  const Eigen::AlignedBox3d bounds = scene_bounds(trajectory);
  for (int i = 0; i < 8; ++i) extent_.push_back(bounds.corner(static_cast<Eigen::AlignedBox3d::CornerType>(i)));
  for (const auto& corner : {l.grid.min(), l.grid.max(), Eigen::Vector2d(l.grid.min().x(), l.grid.max().y()),
                             Eigen::Vector2d(l.grid.max().x(), l.grid.min().y())})
    extent_.emplace_back(corner.x(), corner.y(), l.floor_height);
  for (int i = 0; i < 3; ++i) extent_.push_back(l.axes_origin + l.axes_length * Vec3::Unit(i));
  extent_.push_back(foot);

  // Multisampled colour and depth; with several samples, a single-sampled
  // colour buffer to resolve into, since only that can be read back.
  GLint max_samples = 0;
  glGetIntegerv(GL_MAX_SAMPLES, &max_samples);
  if (samples < 1 || samples > std::max(1, max_samples))
    throw std::runtime_error("multisampling: " + std::to_string(samples) +
                             " samples asked for, the driver offers 1 to " + std::to_string(std::max(1, max_samples)));
  const GLsizei draw_samples = samples > 1 ? samples : 0;
  r.draw_fbo = make_framebuffer();
  r.color_rb = make_renderbuffer();
  r.depth_rb = make_renderbuffer();
  glBindFramebuffer(GL_FRAMEBUFFER, r.draw_fbo.get());
  glBindRenderbuffer(GL_RENDERBUFFER, r.color_rb.get());
  glRenderbufferStorageMultisample(GL_RENDERBUFFER, draw_samples, GL_RGBA8, width, height);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, r.color_rb.get());
  glBindRenderbuffer(GL_RENDERBUFFER, r.depth_rb.get());
  glRenderbufferStorageMultisample(GL_RENDERBUFFER, draw_samples, GL_DEPTH_COMPONENT24, width, height);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, r.depth_rb.get());
  check_gl("creating the multisampled framebuffer");
  const std::string size = std::to_string(width) + "x" + std::to_string(height);
  const GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
  if (status != GL_FRAMEBUFFER_COMPLETE)
    throw std::runtime_error("multisampled framebuffer " + size + " with " + std::to_string(samples) +
                             " samples is incomplete: status " + hex(status));
  if (draw_samples > 0) {
    r.resolve_fbo = make_framebuffer();
    r.resolve_rb = make_renderbuffer();
    glBindFramebuffer(GL_FRAMEBUFFER, r.resolve_fbo.get());
    glBindRenderbuffer(GL_RENDERBUFFER, r.resolve_rb.get());
    glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, width, height);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, r.resolve_rb.get());
    check_gl("creating the resolve framebuffer");
    const GLenum resolve_status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
    if (resolve_status != GL_FRAMEBUFFER_COMPLETE)
      throw std::runtime_error("resolve framebuffer " + size + " is incomplete: status " + hex(resolve_status));
  }
}

SceneRenderer::~SceneRenderer() = default;

SceneRenderer::PixelRect SceneRenderer::content_rect(const Camera& camera) const {
  const PixelRect whole{0, 0, width_, height_};
  const std::optional<PixelRect> rect = projected_rect(extent_, camera, width_, height_);
  return rect && !is_empty(*rect) ? *rect : whole;
}

std::vector<Vec3> SceneRenderer::moving_extent(const SceneState& state, std::size_t path_from) const {
  std::vector<Vec3> points;
  for (int i = 0; i < 8; ++i)
    points.push_back(state.X_WP * payload_box_.corner(static_cast<Eigen::AlignedBox3d::CornerType>(i)));
  const auto& geometry = trajectory_.geometry;
  const double size = geometry.robot_size;
  // Cubes about the robots and the grip points hold them in any orientation,
  // the arms between them, and the gripper blocks or the arms' ends there.
  const double gripper_reach = size * std::max(0.5 * std::sqrt(3.0) * look().gripper_edge, look().arm_radius);
  for (std::size_t i = 0; i < state.robot_positions.size(); ++i) {
    add_cube_corners(points, state.robot_positions[i], 0.5 * std::sqrt(3.0) * size);
    if (i < geometry.robot_grips.size() && geometry.robot_grips[i])
      add_cube_corners(points, state.X_WP * *geometry.robot_grips[i], gripper_reach);
  }
  for (std::size_t k = path_from; k < state.path_frames; ++k) points.push_back(trajectory_.payload_position[k]);
  return points;
}

void SceneRenderer::draw(const SceneState& state, const Camera& camera) {
  Resources& r = *gl_;
  // Upside down (see the header), so y is negated after projection.
  Eigen::Matrix4d flip = Eigen::Matrix4d::Identity();
  flip(1, 1) = -1.0;
  const Eigen::Matrix4d projected = flip * camera.projection() * camera.view();
  const Eigen::Matrix4f view_projection = projected.cast<float>();

  // What to draw and resolve: the part of the frame the scene can reach, or
  // through an unchanged camera only what moved since the last frame. The
  // resolve is most of the cost of a frame on llvmpipe, and a team in
  // overview covers a small part of it. Without multisampling the drawn
  // image is the one read back, and it is drawn whole.
  const PixelRect content = r.resolve_fbo ? content_rect(camera) : PixelRect{0, 0, width_, height_};
  const bool same_view = r.resolve_fbo && drawn_ && drawn_->view_projection == projected && resolved_ == content &&
                         state.path_frames >= drawn_->path_frames;
  const std::size_t path_from = same_view && drawn_->path_frames > 0 ? drawn_->path_frames - 1 : 0;
  const std::optional<PixelRect> moving = projected_rect(moving_extent(state, path_from), camera, width_, height_);
  const PixelRect changed = same_view && moving ? intersected(united(*moving, drawn_->moving), content) : content;
  drawn_ = Drawn{projected, moving ? *moving : content, state.path_frames};

  // Only the changed part is cleared, since only it is resolved: on
  // llvmpipe a scissored clear costs about 2.5 times a whole one per pixel
  // (a whole one takes a fast path), but the changed part of an overview
  // is a small part of the frame.
  glBindFramebuffer(GL_FRAMEBUFFER, r.draw_fbo.get());
  glViewport(0, 0, width_, height_);
  const Look& l = look();
  glClearColor(l.background.x(), l.background.y(), l.background.z(), 1.0f);
  // Rows are stored top-down (the image is drawn upside down), so a rect
  // counted from the top is also counted from OpenGL's window origin.
  glEnable(GL_SCISSOR_TEST);
  glScissor(changed.x, changed.y, changed.width, changed.height);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glEnable(GL_DEPTH_TEST);
  glDisable(GL_CULL_FACE);

  // Lines: grid, axes, target drop line, and the path so far.
  glUseProgram(r.line.get());
  glUniformMatrix4fv(r.line_uniforms.view_projection, 1, GL_FALSE, view_projection.data());
  glUniform2f(r.line_uniforms.viewport, 0.5f * static_cast<float>(width_), 0.5f * static_cast<float>(height_));
  const float pixel = static_cast<float>(height_) / 720.0f;  // line widths scale with the frame
  const auto draw_lines = [&](const Buffer& b, GLint first, GLsizei count, const Eigen::Vector3f& color,
                              float half_width, float dash) {
    glUniform3fv(r.line_uniforms.color, 1, color.data());
    glUniform1f(r.line_uniforms.half_width, std::max(0.5f, half_width * pixel));
    glUniform1f(r.line_uniforms.dash, dash);
    glBindVertexArray(b.vao.get());
    glDrawArrays(GL_TRIANGLES, first, count);
  };
  const auto half = [](double width) { return static_cast<float>(0.5 * width); };
  draw_lines(r.grid, 0, r.grid.vertices, l.grid, half(l.grid_width), 0.0f);
  for (int i = 0; i < 3; ++i) draw_lines(r.axes, 6 * i, 6, l.axes[i], half(l.axes_width), 0.0f);
  draw_lines(r.target_line, 0, r.target_line.vertices, l.target, half(l.target_width),
             static_cast<float>(0.6 * r.dash_length));
  // A moving target's reference path, whole: where the team is steered.
  if (r.reference_path.vertices > 0)
    draw_lines(r.reference_path, 0, r.reference_path.vertices, l.reference_path, half(l.reference_path_width), 0.0f);
  if (state.path_frames > 1)
    draw_lines(r.path, 0, static_cast<GLsizei>(6 * (state.path_frames - 1)), l.path, half(l.path_width),
               static_cast<float>(r.dash_length));

  // Solids.
  glUseProgram(r.lit.get());
  glUniformMatrix4fv(r.lit_uniforms.view_projection, 1, GL_FALSE, view_projection.data());
  const Vec3 forward = (camera.look_at - camera.eye).normalized();
  const Vec3 right = forward.cross(Vec3::UnitZ()).normalized();
  const Vec3 up = right.cross(forward);
  const Eigen::Vector3f eye = camera.eye.cast<float>();
  const Eigen::Vector3f key = (-forward + 1.2 * up - 0.8 * right).normalized().cast<float>();
  const Eigen::Vector3f fill = (-forward - 0.3 * up + 1.0 * right).normalized().cast<float>();
  glUniform3fv(r.lit_uniforms.eye, 1, eye.data());
  glUniform3fv(r.lit_uniforms.key, 1, key.data());
  glUniform3fv(r.lit_uniforms.fill, 1, fill.data());
  glUniform1f(r.lit_uniforms.alpha, 1.0f);
  const auto draw_solid = [&](const Buffer& b, const Eigen::Affine3d& model, const Eigen::Vector3f& color) {
    const Eigen::Matrix4f m = model.matrix().cast<float>();
    const Eigen::Matrix3f normal_matrix = model.linear().inverse().transpose().cast<float>();
    glUniformMatrix4fv(r.lit_uniforms.model, 1, GL_FALSE, m.data());
    glUniformMatrix3fv(r.lit_uniforms.normal_matrix, 1, GL_FALSE, normal_matrix.data());
    glUniform3fv(r.lit_uniforms.color, 1, color.data());
    glBindVertexArray(b.vao.get());
    glDrawArrays(GL_TRIANGLES, 0, b.vertices);
  };
  draw_solid(r.payload, Eigen::Affine3d(state.X_WP.matrix()), l.payload);
  const auto& geometry = trajectory_.geometry;
  const Eigen::Matrix3d R_WP = state.X_WP.linear();
  const double size = geometry.robot_size;
  for (std::size_t i = 0; i < state.robot_positions.size(); ++i) {
    const Vec3& centre = state.robot_positions[i];
    Eigen::Affine3d cube = Eigen::Affine3d::Identity();
    cube.translate(centre).rotate(R_WP * robot_rotation(geometry, i)).scale(size);
    draw_solid(r.cube, cube, robot_colour(l, state.robot_state(i)));
    if (i >= geometry.robot_grips.size() || !geometry.robot_grips[i]) continue;
    // The arm: a rod from the robot's centre to its grip point, and a small
    // gripper block there.
    const Vec3 grip = state.X_WP * *geometry.robot_grips[i];
    const Vec3 reach = grip - centre;
    if (reach.norm() > 1e-9) {
      Eigen::Affine3d arm = Eigen::Affine3d::Identity();
      arm.translate(0.5 * (centre + grip))
          .rotate(Eigen::Quaterniond::FromTwoVectors(Vec3::UnitZ(), reach))
          .scale(Vec3(l.arm_radius * size, l.arm_radius * size, reach.norm()));
      draw_solid(r.cylinder, arm, l.arm);
    }
    Eigen::Affine3d gripper = Eigen::Affine3d::Identity();
    gripper.translate(grip).rotate(R_WP).scale(l.gripper_edge * size);
    draw_solid(r.cube, gripper, l.gripper);
  }
  // Obstacles last and see-through, so that the team shows behind them:
  // blended over what is drawn, and writing no depth.
  if (r.obstacles.vertices > 0) {
    glEnable(GL_BLEND);
    glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    glDepthMask(GL_FALSE);
    glUniform1f(r.lit_uniforms.alpha, static_cast<float>(l.obstacle_opacity));
    draw_solid(r.obstacles, Eigen::Affine3d::Identity(), l.obstacle);
    glDepthMask(GL_TRUE);
    glDisable(GL_BLEND);
  }
  glDisable(GL_SCISSOR_TEST);
  check_gl("drawing the scene");

  if (r.resolve_fbo) {
    // Resolving costs in proportion to area: only what was drawn is resolved.
    glBindFramebuffer(GL_READ_FRAMEBUFFER, r.draw_fbo.get());
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, r.resolve_fbo.get());
    if (!(content == resolved_)) {
      // Outside the new rect the resolved image must be background.
      glClear(GL_COLOR_BUFFER_BIT);
      resolved_ = content;
    }
    const int x1 = changed.x + changed.width, y1 = changed.y + changed.height;
    glBlitFramebuffer(changed.x, changed.y, x1, y1, changed.x, changed.y, x1, y1, GL_COLOR_BUFFER_BIT, GL_NEAREST);
    glBindFramebuffer(GL_READ_FRAMEBUFFER, r.resolve_fbo.get());
    check_gl("resolving the multisampled framebuffer");
  } else {
    glBindFramebuffer(GL_READ_FRAMEBUFFER, r.draw_fbo.get());
  }
}

}  // namespace cot::render
